#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/battery.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

using namespace hevsim;
namespace ht = hevsim::testing;
using ht::error_of;
namespace fs = std::filesystem;

namespace {
// A copy of the shipped reference-hev folder beside a link to the shipped components, with empty
// placeholders for the transmission and control files when they are not shipped (yet).
fs::path reference_copy() {
  const fs::path data = HEVSIM_TEST_DATA_DIR;
  const fs::path root = ht::temp_dir() / "data";
  fs::remove_all(root);
  fs::create_directories(root / "vehicles");
  fs::create_directory_symlink(data / "components", root / "components");
  fs::copy(data / "vehicles" / "reference-hev", root / "vehicles" / "reference-hev", fs::copy_options::recursive);
  for (const char* name : {"pergear.toml", "control.toml"})
    if (!fs::exists(root / "vehicles" / "reference-hev" / name)) std::ofstream(root / "vehicles" / "reference-hev" / name);
  return root / "vehicles" / "reference-hev" / "vehicle.toml";
}

void edit(const fs::path& file, const std::string& from, const std::string& to) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(file) << text;
}

int line_of(const fs::path& file, const std::string& needle) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) return n;
  return 0;
}
}  // namespace

TEST(Vehicle, LoadsTheShippedReferenceHybrid) {
  const auto file = reference_copy();
  const auto v = vehicle::load_vehicle(file);
  EXPECT_EQ(v.name, "reference-hev");
  EXPECT_EQ(v.architecture, vehicle::Architecture::power_split);
  ASSERT_TRUE(v.engine && v.generator && v.traction_motor && v.battery);
  EXPECT_EQ(v.transmission_file, file.parent_path() / "pergear.toml");
  EXPECT_EQ(v.control_file, file.parent_path() / "control.toml");
  EXPECT_DOUBLE_EQ(v.body.test_mass_kg, 1700.0);
  EXPECT_DOUBLE_EQ(v.generator->peak_torque_nm, 150.0);
  EXPECT_DOUBLE_EQ(v.traction_motor->peak_torque_nm, 160.0);
}

TEST(Vehicle, KeyFiguresOfTheReferenceHybrid) {
  const auto k = vehicle::key_figures(vehicle::load_vehicle(reference_copy()));
  EXPECT_NEAR(k["battery"]["energy_kwh"].get<double>(), 3.5, 0.03 * 3.5);
  EXPECT_NEAR(k["battery"]["nominal_voltage_v"].get<double>(), 288.0, 1e-9);
  EXPECT_NEAR(k["battery"]["capacity_ah"].get<double>(), 12.0, 1e-9);
  EXPECT_NEAR(k["battery"]["max_discharge_power_kw_at_soc_50"].get<double>(), 35.0, 1e-9);
  EXPECT_NEAR(k["engine"]["peak_power_kw"].get<double>(), 96.0, 0.02 * 96.0);
  EXPECT_NEAR(k["engine"]["peak_power_rpm"].get<double>(), 4250.0, 1.0);
  EXPECT_NEAR(k["engine"]["peak_torque_nm"].get<double>(), 308.0, 0.5);
  EXPECT_NEAR(k["engine"]["peak_torque_rpm"].get<double>(), 2000.0, 1.0);
  EXPECT_NEAR(k["generator"]["peak_power_kw"].get<double>(), 50.0, 1e-9);
  EXPECT_NEAR(k["traction_motor"]["peak_torque_nm"].get<double>(), 160.0, 1e-9);
  const auto& road = k["road_load_level_test_mass"];
  ASSERT_EQ(road.size(), 3u);
  EXPECT_NEAR(road[0]["force_n"].get<double>(), 232.3, 0.1);  // 158.4 N rolling + 73.8 N aero
  EXPECT_NEAR(road[1]["force_n"].get<double>(), 397.7, 0.1);
  EXPECT_NEAR(road[2]["force_n"].get<double>(), 583.8, 0.1);
  EXPECT_NEAR(road[2]["power_kw"].get<double>(), 19.46, 0.01);
}

