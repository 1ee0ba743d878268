// hevsim check VEHICLE [--json]: loads a vehicle strictly (every file a run reads), assembles it as
// a run would (derived figures, the variogram) and prints its key figures.
#include <fmt/format.h>

#include <iostream>

#include "cli/command.h"
#include "io/data_paths.h"
#include "conventional/vehicle.h"
#include "hybrid/vehicle.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

void print_table(const nlohmann::json& k) {
  auto row = [](const std::string& what, const std::string& value) { std::cout << fmt::format("  {:<34} {}\n", what, value); };
  std::cout << fmt::format("{} ({})\n{}\n", k["name"].get<std::string>(), k["architecture"].get<std::string>(),
                           k["description"].get<std::string>());
  std::cout << "body\n";
  row("test mass", fmt::format("{:.0f} kg", k["test_mass_kg"].get<double>()));
  row("gross vehicle mass", fmt::format("{:.0f} kg", k["gross_vehicle_mass_kg"].get<double>()));
  if (k.contains("engine")) {
    const auto& e = k["engine"];
    std::cout << "engine: " << e["name"].get<std::string>() << "\n";
    row("peak power", fmt::format("{:.1f} kW @ {:.0f} rpm", e["peak_power_kw"].get<double>(), e["peak_power_rpm"].get<double>()));
    row("peak torque", fmt::format("{:.1f} Nm @ {:.0f} rpm", e["peak_torque_nm"].get<double>(), e["peak_torque_rpm"].get<double>()));
    row("idle / max speed", fmt::format("{:.0f} / {:.0f} rpm", e["idle_speed_rpm"].get<double>(), e["max_speed_rpm"].get<double>()));
  }
  for (const char* m : {"generator", "traction_motor"}) {
    if (!k.contains(m)) continue;
    const auto& g = k[m];
    std::cout << m << ": " << g["name"].get<std::string>() << "\n";
    row("peak torque / power", fmt::format("{:.0f} Nm / {:.1f} kW (continuous {:.1f} kW)", g["peak_torque_nm"].get<double>(),
                                           g["peak_power_kw"].get<double>(), g["continuous_power_kw"].get<double>()));
    row("base / max speed", fmt::format("{:.0f} / {:.0f} rpm{}", g["base_speed_rpm"].get<double>(), g["max_speed_rpm"].get<double>(),
                                        g["limits_lifted"].get<bool>() ? " (limits lifted)" : ""));
  }
  if (k.contains("battery")) {
    const auto& b = k["battery"];
    std::cout << "battery: " << b["name"].get<std::string>() << "\n";
    row("modules", fmt::format("{} in series x {} strings", b["modules_in_series"].get<int>(), b["parallel_strings"].get<int>()));
    row("nominal voltage / capacity", fmt::format("{:.0f} V / {:.1f} Ah", b["nominal_voltage_v"].get<double>(), b["capacity_ah"].get<double>()));
    row("energy (nominal)", fmt::format("{:.2f} kWh", b["energy_kwh"].get<double>()));
    row("max discharge power at 50 % SOC", fmt::format("{:.1f} kW ({} limit)", b["max_discharge_power_kw_at_soc_50"].get<double>(),
                                                       b["max_discharge_limit_at_soc_50"].get<std::string>()));
    row("max charge power at 50 % SOC", fmt::format("{:.1f} kW", b["max_charge_power_kw_at_soc_50"].get<double>()));
    row("SOC window", fmt::format("{:.2f} - {:.2f}", b["soc_window"][0].get<double>(), b["soc_window"][1].get<double>()));
  }
  std::cout << "road load, level road, test mass\n";
  for (const auto& r : k["road_load_level_test_mass"])
    row(fmt::format("at {:.0f} km/h", r["speed_kmh"].get<double>()),
        fmt::format("{:.1f} N, {:.2f} kW", r["force_n"].get<double>(), r["power_kw"].get<double>()));
  std::cout << "files\n";
  row("transmission", k["transmission_file"].get<std::string>());
  row("control", k["control_file"].get<std::string>());
  row("driver", k["driver_file"].get<std::string>());
}

const CommandRegistration check_command(10, "check", [](CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Load a vehicle strictly and print its key figures");
  auto vehicle = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("VEHICLE", *vehicle, "vehicle.toml, a folder holding one, or a shipped vehicle name")->required();
  cmd->add_flag("--json", *json, "Print as JSON");
  cmd->callback([vehicle, json] {
    const auto spec = vehicle::load_vehicle(io::resolve_vehicle(*vehicle));
    // What only the assembled vehicle can check (synchronous points, the variogram, gear ratios).
    if (spec.architecture == vehicle::Architecture::power_split)
      hybrid::HybridVehicle::build(spec);
    else
      conventional::ConventionalVehicle::build(spec);
    const auto figures = vehicle::key_figures(spec);
    if (*json)
      print_json(figures);
    else
      print_table(figures);
  });
});

}  // namespace
}  // namespace hevsim::cli
