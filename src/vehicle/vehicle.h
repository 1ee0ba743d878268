#pragma once
// A vehicle as data: everything its files say, read once into one plain description, from
// which the simulated vehicle is built without touching a file.
//
// vehicle.toml keys: name, description, architecture ("power-split" or "conventional"), the
// component files engine, generator, traction_motor, battery (only for power-split), transmission
// and control (both architectures), optionally driver (default data/drivers/default.toml), and
// the [body] table. File names are relative to the vehicle file's folder. The control file is
// read by the architecture's calibration loader, the SOCograms and maps it names with it.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "components/battery.h"
#include "components/body.h"
#include "components/engine.h"
#include "components/machine.h"
#include "hybrid/control/calibration.h"
#include "conventional/calibration.h"
#include "driver/driver.h"
#include "io/toml_reader.h"
#include "transmission/description.h"

namespace hevsim::vehicle {

enum class Architecture { conventional, power_split };
const char* to_string(Architecture a);

// How a simulated vehicle is built from its description, beyond the description itself.
struct BuildOptions {
  std::optional<double> mass_kg;     // overrides the vehicle's test mass
  bool lift_machine_limits = false;  // dimensioning runs: no machine torque limits
};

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
  transmission::TransmissionDescription transmission;
  std::optional<control::ControlCalibration> hybrid_control;             // power-split
  std::optional<conventional::ConventionalCalibration> conventional_control;  // conventional
  driver::DriverParams driver;
  std::filesystem::path transmission_file, control_file, driver_file;
};

// Reads vehicle.toml and every file it names. `overrides` (sweeps, dimensioning) replace keys of
// any of those files; each must reach a file the vehicle reads, else a DataError names it.
VehicleSpec load_vehicle(const std::filesystem::path& vehicle_toml, const std::vector<io::TomlOverride>& overrides = {});

// The data file of a ROLE of a data path "ROLE.KEY" (sweep specs, dimensioning overrides):
// "vehicle" is vehicle.toml itself; engine, generator, traction_motor, battery, transmission,
// control and driver the files vehicle.toml names for them. Empty when the role is unknown or
// the vehicle has no such file.
std::filesystem::path role_file(const std::filesystem::path& vehicle_toml, const std::string& role);
inline constexpr const char* role_list = "vehicle, engine, generator, traction_motor, battery, transmission, control, driver";

// Masses, engine, machine and battery ratings, road load at 50/90/120 km/h on level road.
nlohmann::json key_figures(const VehicleSpec& v);

}  // namespace hevsim::vehicle
