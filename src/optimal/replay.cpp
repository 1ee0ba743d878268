#include "optimal/replay.h"

#include <memory>

#include "io/error.h"
#include "scenarios/fuel.h"

namespace hevsim::optimal {

vehicle::VehicleSpec with_schedule(const vehicle::VehicleSpec& spec, const Result& dp) {
  if (!spec.hybrid_control) throw io::DataError(spec.file.string() + ": the replay needs a power-split hybrid's control calibration");
  auto schedule = std::make_shared<std::vector<control::ScheduleEntry>>();
  schedule->reserve(dp.trajectory.size());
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
    schedule->push_back(e);
  }
  vehicle::VehicleSpec v = spec;
  v.hybrid_control->strategy = control::StrategyKind::replay;
  v.hybrid_control->schedule = std::move(schedule);
  return v;
}

nlohmann::json ReplayResult::to_json() const {
  return {{"method", "the DP's trajectory (mode, engine on/off, speed, torque per stage) through the forward model"},
          {"fuel_g", fuel_g},
          {"dp_fuel_g", dp_fuel_g},
          {"error_percent", error_percent},
          {"soc_start", soc_start},
          {"soc_end", soc_end},
          {"dp_soc_end", dp_soc_end},
          {"engine_starts", engine_starts},
          {"dp_engine_starts", dp_engine_starts},
          {"trace_error_max_kmh", trace_error_max_kmh}};
}

ReplayResult replay(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, const Result& dp,
                    double engine_temp_c, std::optional<double> mass_kg) {
  const auto v = with_schedule(spec, dp);
  scenarios::FuelRunner r;
  r.spec = &v;
  r.mass_kg = mass_kg;
  const auto s = r.run(cycle, dp.soc_start, engine_temp_c);
  ReplayResult out;
  out.fuel_g = s.fuel_g;
  out.dp_fuel_g = dp.fuel_g;
  out.error_percent = 100.0 * (s.fuel_g - dp.fuel_g) / dp.fuel_g;
  out.soc_start = s.soc_start;
  out.soc_end = s.soc_end;
  out.dp_soc_end = dp.soc_end;
  out.engine_starts = s.engine_starts;
  out.dp_engine_starts = dp.engine_starts;
  out.trace_error_max_kmh = s.trace_error_max_kmh;
  return out;
}

}  // namespace hevsim::optimal