TEST(Vehicle, ConventionalCarHasNoHybridParts) {
  const auto file = reference_copy();
  edit(file, "architecture = \"power-split\"", "architecture = \"conventional\"");
  EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
            file.string() + ":" + std::to_string(line_of(file, "generator =")) +
                ": generator: expected no such component in a conventional vehicle (architecture = \"conventional\"), found one");
  for (const char* key : {"generator = ", "traction_motor = ", "battery = "}) edit(file, key, std::string("# ") + key);
  // The hybrid's transmission is no gearbox: refused at its file, before its calibration is read.
  EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
            file.parent_path().string() + "/pergear.toml: modes: expected modes gear_1, gear_1_open, ... for a conventional car");
  const fs::path conventional = fs::path(HEVSIM_TEST_DATA_DIR) / "vehicles" / "conventional-120kw";
  edit(file, "\"pergear.toml\"", "\"" + (conventional / "gearbox.toml").string() + "\"");
  edit(file, "\"control.toml\"", "\"" + (conventional / "control.toml").string() + "\"");
  const auto v = vehicle::load_vehicle(file);
  EXPECT_TRUE(v.conventional_control && !v.hybrid_control);
  EXPECT_EQ(conventional::gear_count(v.transmission), 5);
  EXPECT_EQ(v.architecture, vehicle::Architecture::conventional);
  EXPECT_TRUE(v.engine.has_value());
  EXPECT_FALSE(v.generator || v.traction_motor || v.battery);
  const auto k = vehicle::key_figures(v);
  EXPECT_FALSE(k.contains("battery"));
  EXPECT_TRUE(k.contains("engine"));
}

TEST(Vehicle, BadVehicleFilesGiveThePreciseMessage) {
  {
    const auto file = reference_copy();
    edit(file, "test_mass_kg = 1700.0", "test_mass_kg = -1700.0");
    EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
              file.string() + ":" + std::to_string(line_of(file, "test_mass_kg")) +
                  ": body.test_mass_kg: expected a number in [100, 100000], found the number -1700");
  }
  {
    const auto file = reference_copy();
    edit(file, "architecture = \"power-split\"", "architecture = \"series\"");
    EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
              file.string() + ":" + std::to_string(line_of(file, "architecture")) +
                  ": architecture: expected one of \"power-split\", \"conventional\", found \"series\"");
  }
  {
    const auto file = reference_copy();
    fs::remove(file.parent_path() / "pergear.toml");
    EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
              file.string() + ":" + std::to_string(line_of(file, "transmission =")) +
                  ": transmission: expected the name of an existing file (relative to this file's folder), found "
                  "\"pergear.toml\" (no file at " + (file.parent_path() / "pergear.toml").string() + ")");
  }
  {
    const auto file = reference_copy();
    edit(file, "name = \"reference-hev\"", "name = \"reference-hev\"\nmass_kg = 1700");
    EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
              file.string() + ":" + std::to_string(line_of(file, "mass_kg = 1700")) +
                  ": mass_kg: unknown key (not part of this file's format; check its spelling)");
  }
  {
    const auto file = reference_copy();
    edit(file, "description = ", "# description = ");
    EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
              file.string() + ":1: description: missing key (expected a string)");
  }
  {  // an error inside a component file names that file
    const auto file = reference_copy();
    const auto battery = file.parent_path() / "battery.toml";
    edit(battery, "parallel_strings = 2", "parallel_strings = 0");
    EXPECT_EQ(error_of([&] { vehicle::load_vehicle(file); }),
              battery.string() + ":" + std::to_string(line_of(battery, "parallel_strings")) +
                  ": parallel_strings: expected an integer in [1, 1000], found the integer 0");
  }
  EXPECT_EQ(error_of([&] { vehicle::load_vehicle("/nonexistent/vehicle.toml"); }),
            "/nonexistent/vehicle.toml: cannot open the file (expected an existing, readable TOML file)");
}
