#pragma once
// The DP's optimal control sequence replayed through the forward model (issue 19): the strategy
// ECMS with its decisions read from the DP's trajectory (mode, engine on/off, engine speed and
// torque per stage; control/ecms.h, StrategyKind::replay), the driver model on the cycle, 0.01 s
// steps. Its fuel against the DP's own shows how far the quasi-static plant and the forward
// model agree on the same decisions.
#include <optional>
#include <span>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "optimal/dp.h"
#include "sim/energy_audit.h"
#include "sim/time_series.h"
#include "vehicle/vehicle.h"

namespace hevsim::optimal {

// The vehicle with the strategy replay following the DP's trajectory; crank_lead_s per stage
// (empty: none) how long before the stage's start the engine is cranked for a start there.
vehicle::VehicleSpec with_schedule(const vehicle::VehicleSpec& spec, const Result& dp,
                                   std::span<const double> crank_lead_s = {});

struct ReplayResult {
  double fuel_g = 0, dp_fuel_g = 0;
  double error_percent = 0;  // (replay - DP) / DP
  // The replay's fuel corrected to the DP's end SOC at the DP's own value of charge (the slope
  // of its cost-to-go at the start, g per unit SOC, over +-0.01 SOC), and its error against the DP.
  double soc_value_g = 0, corrected_fuel_g = 0, corrected_error_percent = 0;
  double soc_start = 0, soc_end = 0, dp_soc_end = 0;
  int engine_starts = 0, dp_engine_starts = 0;
  double trace_error_max_kmh = 0;
  sim::EnergyAudit audit;  // the forward run's energy audit
  sim::TimeSeries series;  // the forward run's time series (when recorded)
  nlohmann::json to_json() const;
};

// record: keep the forward run's time series, one sample per simulation step.
ReplayResult replay(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, const Result& dp,
                    double engine_temp_c, std::optional<double> mass_kg = std::nullopt, bool record = false);

}  // namespace hevsim::optimal
