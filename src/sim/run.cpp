#include "sim/run.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/error.h"

namespace hevsim::sim {

using units::m_s_to_kmh;

DrivelineSample driveline_sample(const DrivelineReading& d) {
  const double w_torque = wheel_drive_torque_nm(d.transmission, d.step, d.applied_nm, d.wheels);
  DrivelineSample x{};
  x.time_s = d.totals.time_s;
  x.target_speed_kmh = d.target_speed_m_s * m_s_to_kmh;
  x.speed_kmh = d.speed_m_s * m_s_to_kmh;
  x.acceleration_m_s2 = d.acceleration_m_s2;
  x.distance_m = d.totals.distance_m;
  x.grade_percent = d.grade * 100.0;
  x.pedal = d.command.pedal;
  x.brake = d.command.brake;
  x.friction_brake_torque_nm = std::abs(d.step.wheel_brake_nm);
  x.wheel_torque_nm = w_torque;
  x.traction_force_n = w_torque / d.wheel_radius_m;
  x.transmission_drag_w = d.step.drag_loss_w;
  return x;
}

cycle::DriveCycle repeated(const cycle::DriveCycle& c, int n) {
  if (n <= 1) return c;
  cycle::DriveCycle r;
  r.name = c.name + " x" + std::to_string(n);
  const double T = c.duration_s();
  for (int k = 0; k < n; ++k)
    for (std::size_t i = (k == 0 ? 0 : 1); i < c.time_s.size(); ++i) {
      r.time_s.push_back(c.time_s[i] + k * T);
      r.speed_m_s.push_back(c.speed_m_s[i]);
      if (!c.grade.empty()) r.grade.push_back(c.grade[i]);
    }
  return r;
}

void check_step(double dt_s) {
  if (!(dt_s >= min_step_s && dt_s <= max_step_s))
    throw io::DataError(fmt::format("step {} s: expected a step in {} .. {} s (the range in which the model is valid)",
                                    dt_s, min_step_s, max_step_s));
}

void check_rollback(const std::string& cycle, double min_speed_m_s, double at_s) {
  if (min_speed_m_s < -max_rollback_m_s)
    throw io::DataError(fmt::format("{}: the car rolled backwards (to {:.2f} km/h at {:.1f} s) against the driver's "
                                    "demand: a failed take-off, not a valid run",
                                    cycle, min_speed_m_s * 3.6, at_s));
}

void check_takeoff(const std::string& cycle, double stall_s, double at_s) {
  if (stall_s > max_takeoff_stall_s)
    throw io::DataError(fmt::format("{}: the car could not take off: the hill hold held it at rest against full pedal "
                                    "for {:.1f} s (until {:.1f} s; the powertrain cannot move it up the grade): not a "
                                    "valid run",
                                    cycle, stall_s, at_s));
}

void check_recording(const std::string& cycle, double duration_s, const RunOptions& o) {
  if (!o.record) return;
  const double samples = duration_s / std::max(o.record_interval_s, o.dt_s);
  if (samples > max_recorded_samples)
    throw io::DataError(fmt::format("{}: a time series of {:.3g} s at {} s would hold {:.3g} samples (about {:.0f} MB as "
                                    "CSV), more than the {:.0e} a run records: run it without a time series (no "
                                    "--out, --report or --mat) or a shorter cycle",
                                    cycle, duration_s, std::max(o.record_interval_s, o.dt_s), samples,
                                    samples * 560.0 / 1e6, max_recorded_samples));
}

void check_run(const RunSummary& s) {
  const std::string run = fmt::format("{} on {} (dt {} s, mass {} kg)", s.vehicle, s.cycle, s.dt_s, s.mass_kg);
  const double figures[] = {s.fuel_g, s.distance_m, s.soc_end, s.engine_temp_end_c, s.trace_error_rms_kmh,
                            s.audit.sources_j(), s.audit.sinks_j()};
  for (double f : figures)
    if (!std::isfinite(f))
      throw io::DataError(run + ": the run produced a non-finite result (NaN or infinity): not a valid run; check the "
                                "vehicle data");
  const double r = s.audit.residual_relative();
  if (!(std::abs(r) <= max_audit_residual))
    throw io::DataError(fmt::format("{}: the energy audit does not close (residual {:.2e} of the turnover, beyond {:.0e}): "
                                    "not a valid run; check the step and the vehicle data",
                                    run, r, max_audit_residual));
}

nlohmann::json RunSummary::to_json() const {
  nlohmann::json modes = nlohmann::json::object();
  for (const auto& [mode, t] : mode_time_s) modes[mode] = t;
  nlohmann::json missed = nlohmann::json::array();
  for (const auto& [from, to] : missed_intervals_s) missed.push_back({{"from_s", from}, {"to_s", to}});
  nlohmann::json reps = nlohmann::json::array();
  for (const auto& r : repetitions)
    reps.push_back({{"fuel_g", r.fuel_g},
                    {"distance_km", r.distance_m / 1000.0},
                    {"fuel_l_per_100km", r.fuel_l_per_100km},
                    {"soc_start", r.soc_start},
                    {"soc_end", r.soc_end},
                    {"engine_temp_end_c", r.engine_temp_end_c}});
  nlohmann::json j = {
      {"vehicle", vehicle},
      {"cycle", cycle},
      {"dt_s", dt_s},
      {"mass_kg", mass_kg},
      {"duration_s", duration_s},
      {"distance_km", distance_m / 1000.0},
      {"cycle_distance_km", cycle_distance_m / 1000.0},
      {"fuel_g", fuel_g},
      {"fuel_l", fuel_l},
      {"fuel_l_per_100km", fuel_l_per_100km},
      {"co2_g_per_km", co2_g_per_km},
      {"soc_start", soc_start},
      {"soc_end", soc_end},
      {"delta_soc", soc_end - soc_start},
      {"battery_energy_change_kj", battery_energy_change_kj},
      {"engine_temp_start_c", engine_temp_start_c},
      {"engine_temp_end_c", engine_temp_end_c},
      {"trace_error_max_kmh", trace_error_max_kmh},
      {"trace_error_rms_kmh", trace_error_rms_kmh},
      {"trace_missed_s", missed_s},
      {"trace_missed_intervals", missed},
      {"energy_balance_residual", audit.residual_relative()},
      {"energy_audit", audit.to_json()},
      {"mode_time_s", modes},
      {"engine_starts", engine_starts},
      {"mode_shifts", mode_shifts},
      {"max_shift_slip_relative", max_shift_slip_relative},
      {"max_shift_slip_rad_s", max_shift_slip_rad_s},
      {"battery_limited_steps", battery_limited_steps},
      {"drivability", drivability.to_json()},
      {"min_speed_kmh", min_speed_m_s * m_s_to_kmh},
      {"takeoff_stall_s", takeoff_stall_s},
      {"repetitions", reps},
  };
  if (!details.is_null()) j["details"] = details;
  return j;
}

}  // namespace hevsim::sim
