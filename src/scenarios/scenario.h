#pragma once
// Common pieces of the scenarios: loading a vehicle for a scenario run.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "sim/hybrid_vehicle.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {

// Builds a fresh hybrid from a spec (every scenario run starts from a fresh vehicle so
// that runs are independent and deterministic).
std::unique_ptr<sim::HybridVehicle> build_hybrid(const vehicle::VehicleSpec& spec, std::optional<double> mass_kg = {});

// The data file a ROLE of a data path "ROLE.KEY" names (sweep specs, dimensioning overrides):
// "vehicle" is vehicle.toml itself, engine, generator, traction_motor, battery, transmission
// and control the files vehicle.toml names for them. Empty when the role is unknown or the
// vehicle has no such file.
std::filesystem::path role_file(const std::filesystem::path& vehicle_toml, const std::string& role);
inline constexpr const char* role_list = "vehicle, engine, generator, traction_motor, battery, transmission, control";

}  // namespace hevsim::scenarios
