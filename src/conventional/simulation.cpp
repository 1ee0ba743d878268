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
    : v_(v), control_(v), soc_(init.soc) {
  const auto& tx = v_.transmission;
  ie_ = static_cast<Eigen::Index>(v_.m_engine);
  iin_ = static_cast<Eigen::Index>(v_.m_input);
  iw_ = static_cast<Eigen::Index>(v_.m_wheels);
  engine_ = v_.engine.initial_state(init.engine_temp_c);
  const double w_wheels = init.speed_m_s / v_.body().wheel_radius_m;
  const double idle = v_.engine.params().idle_speed_rad_s;
  if (w_wheels > 0.0) {
    // Rolling start: clutch locked in the gear the driver would pick at this speed.
    const int k = control_.gear_for_speed(w_wheels, 0.0);
    const auto mode = v_.closed_mode[static_cast<std::size_t>(k)];
    state_ = tx.state_at(mode, w_wheels, v_.overall_ratio[static_cast<std::size_t>(k)] * w_wheels);
    control_.reset(k, ClutchPhase::locked);
  } else {
    // At rest: engine idling, clutch disengaged, first gear selected.
    state_ = tx.state_at(v_.open_mode[1], 0.0, idle);
    control_.reset(1, ClutchPhase::open);
  }
  applied_ = transmission::MemberVector::Zero(static_cast<Eigen::Index>(tx.member_count()));
  ke_start_ = tx.kinetic_energy_j(state_);
  max_engine_rad_s_ = state_.speed_rad_s(ie_);
}

void ConventionalSimulation::set_cycle(const cycle::DriveCycle& c) {
  regulated_ = nullptr;
  for (const auto& r : v_.calibration.regulated)
    if (r.cycle == c.name) regulated_ = &r;
  control_.set_regulated(regulated_);
}

double ConventionalSimulation::speed_m_s() const { return state_.speed_rad_s(iw_) * v_.body().wheel_radius_m; }

sim::EnergyAudit ConventionalSimulation::audit() const {
  sim::EnergyAudit a = totals_.audit;
  a.kinetic_change_j = v_.transmission.kinetic_energy_j(state_) - ke_start_;
  return a;
}

double ConventionalSimulation::project(std::size_t mode) {
  // The engagement impulse: momentum-conserving projection onto the new mode's kinematics,
  // w' = T (T' J T)^-1 T' J w. Unchanged speeds when synchronous; otherwise a plastic loss.
  const auto& tx = v_.transmission;
  const auto& T = tx.kinematic_map(mode, false);
  const transmission::MemberVector& J = tx.inertia_kgm2();
  const double before = tx.kinetic_energy_j(state_);
  const transmission::DofVector p = T.transpose() * J.cwiseProduct(state_.speed_rad_s);
  const transmission::DofVector q = tx.reflected_inertia(mode, false).ldlt().solve(p);
  state_.speed_rad_s = T * q;
  state_.mode = mode;
  state_.engine_held = false;
  return before - tx.kinetic_energy_j(state_);
}

