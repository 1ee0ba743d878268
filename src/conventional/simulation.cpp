#include "conventional/simulation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "components/body.h"
#include "numerics/units.h"

namespace hevsim::conventional {

using units::m_s_to_kmh;
using units::rad_s_to_rpm;

ConventionalSimulation::ConventionalSimulation(const ConventionalVehicle& v, const sim::InitialState& init)
    : v_(v), control_(v) {
  run_.soc = init.soc;
  const auto& tx = v_.transmission;
  ie_ = static_cast<Eigen::Index>(v_.m_engine);
  iin_ = static_cast<Eigen::Index>(v_.m_input);
  iw_ = static_cast<Eigen::Index>(v_.m_wheels);
  run_.engine = v_.engine.initial_state(init.engine_temp_c);
  const double w_wheels = init.speed_m_s / v_.body().wheel_radius_m;
  const double idle = v_.engine.params().idle_speed_rad_s;
  if (w_wheels > 0.0) {
    // Rolling start: clutch locked in the gear the driver would pick at this speed.
    const int k = control_.gear_for_speed(w_wheels, 0.0);
    const auto mode = v_.closed_mode[static_cast<std::size_t>(k)];
    run_.transmission = tx.state_at(mode, w_wheels, v_.overall_ratio[static_cast<std::size_t>(k)] * w_wheels);
    run_.control = control_.initial_state(k, ClutchPhase::locked);
  } else {
    // At rest: engine idling, clutch disengaged, first gear selected.
    run_.transmission = tx.state_at(v_.open_mode[1], 0.0, idle);
    run_.control = control_.initial_state(1, ClutchPhase::open);
  }
  run_.applied_nm = transmission::MemberVector::Zero(static_cast<Eigen::Index>(tx.member_count()));
  run_.kinetic_energy_start_j = tx.kinetic_energy_j(run_.transmission);
  run_.max_engine_rad_s = run_.transmission.speed_rad_s(ie_);
}

void ConventionalSimulation::set_cycle(const cycle::DriveCycle& c) {
  run_.regulated = nullptr;
  for (const auto& r : v_.calibration.regulated)
    if (r.cycle == c.name) run_.regulated = &r;
}

double ConventionalSimulation::speed_m_s() const { return run_.transmission.speed_rad_s(iw_) * v_.body().wheel_radius_m; }

sim::EnergyAudit ConventionalSimulation::audit() const {
  sim::EnergyAudit a = run_.totals.audit;
  a.kinetic_change_j = v_.transmission.kinetic_energy_j(run_.transmission) - run_.kinetic_energy_start_j;
  return a;
}

double ConventionalSimulation::project(std::size_t mode) {
  // The engagement impulse: momentum-conserving projection onto the new mode's kinematics,
  // w' = T (T' J T)^-1 T' J w. Unchanged speeds when synchronous; otherwise a plastic loss.
  const auto& tx = v_.transmission;
  const auto& T = tx.kinematic_map(mode, false);
  const transmission::MemberVector& J = tx.inertia_kgm2();
  const double before = tx.kinetic_energy_j(run_.transmission);
  const transmission::DofVector p = T.transpose() * J.cwiseProduct(run_.transmission.speed_rad_s);
  const transmission::DofVector q = tx.reflected_inertia(mode, false).ldlt().solve(p);
  run_.transmission.speed_rad_s = T * q;
  run_.transmission.mode = mode;
  run_.transmission.engine_held = false;
  return before - tx.kinetic_energy_j(run_.transmission);
}

void ConventionalSimulation::step(const driver::DriverCommand& cmd, double grade, double h) {
  const auto& tx = v_.transmission;
  const auto& body = v_.body();
  const auto& cal = v_.calibration;
  const double r = body.wheel_radius_m;
  const double mass = v_.mass_kg();
  auto& a = run_.totals.audit;
  run_.command = cmd;
  run_.grade = grade;

  // 1. Sensors.
  const double w_engine = run_.transmission.speed_rad_s(ie_), w_input = run_.transmission.speed_rad_s(iin_), w_wheels = run_.transmission.speed_rad_s(iw_);
  const double speed = w_wheels * r;
  // The alternator's torque for the electrical load (floored at half idle: no singularity at rest).
  run_.alternator_nm = body.auxiliary_load_w /
                   (cal.alternator_efficiency * std::max(w_engine, 0.5 * v_.engine.params().idle_speed_rad_s));

  // 3. Control.
  ConventionalInputs in;
  in.pedal = cmd.pedal;
  in.brake = cmd.brake;
  in.wheel_rad_s = w_wheels;
  in.engine_rad_s = w_engine;
  in.input_rad_s = w_input;
  in.gear = v_.gear_of(run_.transmission.mode);
  in.clutch_engaged = v_.clutch_engaged_in(run_.transmission.mode);
  in.cycle_time_s = run_.totals.time_s;
  in.alternator_torque_nm = run_.alternator_nm;
  run_.control_out = control_.step(run_.control, in, run_.regulated, h);
  run_.brake_nm = cmd.brake * body.friction_brake_max_torque_nm;

  // 4. Clutch release and gear lever on the transmission.
  if (run_.control_out.phase != ClutchPhase::locked && v_.clutch_engaged_in(run_.transmission.mode))
    a.engagement_loss_j += project(v_.open_mode[static_cast<std::size_t>(v_.gear_of(run_.transmission.mode))]);
  if (run_.control_out.gear != v_.gear_of(run_.transmission.mode)) {
    const double loss = project(v_.open_mode[static_cast<std::size_t>(run_.control_out.gear)]);
    run_.impulse_j += loss;
    a.engagement_loss_j += loss;
    if (std::abs(w_wheels) > 0.1) ++run_.totals.mode_shifts;
  }

  // 5. Engine limits.
  run_.engine_out = v_.engine.evaluate(run_.engine, w_engine, run_.control_out.engine_torque_nm, run_.control_out.fuel_on);
  const bool slipping = run_.control_out.phase == ClutchPhase::engaging && !v_.clutch_engaged_in(run_.transmission.mode);
  const double slip0 = run_.transmission.speed_rad_s(ie_) - run_.transmission.speed_rad_s(iin_);
  run_.clutch_nm = slipping ? (slip0 > 0 ? run_.control_out.clutch_torque_nm : slip0 < 0 ? -run_.control_out.clutch_torque_nm : 0.0) : 0.0;

  // 6. Transmission dynamics.
  const double f_aero = components::aerodynamic_force_n(body, speed);
  const double f_roll = components::rolling_force_n(body, speed, grade, mass);
  const double f_grade = components::grade_force_n(body, grade, mass);
  run_.applied_nm.setZero();
  run_.applied_nm(ie_) = run_.engine_out.torque_nm - run_.alternator_nm - run_.clutch_nm;
  run_.applied_nm(iin_) = run_.clutch_nm;
  run_.applied_nm(iw_) = -(f_aero + f_roll + f_grade) * r;
  const transmission::MemberVector old_speeds = run_.transmission.speed_rad_s;
  tx.advance(run_.transmission, run_.applied_nm, h, run_.brake_nm, run_.step, transmission::StepDetail::powers);

  // 7. Integrate; energy audit at mid-step speeds (before a lock-up impulse).
  v_.engine.advance(run_.engine, h, run_.engine_out, w_engine);
  auto mid = [&](Eigen::Index i) { return 0.5 * (old_speeds(i) + run_.transmission.speed_rad_s(i)); };
  const double v_mid = mid(iw_) * r;
  const double alternator_j = run_.alternator_nm * mid(ie_) * h;
  const double slip_j = run_.clutch_nm * (mid(ie_) - mid(iin_)) * h;
  a.fuel_j += run_.engine_out.fuel_power_w * h;
  a.engine_work_j += run_.engine_out.torque_nm * mid(ie_) * h;
  a.generator_loss_j += alternator_j - body.auxiliary_load_w * h;
  a.auxiliary_j += body.auxiliary_load_w * h;
  a.transmission_drag_j += run_.step.drag_loss_w * h;
  a.friction_brake_j += run_.step.brake_loss_w * h;
  a.engagement_loss_j += run_.step.impact_loss_j + slip_j;
  run_.clutch_slip_j += slip_j;
  a.aerodynamic_j += f_aero * v_mid * h;
  a.rolling_j += f_roll * v_mid * h;
  a.potential_change_j += f_grade * v_mid * h;

  // Clutch lock-up: the slip crossed zero, or is within the synchronous tolerance.
  if (slipping) {
    const auto closed = v_.closed_mode[static_cast<std::size_t>(v_.gear_of(run_.transmission.mode))];
    const double slip1 = run_.transmission.speed_rad_s(ie_) - run_.transmission.speed_rad_s(iin_);
    const auto probe = tx.synchronous_slip(run_.transmission, closed);
    if (slip0 * slip1 <= 0.0 || probe.ok) {
      run_.totals.max_shift_slip_relative = std::max(run_.totals.max_shift_slip_relative, probe.worst_relative_slip);
      const double loss = project(closed);
      run_.impulse_j += loss;
      a.engagement_loss_j += loss;
      ++run_.clutch_locks;
    }
  }

  run_.totals.fuel_g += run_.engine_out.fuel_rate_g_s * h;
  run_.acceleration_m_s2 = (speed_m_s() - speed) / h;
  run_.totals.distance_m += v_mid * h;
  run_.totals.time_s += h;
  run_.gear_time_s[v_.clutch_engaged_in(run_.transmission.mode) ? static_cast<std::size_t>(v_.gear_of(run_.transmission.mode)) : 0] += h;
  run_.max_engine_rad_s = std::max(run_.max_engine_rad_s, run_.transmission.speed_rad_s(ie_));
}

std::vector<std::pair<std::string, double>> ConventionalSimulation::mode_time_s() const {
  std::vector<std::pair<std::string, double>> t;
  for (int k = 1; k <= v_.gear_count; ++k) t.emplace_back(fmt::format("gear_{}", k), run_.gear_time_s[static_cast<std::size_t>(k)]);
  t.emplace_back("clutch_open", run_.gear_time_s[0]);
  return t;
}

sim::DrivabilityReading ConventionalSimulation::drivability_reading() const {
  sim::DrivabilityReading r = sim::driveline_drivability(driveline(0.0));
  r.engine_running = true;
  return r;
}

sim::DrivelineReading ConventionalSimulation::driveline(double target_speed_m_s) const {
  return {run_.totals, target_speed_m_s, speed_m_s(), run_.acceleration_m_s2, run_.grade, run_.command, v_.transmission, run_.step,
          run_.applied_nm, iw_, v_.body().wheel_radius_m};
}

Sample ConventionalSimulation::sample(double target_speed_m_s) const {
  Sample x{sim::driveline_sample(driveline(target_speed_m_s))};
  x.gear = gear();
  x.clutch_phase = static_cast<int>(run_.control_out.phase);
  x.clutch_locked = clutch_engaged() ? 1 : 0;
  x.engine_speed_rpm = run_.transmission.speed_rad_s(ie_) * rad_s_to_rpm;
  x.engine_set_point_rpm = run_.control_out.engine_target_rad_s * rad_s_to_rpm;
  x.clutch_input_speed_rpm = run_.transmission.speed_rad_s(iin_) * rad_s_to_rpm;
  x.engine_torque_nm = run_.engine_out.torque_nm;
  x.fuel_rate_g_s = run_.engine_out.fuel_rate_g_s;
  x.coolant_temp_c = run_.engine.coolant_temp_c;
  x.cold_factor = run_.engine_out.cold_factor;
  x.clutch_torque_nm = run_.clutch_nm;
  return x;
}

nlohmann::json ConventionalSimulation::details_json() const {
  nlohmann::json gears;
  for (int k = 1; k <= v_.gear_count; ++k) gears[std::to_string(k)] = run_.gear_time_s[static_cast<std::size_t>(k)];
  return {{"architecture", "conventional"},
          {"gear_time_s", gears},
          {"clutch_not_locked_s", run_.gear_time_s[0]},
          {"gear_shifts", run_.totals.mode_shifts},
          {"clutch_lock_ups", run_.clutch_locks},
          {"clutch_slip_loss_kj", run_.clutch_slip_j / 1000.0},
          {"engagement_impulse_loss_kj", run_.impulse_j / 1000.0},
          {"max_engine_speed_rpm", run_.max_engine_rad_s * rad_s_to_rpm},
          {"engine_max_speed_rpm", v_.engine.params().max_speed_rad_s * rad_s_to_rpm},
          {"regulated_gear_table", run_.regulated ? nlohmann::json(run_.regulated->cycle) : nlohmann::json(nullptr)}};
}

sim::RunResult run_cycle(const ConventionalVehicle& v, const cycle::DriveCycle& cycle, const sim::RunOptions& options) {
  return sim::run_cycle_with<ConventionalSimulation>(v, cycle, options);
}

}  // namespace hevsim::conventional
