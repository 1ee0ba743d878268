#include "optimal/replay.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "io/error.h"
#include "hybrid/simulation.h"
#include "scenarios/fuel.h"
#include "scenarios/scenario.h"

namespace hevsim::optimal {

vehicle::VehicleSpec with_schedule(const vehicle::VehicleSpec& spec, const Result& dp, std::span<const double> crank_lead_s) {
  if (!spec.hybrid_control) throw io::DataError(spec.file.string() + ": the replay needs a power-split hybrid's control calibration");
  auto schedule = std::make_shared<std::vector<control::ScheduleEntry>>();
  schedule->reserve(dp.trajectory.size() + crank_lead_s.size());
  using control::OperatingMode;
  for (const auto& p : dp.trajectory) {
    const auto m = p.control.mode;
    control::ScheduleEntry e;
    e.time_s = p.stage.time_s;
    e.transmission_mode = m == OperatingMode::electric_1 || m == OperatingMode::hybrid_1 ? 0
                          : m == OperatingMode::lockup                                 ? 2
                                                                                       : 1;
    e.engine_on = p.control.fuel_on;
    e.engine_rad_s = p.control.engine_speed_rad_s;
    e.engine_nm = p.control.engine_torque_nm;
    // A start cranked ahead: the stage's decision from its lead before the stage (an entry holds
    // from its time on), so that the engine fires when the DP has it running.
    const std::size_t k = static_cast<std::size_t>(&p - dp.trajectory.data());
    if (k < crank_lead_s.size() && crank_lead_s[k] > 0) {
      control::ScheduleEntry ahead = e;
      ahead.time_s = e.time_s - crank_lead_s[k];
      schedule->push_back(ahead);
    }
    schedule->push_back(e);
  }
  vehicle::VehicleSpec v = spec;
  v.hybrid_control->strategy = control::StrategyKind::replay;
  v.hybrid_control->schedule = std::move(schedule);
  return v;
}

namespace {
// The fuel a unit of SOC at the start is worth to the DP: the cost-to-go's slope at SOC_0
// (-dJ/dSOC), a central difference over +-0.01 SOC of nodes (the grid's step would be noisy).
double soc_value_g(const Result& dp) {
  const auto& J = dp.cost_to_go_start;
  if (J.size() < 3 || !(dp.soc_step > 0)) return 0.0;
  const double x = (dp.soc_start - dp.grid.soc_min) / dp.soc_step;
  const auto half = std::max<std::ptrdiff_t>(1, std::llround(0.01 / dp.soc_step));
  const auto n = static_cast<std::ptrdiff_t>(J.size());
  const auto mid = std::clamp<std::ptrdiff_t>(std::llround(x), 1, n - 2);
  const auto lo = std::max<std::ptrdiff_t>(0, mid - half), hi = std::min<std::ptrdiff_t>(n - 1, mid + half);
  const double jl = J[static_cast<std::size_t>(lo)], jh = J[static_cast<std::size_t>(hi)];
  if (!std::isfinite(jl) || !std::isfinite(jh)) return 0.0;
  return -(jh - jl) / (static_cast<double>(hi - lo) * dp.soc_step);
}
}  // namespace

nlohmann::json ReplayResult::to_json() const {
  return {{"method", "the DP's trajectory (mode, engine on/off, speed, torque per stage) through the forward model"},
          {"fuel_g", fuel_g},
          {"dp_fuel_g", dp_fuel_g},
          {"error_percent", error_percent},
          {"soc_value_g", soc_value_g},
          {"corrected_fuel_g", corrected_fuel_g},
          {"corrected_error_percent", corrected_error_percent},
          {"soc_start", soc_start},
          {"soc_end", soc_end},
          {"dp_soc_end", dp_soc_end},
          {"engine_starts", engine_starts},
          {"dp_engine_starts", dp_engine_starts},
          {"trace_error_max_kmh", trace_error_max_kmh},
          {"audit", audit.to_json()}};
}

ReplayResult replay(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, const Result& dp,
                    double engine_temp_c, std::optional<double> mass_kg, bool record) {
  sim::RunOptions o;
  o.soc_start = dp.soc_start;
  o.engine_temp_c = engine_temp_c;
  o.record = true;
  o.record_interval_s = o.dt_s;
  // First with the engine cranked at the schedule's start times, to learn how long each start
  // takes; then again with each start cranked that much earlier, so that the engine runs when
  // the DP has it running (the DP's starts are instantaneous).
  auto first = hybrid::run_cycle(*scenarios::build_hybrid(with_schedule(spec, dp), mass_kg), cycle, o);
  const auto time = first.series.column("time_s");
  const auto state = first.series.column("engine_state");
  const auto running = static_cast<double>(static_cast<int>(control::EngineState::running));
  std::vector<double> lead(dp.trajectory.size(), 0.0);
  std::size_t j = 0;
  for (std::size_t k = 1; k < dp.trajectory.size(); ++k) {
    const auto& p = dp.trajectory[k];
    if (!p.control.fuel_on || dp.trajectory[k - 1].control.fuel_on) continue;
    const double t0 = p.stage.time_s;
    while (j < time.size() && time[j] < t0) ++j;
    std::size_t i = j;
    while (i < time.size() && state[i] != running) ++i;
    // At most the stage before (whose own decision the cranking replaces).
    if (i < time.size()) lead[k] = std::min(time[i] - t0, dp.trajectory[k - 1].stage.dt_s);
  }
  o.record = record;
  auto run = hybrid::run_cycle(*scenarios::build_hybrid(with_schedule(spec, dp, lead), mass_kg), cycle, o);
  const auto& s = run.summary;
  ReplayResult out;
  out.audit = s.audit;
  out.series = std::move(run.series);
  out.fuel_g = s.fuel_g;
  out.dp_fuel_g = dp.fuel_g;
  out.error_percent = 100.0 * (s.fuel_g - dp.fuel_g) / dp.fuel_g;
  out.soc_value_g = soc_value_g(dp);
  out.corrected_fuel_g = s.fuel_g + out.soc_value_g * (dp.soc_end - s.soc_end);
  out.corrected_error_percent = 100.0 * (out.corrected_fuel_g - dp.fuel_g) / dp.fuel_g;
  out.soc_start = s.soc_start;
  out.soc_end = s.soc_end;
  out.dp_soc_end = dp.soc_end;
  out.engine_starts = s.engine_starts;
  out.dp_engine_starts = dp.engine_starts;
  out.trace_error_max_kmh = s.trace_error_max_kmh;
  return out;
}

}  // namespace hevsim::optimal
