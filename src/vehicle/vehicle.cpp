#include "vehicle/vehicle.h"

#include <cmath>

#include "components/load.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"

namespace hevsim::vehicle {

const char* to_string(Architecture a) {
  switch (a) {
    case Architecture::conventional: return "conventional";
    case Architecture::power_split: return "power-split";
  }
  return "?";
}

namespace {

std::filesystem::path driver_file(io::TomlReader& t) {
  return t.has("driver") ? t.file_path("driver") : io::data_dir() / "drivers" / "default.toml";
}

VehicleSpec read_vehicle(const std::filesystem::path& vehicle_toml) {
  auto t = io::TomlReader::open(vehicle_toml);
  VehicleSpec v;
  v.file = vehicle_toml;
  v.name = t.string("name");
  v.description = t.string("description");
  v.architecture = t.choice("architecture", {"power-split", "conventional"}) == "conventional"
                       ? Architecture::conventional
                       : Architecture::power_split;
  auto body = t.table("body");
  v.body = components::load_body(body);
  v.engine = components::load_engine(t.file_path("engine"));
  if (v.architecture == Architecture::power_split) {
    v.generator = components::load_machine(t.file_path("generator"));
    v.traction_motor = components::load_machine(t.file_path("traction_motor"));
    v.battery = components::load_battery(t.file_path("battery"));
  } else {
    for (const char* key : {"generator", "traction_motor", "battery"})
      if (t.has(key))
        t.fail(key, "expected no such component in a conventional vehicle (architecture = \"conventional\"), found one");
  }
  v.transmission_file = t.file_path("transmission");
  v.control_file = t.file_path("control");
  v.driver_file = driver_file(t);
  t.finish();

  v.transmission = transmission::load_description(v.transmission_file);
  if (v.architecture == Architecture::power_split) {
    v.hybrid_control = control::load_control_calibration(v.control_file);
  } else {
    const int gears = conventional::gear_count(v.transmission);
    if (gears == 0) io::fail(v.transmission_file, 0, "modes", "expected modes gear_1, gear_1_open, ... for a conventional car");
    v.conventional_control = conventional::load_conventional_calibration(v.control_file, gears);
  }
  v.driver = driver::load_driver(v.driver_file);
  return v;
}

}  // namespace

VehicleSpec load_vehicle(const std::filesystem::path& vehicle_toml, const std::vector<io::TomlOverride>& overrides) {
  const io::ScopedTomlOverrides scope(overrides);
  VehicleSpec v = read_vehicle(vehicle_toml);
  scope.require_all_applied();
  return v;
}

std::filesystem::path role_file(const std::filesystem::path& vehicle_toml, const std::string& role) {
  if (role == "vehicle") return vehicle_toml;
  auto t = io::TomlReader::open(vehicle_toml);
  if (role == "driver") return driver_file(t);
  for (const char* k : {"engine", "generator", "traction_motor", "battery", "transmission", "control"})
    if (role == k) return t.has(k) ? vehicle_toml.parent_path() / t.string(k) : std::filesystem::path{};
  return {};
}

namespace {
double round_to(double x, int digits) {
  const double f = std::pow(10.0, digits);
  return std::round(x * f) / f;
}

nlohmann::json machine_figures(const components::MachineParams& m) {
  const double base_speed = m.peak_power_w / m.peak_torque_nm;
  return {{"name", m.name},
          {"peak_torque_nm", round_to(m.peak_torque_nm, 1)},
          {"peak_power_kw", round_to(m.peak_power_w / 1e3, 2)},
          {"continuous_power_kw", round_to(m.continuous_power_w / 1e3, 2)},
          {"base_speed_rpm", round_to(base_speed * units::rad_s_to_rpm, 0)},
          {"max_speed_rpm", round_to(m.max_speed_rad_s * units::rad_s_to_rpm, 0)},
          {"limits_lifted", m.limits_lifted}};
}
}  // namespace

nlohmann::json key_figures(const VehicleSpec& v) {
  nlohmann::json j;
  j["name"] = v.name;
  j["description"] = v.description;
  j["architecture"] = to_string(v.architecture);
  j["test_mass_kg"] = v.body.test_mass_kg;
  j["gross_vehicle_mass_kg"] = v.body.gross_vehicle_mass_kg;
  if (v.engine) {
    const auto& e = *v.engine;
    j["engine"] = {{"name", e.name},
                   {"peak_power_kw", round_to(e.max_power_w / 1e3, 2)},
                   {"peak_power_rpm", round_to(e.max_power_speed_rad_s * units::rad_s_to_rpm, 0)},
                   {"peak_torque_nm", round_to(e.peak_torque_nm, 1)},
                   {"peak_torque_rpm", round_to(e.peak_torque_speed_rad_s * units::rad_s_to_rpm, 0)},
                   {"idle_speed_rpm", round_to(e.idle_speed_rad_s * units::rad_s_to_rpm, 0)},
                   {"max_speed_rpm", round_to(e.max_speed_rad_s * units::rad_s_to_rpm, 0)}};
  }
  if (v.generator) j["generator"] = machine_figures(*v.generator);
  if (v.traction_motor) j["traction_motor"] = machine_figures(*v.traction_motor);
  if (v.battery) {
    const components::Battery b(*v.battery);
    const auto at_50 = b.state_at(0.5);
    j["battery"] = {{"name", v.battery->name},
                    {"modules_in_series", v.battery->modules_in_series},
                    {"parallel_strings", v.battery->parallel_strings},
                    {"nominal_voltage_v", round_to(b.nominal_voltage_v(), 1)},
                    {"capacity_ah", round_to(b.capacity_ah(), 2)},
                    {"energy_kwh", round_to(b.energy_nominal_j() / units::kwh_to_j, 3)},
                    {"max_discharge_power_kw_at_soc_50", round_to(b.max_discharge_power_w(at_50) / 1e3, 2)},
                    {"max_discharge_limit_at_soc_50", to_string(b.evaluate(at_50, 1e12).limit)},
                    {"max_charge_power_kw_at_soc_50", round_to(b.max_charge_power_w(at_50) / 1e3, 2)},
                    {"soc_window", {v.battery->soc_min, v.battery->soc_max}}};
  }
  nlohmann::json road = nlohmann::json::array();
  for (double kmh : {50.0, 90.0, 120.0}) {
    const double speed = units::kmh(kmh);
    const double force = components::road_load_force_n(v.body, speed, 0.0, v.body.test_mass_kg);
    road.push_back({{"speed_kmh", kmh}, {"force_n", round_to(force, 1)}, {"power_kw", round_to(force * speed / 1e3, 2)}});
  }
  j["road_load_level_test_mass"] = road;
  j["transmission_file"] = v.transmission_file.string();
  j["control_file"] = v.control_file.string();
  j["driver_file"] = v.driver_file.string();
  return j;
}

}  // namespace hevsim::vehicle