void ConventionalSimulation::step(const driver::DriverCommand& cmd, double grade, double h) {
  const auto& tx = v_.transmission;
  const auto& body = v_.body();
  const auto& cal = v_.calibration;
  const double r = body.wheel_radius_m;
  const double mass = v_.mass_kg();
  auto& a = totals_.audit;
  cmd_ = cmd;
  grade_ = grade;

  // 1. Sensors.
  const double w_engine = state_.speed_rad_s(ie_), w_input = state_.speed_rad_s(iin_), w_wheels = state_.speed_rad_s(iw_);
  const double speed = w_wheels * r;
  // The alternator's torque for the electrical load (floored at half idle: no singularity at rest).
  alternator_nm_ = body.auxiliary_load_w /
                   (cal.alternator_efficiency * std::max(w_engine, 0.5 * v_.engine.params().idle_speed_rad_s));

  // 3. Control.
  ConventionalInputs in;
  in.pedal = cmd.pedal;
  in.brake = cmd.brake;
  in.wheel_rad_s = w_wheels;
  in.engine_rad_s = w_engine;
  in.input_rad_s = w_input;
  in.gear = v_.gear_of(state_.mode);
  in.clutch_engaged = v_.clutch_engaged_in(state_.mode);
  in.cycle_time_s = totals_.time_s;
  in.alternator_torque_nm = alternator_nm_;
  out_ = control_.step(in, h);
  brake_nm_ = cmd.brake * body.friction_brake_max_torque_nm;

  // 4. Clutch release and gear lever on the transmission.
  if (out_.phase != ClutchPhase::locked && v_.clutch_engaged_in(state_.mode))
    a.engagement_loss_j += project(v_.open_mode[static_cast<std::size_t>(v_.gear_of(state_.mode))]);
  if (out_.gear != v_.gear_of(state_.mode)) {
    const double loss = project(v_.open_mode[static_cast<std::size_t>(out_.gear)]);
    impulse_j_ += loss;
    a.engagement_loss_j += loss;
    if (std::abs(w_wheels) > 0.1) ++totals_.mode_shifts;
  }

  // 5. Engine limits.
  eng_ = v_.engine.evaluate(engine_, w_engine, out_.engine_torque_nm, out_.fuel_on);
  const bool slipping = out_.phase == ClutchPhase::engaging && !v_.clutch_engaged_in(state_.mode);
  const double slip0 = state_.speed_rad_s(ie_) - state_.speed_rad_s(iin_);
  clutch_nm_ = slipping ? (slip0 > 0 ? out_.clutch_torque_nm : slip0 < 0 ? -out_.clutch_torque_nm : 0.0) : 0.0;

  // 6. Transmission dynamics.
  const double f_aero = components::aerodynamic_force_n(body, speed);
  const double f_roll = components::rolling_force_n(body, speed, grade, mass);
  const double f_grade = components::grade_force_n(body, grade, mass);
  applied_.setZero();
  applied_(ie_) = eng_.torque_nm - alternator_nm_ - clutch_nm_;
  applied_(iin_) = clutch_nm_;
  applied_(iw_) = -(f_aero + f_roll + f_grade) * r;
  const transmission::MemberVector old_speeds = state_.speed_rad_s;
  tx.advance(state_, applied_, h, brake_nm_, res_, transmission::StepDetail::powers);

  // 7. Integrate; energy audit at mid-step speeds (before a lock-up impulse).
  v_.engine.advance(engine_, h, eng_, w_engine);
  auto mid = [&](Eigen::Index i) { return 0.5 * (old_speeds(i) + state_.speed_rad_s(i)); };
  const double v_mid = mid(iw_) * r;
  const double alternator_j = alternator_nm_ * mid(ie_) * h;
  const double slip_j = clutch_nm_ * (mid(ie_) - mid(iin_)) * h;
  a.fuel_j += eng_.fuel_power_w * h;
  a.engine_work_j += eng_.torque_nm * mid(ie_) * h;
  a.generator_loss_j += alternator_j - body.auxiliary_load_w * h;
  a.auxiliary_j += body.auxiliary_load_w * h;
  a.transmission_drag_j += res_.drag_loss_w * h;
  a.friction_brake_j += res_.brake_loss_w * h;
  a.engagement_loss_j += res_.impact_loss_j + slip_j;
  clutch_slip_j_ += slip_j;
  a.aerodynamic_j += f_aero * v_mid * h;
  a.rolling_j += f_roll * v_mid * h;
  a.potential_change_j += f_grade * v_mid * h;

  // Clutch lock-up: the slip crossed zero, or is within the synchronous tolerance.
  if (slipping) {
    const auto closed = v_.closed_mode[static_cast<std::size_t>(v_.gear_of(state_.mode))];
    const double slip1 = state_.speed_rad_s(ie_) - state_.speed_rad_s(iin_);
    const auto probe = tx.synchronous_slip(state_, closed);
    if (slip0 * slip1 <= 0.0 || probe.ok) {
      totals_.max_shift_slip_relative = std::max(totals_.max_shift_slip_relative, probe.worst_relative_slip);
      const double loss = project(closed);
      impulse_j_ += loss;
      a.engagement_loss_j += loss;
      ++clutch_locks_;
    }
  }

  totals_.fuel_g += eng_.fuel_rate_g_s * h;
  accel_ = (speed_m_s() - speed) / h;
  totals_.distance_m += v_mid * h;
  totals_.time_s += h;
  gear_time_s_[v_.clutch_engaged_in(state_.mode) ? static_cast<std::size_t>(v_.gear_of(state_.mode)) : 0] += h;
  max_engine_rad_s_ = std::max(max_engine_rad_s_, state_.speed_rad_s(ie_));
}

std::vector<std::pair<std::string, double>> ConventionalSimulation::mode_time_s() const {
  std::vector<std::pair<std::string, double>> t;
  for (int k = 1; k <= v_.gear_count; ++k) t.emplace_back(fmt::format("gear_{}", k), gear_time_s_[static_cast<std::size_t>(k)]);
  t.emplace_back("clutch_open", gear_time_s_[0]);
  return t;
}

Sample ConventionalSimulation::sample(double target_speed_m_s) const {
  Sample x{sim::driveline_sample({totals_, target_speed_m_s, speed_m_s(), accel_, grade_, cmd_, v_.transmission, res_,
                                  applied_, iw_, v_.body().wheel_radius_m})};
  x.gear = gear();
  x.clutch_phase = static_cast<int>(out_.phase);
  x.clutch_locked = clutch_engaged() ? 1 : 0;
  x.engine_speed_rpm = state_.speed_rad_s(ie_) * rad_s_to_rpm;
  x.engine_set_point_rpm = out_.engine_target_rad_s * rad_s_to_rpm;
  x.clutch_input_speed_rpm = state_.speed_rad_s(iin_) * rad_s_to_rpm;
  x.engine_torque_nm = eng_.torque_nm;
  x.fuel_rate_g_s = eng_.fuel_rate_g_s;
  x.coolant_temp_c = engine_.coolant_temp_c;
  x.cold_factor = eng_.cold_factor;
  x.clutch_torque_nm = clutch_nm_;
  return x;
}

nlohmann::json ConventionalSimulation::details_json() const {
  nlohmann::json gears;
  for (int k = 1; k <= v_.gear_count; ++k) gears[std::to_string(k)] = gear_time_s_[static_cast<std::size_t>(k)];
  return {{"architecture", "conventional"},
          {"gear_time_s", gears},
          {"clutch_not_locked_s", gear_time_s_[0]},
          {"gear_shifts", totals_.mode_shifts},
          {"clutch_lock_ups", clutch_locks_},
          {"clutch_slip_loss_kj", clutch_slip_j_ / 1000.0},
          {"engagement_impulse_loss_kj", impulse_j_ / 1000.0},
          {"max_engine_speed_rpm", max_engine_rad_s_ * rad_s_to_rpm},
          {"engine_max_speed_rpm", v_.engine.params().max_speed_rad_s * rad_s_to_rpm},
          {"regulated_gear_table", regulated_ ? nlohmann::json(regulated_->cycle) : nlohmann::json(nullptr)}};
}

sim::RunResult run_cycle(const ConventionalVehicle& v, const cycle::DriveCycle& cycle, const sim::RunOptions& options) {
  return sim::run_cycle_with<ConventionalSimulation>(v, cycle, options);
}

}  // namespace hevsim::conventional
