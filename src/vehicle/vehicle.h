#pragma once
// A vehicle: the parameters of its components, read from a vehicle.toml and the files it names.
//
// vehicle.toml keys: name, description, architecture ("power-split" or "conventional"), the
// component files engine, generator, traction_motor, battery (only for power-split), transmission
// and control (both architectures; only checked to exist here, read by their own libraries), and
// the [body] table. File names are relative to the vehicle file's folder.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "components/battery.h"
#include "components/body.h"
#include "components/engine.h"
#include "components/machine.h"

namespace hevsim::vehicle {

enum class Architecture { conventional, power_split };
const char* to_string(Architecture a);

struct VehicleSpec {
  std::filesystem::path file;  // the vehicle.toml
  std::string name;
  std::string description;
  Architecture architecture = Architecture::power_split;
  components::BodyParams body;
  std::optional<components::EngineParams> engine;
  std::optional<components::MachineParams> generator;       // PG
  std::optional<components::MachineParams> traction_motor;  // TM
  std::optional<components::BatteryParams> battery;
  std::filesystem::path transmission_file;
  std::filesystem::path control_file;
};

VehicleSpec load_vehicle(const std::filesystem::path& vehicle_toml);

// Masses, engine, machine and battery ratings, road load at 50/90/120 km/h on level road.
nlohmann::json key_figures(const VehicleSpec& v);

}  // namespace hevsim::vehicle
