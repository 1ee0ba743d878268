#include "io/data_paths.h"

#include <algorithm>
#include <cstdlib>

#include "io/error.h"

namespace hevsim::io {

namespace fs = std::filesystem;

fs::path data_dir() {
  if (const char* env = std::getenv("HEVSIM_DATA"); env && *env) return env;
  return HEVSIM_DATA_DIR;
}

namespace {
std::vector<std::string> names_in(const fs::path& dir, bool folders, const std::string& ext) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (folders && e.is_directory() && fs::exists(e.path() / "vehicle.toml")) out.push_back(e.path().filename().string());
    if (!folders && e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
}  // namespace

std::vector<std::string> shipped_vehicles() { return names_in(data_dir() / "vehicles", true, ""); }
std::vector<std::string> shipped_cycles() { return names_in(data_dir() / "cycles", false, ".csv"); }

fs::path resolve_vehicle(const std::string& arg) {
  std::error_code ec;
  const fs::path p = arg;
  if (fs::is_regular_file(p, ec)) return p;
  if (fs::is_directory(p, ec) && fs::is_regular_file(p / "vehicle.toml", ec)) return p / "vehicle.toml";
  const fs::path shipped = data_dir() / "vehicles" / arg / "vehicle.toml";
  if (arg.find('/') == std::string::npos && fs::is_regular_file(shipped, ec)) return shipped;
  throw DataError(arg + ": no such vehicle (expected a vehicle.toml, a folder holding one, or a shipped vehicle: " +
                  join(shipped_vehicles()) + ")");
}

fs::path resolve_cycle(const std::string& arg) {
  std::error_code ec;
  const fs::path p = arg;
  if (fs::is_regular_file(p, ec)) return p;
  const fs::path shipped = data_dir() / "cycles" / (arg + ".csv");
  if (arg.find('/') == std::string::npos && fs::is_regular_file(shipped, ec)) return shipped;
  throw DataError(arg + ": no such drive cycle (expected a CSV file with time_s,speed_kmh or a shipped cycle: " +
                  join(shipped_cycles()) + ")");
}

}  // namespace hevsim::io
