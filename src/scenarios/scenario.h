#pragma once
// Common pieces of the scenarios: loading a vehicle for a scenario run.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "hybrid/vehicle.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {

// Builds a fresh hybrid from a spec (every scenario run starts from a fresh vehicle so
// that runs are independent and deterministic).
std::unique_ptr<hybrid::HybridVehicle> build_hybrid(const vehicle::VehicleSpec& spec, std::optional<double> mass_kg = {});

using vehicle::role_file;
using vehicle::role_list;

}  // namespace hevsim::scenarios
