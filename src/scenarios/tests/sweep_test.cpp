#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/error.h"
#include "scenarios/sweep.h"

namespace {

namespace fs = std::filesystem;
using hevsim::scenarios::load_sweep;
using hevsim::scenarios::run_sweep;

// A spec (and a short cycle, so the tests stay quick) in a fresh temporary folder.
fs::path write_spec(const std::string& name, const std::string& variants) {
  const fs::path dir = fs::temp_directory_path() / ("hevsim_sweep_test_" + name);
  fs::create_directories(dir);
  std::ofstream(dir / "short.csv") << "time_s,speed_kmh\n0,0\n5,0\n15,30\n35,50\n45,20\n55,0\n60,0\n";
  std::ofstream(dir / "spec.toml") << "vehicle = \"reference-hev\"\ncycles = [\"" << (dir / "short.csv").string()
                                   << "\"]\nsoc_start = 0.6\n\n[variants]\n" << variants;
  return dir / "spec.toml";
}

TEST(Sweep, SameResultsBitForBitOnOneAndTwoThreads) {
  const auto spec = load_sweep(write_spec("threads", "\"battery.parallel_strings\" = [1, 2]\n"
                                                     "\"control.electric_propulsion.soc_min\" = [0.4, 0.59]\n"
                                                     "\"vehicle.body.test_mass_kg\" = [1500, 1900]\n"));
  ASSERT_EQ(spec.variants.size(), 8u);
  const auto one = run_sweep(spec, 1), two = run_sweep(spec, 2);
  ASSERT_EQ(one.size(), 8u);
  ASSERT_EQ(two.size(), 8u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_TRUE(one[i].ok) << one[i].error;
    EXPECT_EQ(one[i].variant, i);
    EXPECT_EQ(one[i].variant, two[i].variant);
    EXPECT_EQ(one[i].fuel_g, two[i].fuel_g);  // exact: bit for bit
    EXPECT_EQ(one[i].soc_end, two[i].soc_end);
    EXPECT_EQ(one[i].trace_error_max_kmh, two[i].trace_error_max_kmh);
  }
  EXPECT_EQ(hevsim::scenarios::sweep_csv(spec, one), hevsim::scenarios::sweep_csv(spec, two));
  // The overrides take effect: the mass changes the fuel, the battery strings the SOC.
  EXPECT_NE(one[0].fuel_g, one[1].fuel_g);
  EXPECT_NE(one[0].soc_end, one[4].soc_end);
}

TEST(Sweep, AFailingVariantIsReportedAndTheOthersFinish) {
  const auto spec = load_sweep(write_spec("failing", "\"battery.parallel_strings\" = [2, -1, 1]\n"));
  const auto rows = run_sweep(spec, 2);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].ok);
  EXPECT_FALSE(rows[1].ok);
  EXPECT_NE(rows[1].error.find("parallel_strings"), std::string::npos) << rows[1].error;
  EXPECT_TRUE(rows[2].ok);
  EXPECT_GT(rows[2].fuel_g, 0.0);
  EXPECT_NE(hevsim::scenarios::sweep_csv(spec, rows).find("parallel_strings"), std::string::npos);
}

TEST(Sweep, AnUnknownPathIsRefusedWithItsPlace) {
  for (const std::string bad : {"\"battery.no_such_key\" = [1]\n", "\"gearbox.ratio\" = [1]\n",
                                "\"control.electric_propulsion\" = [1]\n"}) {
    const auto f = write_spec("unknown", "\"battery.parallel_strings\" = [2]\n" + bad);
    try {
      load_sweep(f);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const hevsim::io::DataError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("spec.toml:7:"), std::string::npos) << msg;  // the line of the bad key
      EXPECT_NE(msg.find(bad.substr(1, bad.find('"', 1) - 1)), std::string::npos) << msg;
      EXPECT_NE(msg.find("unknown path"), std::string::npos) << msg;
    }
  }
}

}  // namespace
