#pragma once
// ECMS beside the DP bound (issue 19): the constant equivalence factor found per cycle by
// bisection so that the battery ends within a tolerance of where it started, and the ECMS
// variants' battery-corrected figures (the same SOC regression as the rule-based figure,
// compare.h).
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "hybrid/control/calibration.h"
#include "vehicle/vehicle.h"

namespace hevsim::optimal {

// The vehicle with its control.toml's [ecms] calibration, the strategy ECMS, and the given
// equivalence (constant with factor s; adaptive: the file's law).
vehicle::VehicleSpec with_ecms(const vehicle::VehicleSpec& spec, control::Equivalence equivalence,
                               std::optional<double> s = std::nullopt);

struct TuningSettings {
  double s_lo = 0.5, s_hi = 8.0;  // the bracket searched (delta SOC rises with s)
  double soc_tolerance = 0.005;   // |SOC_end - SOC_start| accepted
  int max_runs = 30;
};

struct EcmsTuning {
  bool found = false;
  double s = 0;  // the factor found (the closest one when not found)
  double soc_start = 0, soc_end = 0, fuel_l_per_100km = 0;
  int runs = 0;
  std::vector<std::pair<double, double>> evaluations;  // (s, delta SOC), in order
  nlohmann::json to_json() const;
};

// Bisection on s for one run of the cycle from soc_start (warm engine at engine_temp_c); when the
// bracket's ends do not straddle a balanced battery, or max_runs pass, found = false and s is the
// closest run's.
EcmsTuning tune_equivalence(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, double soc_start,
                            double engine_temp_c, std::optional<double> mass_kg = std::nullopt,
                            const TuningSettings& settings = {});

}  // namespace hevsim::optimal
