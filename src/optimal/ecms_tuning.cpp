#include "optimal/ecms_tuning.h"

#include <cmath>

#include "io/error.h"
#include "scenarios/fuel.h"

namespace hevsim::optimal {

vehicle::VehicleSpec with_ecms(const vehicle::VehicleSpec& spec, control::Equivalence equivalence, std::optional<double> s) {
  if (!spec.hybrid_control) throw io::DataError(spec.file.string() + ": ECMS needs a power-split hybrid's control calibration");
  vehicle::VehicleSpec v = spec;
  auto& cal = *v.hybrid_control;
  cal.strategy = control::StrategyKind::ecms;
  cal.ecms.equivalence = equivalence;
  if (s) cal.ecms.s = *s;
  return v;
}

nlohmann::json EcmsTuning::to_json() const {
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& [s_, d] : evaluations) ev.push_back({{"s", s_}, {"delta_soc", d}});
  return {{"found", found},       {"s", s},
          {"soc_start", soc_start}, {"soc_end", soc_end},
          {"fuel_l_per_100km", fuel_l_per_100km}, {"runs", runs},
          {"evaluations", ev}};
}

EcmsTuning tune_equivalence(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, double soc_start,
                            double engine_temp_c, std::optional<double> mass_kg, const TuningSettings& settings) {
  EcmsTuning t;
  t.soc_start = soc_start;
  double best_abs = INFINITY;
  auto run = [&](double s) {
    const auto v = with_ecms(spec, control::Equivalence::constant, s);
    scenarios::FuelRunner r;
    r.spec = &v;
    r.mass_kg = mass_kg;
    const auto sum = r.run(cycle, soc_start, engine_temp_c);
    const double delta = sum.soc_end - sum.soc_start;
    ++t.runs;
    t.evaluations.emplace_back(s, delta);
    if (std::abs(delta) < best_abs) {
      best_abs = std::abs(delta);
      t.s = s;
      t.soc_end = sum.soc_end;
      t.fuel_l_per_100km = sum.fuel_l_per_100km;
    }
    return delta;
  };
  double lo = settings.s_lo, hi = settings.s_hi;
  const double d_lo = run(lo);
  if (std::abs(d_lo) <= settings.soc_tolerance) return t.found = true, t;
  const double d_hi = run(hi);
  if (std::abs(d_hi) <= settings.soc_tolerance) return t.found = true, t;
  // Not bracketed (a cycle the factor cannot balance within the bracket): the closest run, not found.
  if (!(d_lo < 0 && d_hi > 0)) return t;
  while (t.runs < settings.max_runs) {
    const double mid = 0.5 * (lo + hi);
    const double d = run(mid);
    if (std::abs(d) <= settings.soc_tolerance) {
      t.found = true;
      break;
    }
    (d < 0 ? lo : hi) = mid;
  }
  return t;
}

}  // namespace hevsim::optimal
