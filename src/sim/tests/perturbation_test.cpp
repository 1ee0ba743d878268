// Property: every scalar numeric key of the reference hybrid's TOML files, set to 0, -1, a tiny,
// a huge value or NaN (a perturbed copy of the data folder), is either refused with its place
// (an io::DataError naming the file and line) or gives a short run with finite results and a
// closing energy audit. Bounded: a 25 s synthetic cycle at the default step, every key with
// all five values (about 555 runs, a few seconds; HEVSIM_PERTURB_SAMPLE=1 tries one value per
// key, in turn). Array values and CSV cells are left alone (the corpus and fuzzers cover those);
// HEVSIM_PERTURB_VERBOSE=1 prints each case's outcome.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/error.h"
#include "hybrid/simulation.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;

namespace {

const fs::path kData = HEVSIM_TEST_DATA_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Take-off, a little cruise, a stop: every mode gets a few seconds.
cycle::DriveCycle short_cycle() {
  cycle::DriveCycle c;
  c.name = "perturbation";
  const double v[] = {0, 0, 8, 16, 24, 32, 40, 45, 50, 50, 50, 45, 40, 32, 24, 16, 8, 0, 0, 0, 0, 10, 20, 10, 0, 0};
  for (std::size_t i = 0; i < std::size(v); ++i) {
    c.time_s.push_back(static_cast<double>(i));
    c.speed_m_s.push_back(v[i] / 3.6);
  }
  return c;
}

struct Key {
  std::string file;
  int line;
  std::string name;
};

// The scalar numeric assignments of a TOML file ("name = 12.5  # ..."), by line.
std::vector<Key> numeric_keys(const std::string& file, const std::string& text) {
  static const std::regex assignment(R"(^\s*([A-Za-z0-9_]+)\s*=\s*(-?[0-9][0-9_.eE+-]*)\s*(#.*)?$)");
  std::vector<Key> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::smatch m;
    if (std::regex_match(line, m, assignment)) out.push_back({file, n, m[1]});
  }
  return out;
}

std::string with_value(const std::string& text, int line_no, const std::string& value) {
  static const std::regex assignment(R"(^(\s*[A-Za-z0-9_]+\s*=\s*)(-?[0-9][0-9_.eE+-]*)(.*)$)");
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::smatch m;
    if (n == line_no && std::regex_match(line, m, assignment)) line = m[1].str() + value + m[3].str();
    out << line << "\n";
  }
  return out.str();
}

}  // namespace

TEST(Perturbation, EveryNumericKeyIsRefusedWithItsPlaceOrRunsSane) {
  const fs::path work = hevsim::testing::temp_dir() / "data";
  fs::remove_all(work);
  fs::copy(kData, work, fs::copy_options::recursive);
  const fs::path car = work / "vehicles" / "reference-hev";
  const std::vector<std::string> files = {"vehicle.toml", "engine.toml", "generator.toml", "traction_motor.toml",
                                          "battery.toml", "pergear.toml", "control.toml"};
  const std::vector<std::string> values = {"0", "-1", "1e-12", "1e12", "nan"};
  const bool all = std::getenv("HEVSIM_PERTURB_SAMPLE") == nullptr;
  const auto trace = short_cycle();
  sim::RunOptions run;
  run.record = false;

  int tried = 0, refused = 0, ran = 0;
  std::size_t k = 0;
  for (const auto& f : files) {
    const std::string original = read(car / f);
    for (const auto& key : numeric_keys(f, original)) {
      for (std::size_t v = 0; v < values.size(); ++v) {
        if (!all && v != k % values.size()) continue;
        const std::string value = values[v];
        std::ofstream(car / f, std::ios::binary | std::ios::trunc) << with_value(original, key.line, value);
        const std::string what = f + ":" + std::to_string(key.line) + " " + key.name + " = " + value;
        ++tried;
        try {
          const auto spec = vehicle::load_vehicle(car / "vehicle.toml");
          auto hybrid = hybrid::HybridVehicle::build(spec);
          const auto r = run_cycle(*hybrid, trace, run);
          ++ran;
          if (std::getenv("HEVSIM_PERTURB_VERBOSE")) std::cout << what << ": ran\n";
          // run_cycle refuses a run with non-finite figures or an audit that does not close; a
          // run that gets here must have both.
          EXPECT_TRUE(std::isfinite(r.summary.fuel_g) && std::isfinite(r.summary.soc_end)) << what;
          EXPECT_LE(std::abs(r.summary.audit.residual_relative()), sim::max_audit_residual) << what;
        } catch (const io::DataError& e) {
          ++refused;
          if (std::getenv("HEVSIM_PERTURB_VERBOSE")) std::cout << what << ": " << e.what() << "\n";
          // Refused with its place: a file of the vehicle and a line ("name.toml:12:" or "x.csv:3:").
          const std::string msg = e.what();
          EXPECT_TRUE(std::regex_search(msg, std::regex(R"([A-Za-z0-9_]+\.(toml|csv):[1-9][0-9]*:)")))
              << what << "\n  refused without a place: " << msg;
        } catch (const std::exception& e) {
          ADD_FAILURE() << what << "\n  not a data error: " << e.what();
        }
      }
      ++k;
    }
    std::ofstream(car / f, std::ios::binary | std::ios::trunc) << original;
  }
  std::cout << "perturbation: " << tried << " runs, " << refused << " refused with their place, " << ran
            << " ran sane (" << k << " keys)\n";
  EXPECT_GT(k, 100u);  // the regex still finds the keys of the shipped files
  EXPECT_GT(refused, 0);
  EXPECT_GT(ran, 0);
}
