#pragma once
// The DP's optimal control sequence replayed through the forward model (issue 19): the strategy
// ECMS with its decisions read from the DP's trajectory (mode, engine on/off, engine speed and
// torque per stage; control/ecms.h, StrategyKind::replay), the driver model on the cycle, 0.01 s
// steps. Its fuel against the DP's own shows how far the quasi-static plant and the forward
// model agree on the same decisions.
#include <optional>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "optimal/dp.h"
#include "vehicle/vehicle.h"

namespace hevsim::optimal {

// The vehicle with the strategy replay following the DP's trajectory.
vehicle::VehicleSpec with_schedule(const vehicle::VehicleSpec& spec, const Result& dp);

struct ReplayResult {
  double fuel_g = 0, dp_fuel_g = 0;
  double error_percent = 0;  // (replay - DP) / DP
  double soc_start = 0, soc_end = 0, dp_soc_end = 0;
  int engine_starts = 0, dp_engine_starts = 0;
  double trace_error_max_kmh = 0;
  nlohmann::json to_json() const;
};

ReplayResult replay(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, const Result& dp,
                    double engine_temp_c, std::optional<double> mass_kg = std::nullopt);

}  // namespace hevsim::optimal
