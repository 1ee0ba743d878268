#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cycle/drive_cycle.h"
#include "io/error.h"
#include "scenarios/scenario.h"
#include "scenarios/sweep.h"
#include "hybrid/simulation.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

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
                                                     "\"control.electric_propulsion.soc_min\" = [0.4, 0.5]\n"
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

// ---- every file a sweep can name: an override is the same value written into the file ----

// A copy of the shipped reference hybrid with its driver file in its own folder, the shared
// component maps linked beside it (so its relative paths hold).
fs::path vehicle_copy(const fs::path& root) {
  const fs::path data = HEVSIM_TEST_DATA_DIR;
  fs::remove_all(root);
  fs::create_directories(root / "vehicles");
  fs::create_directory_symlink(data / "components", root / "components");
  const fs::path dir = root / "vehicles" / "reference-hev";
  fs::copy(data / "vehicles" / "reference-hev", dir, fs::copy_options::recursive);
  fs::copy_file(data / "drivers" / "default.toml", dir / "driver.toml");
  std::ofstream(dir / "vehicle.toml", std::ios::app) << "\n";
  std::string text = hevsim::testing::read_text(dir / "vehicle.toml");
  const std::string at = "control = \"control.toml\"";
  text.replace(text.find(at), at.size(), at + "\ndriver = \"driver.toml\"");
  std::ofstream(dir / "vehicle.toml") << text;
  return dir / "vehicle.toml";
}

void replace_once(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = hevsim::testing::read_text(file);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  ASSERT_EQ(text.find(from, at + 1), std::string::npos) << from << " twice in " << file;
  text.replace(at, from.size(), to);
  std::ofstream(file) << text;
}

hevsim::sim::RunSummary run_copy(const fs::path& vehicle_toml, const fs::path& cycle_csv) {
  auto car = hevsim::scenarios::build_hybrid(hevsim::vehicle::load_vehicle(vehicle_toml));
  hevsim::sim::RunOptions o;
  o.record = false;
  o.soc_start = 0.6;
  return run_cycle(*car, hevsim::cycle::load_cycle(cycle_csv), o).summary;
}

struct FileKey {
  std::string path;   // ROLE.KEY of the sweep
  std::string value;  // as the sweep writes it
  std::string file, from, to;  // the same change written into the copy
};

TEST(Sweep, AKeyOfEveryFileChangesTheResultAsTheSameValueWrittenIntoTheFile) {
  const std::vector<FileKey> keys = {
      {"vehicle.body.test_mass_kg", "1800", "vehicle.toml", "test_mass_kg = 1700.0", "test_mass_kg = 1800"},
      {"engine.inertia_kg_m2", "0.4", "engine.toml", "inertia_kg_m2 = 0.20", "inertia_kg_m2 = 0.4"},
      {"generator.inertia_kg_m2", "0.1", "generator.toml", "inertia_kg_m2 = 0.028", "inertia_kg_m2 = 0.1"},
      {"traction_motor.peak_torque_nm", "120", "traction_motor.toml", "peak_torque_nm = 160.0", "peak_torque_nm = 120"},
      {"battery.parallel_strings", "1", "battery.toml", "parallel_strings = 2", "parallel_strings = 1"},
      {"transmission.drag.0.constant_nm", "6", "pergear.toml", "constant_nm = 1.5", "constant_nm = 6"},
      {"control.engine_speed_control.kp_nm_per_rad_s", "4", "control.toml", "kp_nm_per_rad_s = 2.0",
       "kp_nm_per_rad_s = 4"},
      {"control.electric_propulsion.soc_min", "0.59", "control.toml", "soc_min = 0.45", "soc_min = 0.59"},
      {"driver.kp_n_per_m_s", "2000", "driver.toml", "kp_n_per_m_s = 8000.0", "kp_n_per_m_s = 2000"},
  };
  const fs::path root = hevsim::testing::temp_dir();
  const fs::path base = vehicle_copy(root / "base");
  const fs::path cycle = root / "short.csv";
  std::ofstream(cycle) << "time_s,speed_kmh\n0,0\n5,0\n15,30\n35,50\n45,20\n55,0\n60,0\n";
  const auto unchanged = run_copy(base, cycle);

  std::ostringstream spec;
  spec << "vehicle = \"" << base.string() << "\"\ncycles = [\"" << cycle.string() << "\"]\nsoc_start = 0.6\n"
       << "combine = \"list\"\n\n[variants]\n";
  // combine = "list": variant i sets key i to its value and every other key to its shipped value.
  const std::vector<std::string> shipped = {"1700.0", "0.20", "0.028", "160.0", "2", "1.5", "2.0", "0.45", "8000.0"};
  for (std::size_t k = 0; k < keys.size(); ++k) {
    spec << "\"" << keys[k].path << "\" = [";
    for (std::size_t i = 0; i < keys.size(); ++i) spec << (i ? ", " : "") << (i == k ? keys[k].value : shipped[k]);
    spec << "]\n";
  }
  std::ofstream(root / "spec.toml") << spec.str();
  const auto rows = run_sweep(load_sweep(root / "spec.toml"), 2);
  ASSERT_EQ(rows.size(), keys.size());

  for (std::size_t k = 0; k < keys.size(); ++k) {
    SCOPED_TRACE(keys[k].path);
    const fs::path edited = vehicle_copy(root / ("edited_" + std::to_string(k)));
    replace_once(edited.parent_path() / keys[k].file, keys[k].from, keys[k].to);
    const auto written = run_copy(edited, cycle);
    ASSERT_TRUE(rows[k].ok) << rows[k].error;
    EXPECT_EQ(rows[k].fuel_g, written.fuel_g);  // to the last digit
    EXPECT_EQ(rows[k].soc_end, written.soc_end);
    EXPECT_EQ(rows[k].trace_error_max_kmh, written.trace_error_max_kmh);
    EXPECT_TRUE(written.fuel_g != unchanged.fuel_g || written.soc_end != unchanged.soc_end) << "the key changes nothing";
  }
}

TEST(Sweep, AnOverrideOfAFileTheVehicleDoesNotReadIsRefused) {
  const fs::path root = hevsim::testing::temp_dir();
  const fs::path base = vehicle_copy(root / "base");
  const fs::path stray = root / "stray.toml";
  std::ofstream(stray) << "x = 1.0\n";
  const auto msg = hevsim::testing::error_of(
      [&] { hevsim::vehicle::load_vehicle(base, {{stray, "x", 2.0, std::nullopt}}); });
  EXPECT_NE(msg.find(stray.string() + ": x: override of a file that the vehicle does not read"), std::string::npos) << msg;
}

}  // namespace
