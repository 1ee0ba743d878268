#include "hybrid/simulation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "components/body.h"
#include "io/error.h"
#include "numerics/units.h"

namespace hevsim::hybrid {

using units::m_s_to_kmh;
using units::rad_s_to_rpm;

Simulation::Simulation(const HybridVehicle& v, const sim::InitialState& init)
    : v_(v), maps_(v.generator, run_.generator, v.traction_motor, run_.traction_motor) {
  const auto& tx = v_.transmission;
  ie_ = static_cast<Eigen::Index>(v_.m_engine);
  ig_ = static_cast<Eigen::Index>(v_.m_generator);
  it_ = static_cast<Eigen::Index>(v_.m_traction_motor);
  iw_ = static_cast<Eigen::Index>(v_.m_wheels);
  run_.battery = v_.battery.state_at(init.soc);
  run_.engine = v_.engine.initial_state(init.engine_temp_c);
  const auto& ecu = v_.control_unit();
  const double w_wheels = init.speed_m_s / v_.body().wheel_radius_m;
  if (w_wheels > 0.0) {
    // Rolling start: hybrid mode 2 with the engine at the lock-up line (or idle).
    const double w_engine = std::max(w_wheels / v_.plant.itot_lockup, v_.plant.engine_idle_rad_s);
    run_.transmission = tx.state_at(v_.mode_index[1], w_wheels, w_engine);
    run_.control = ecu.initial_state(true, 1);
    run_.last_engine_state = control::EngineState::running;
  } else {
    // At rest, engine stopped and held, electric mode 2 (the take-off chooses).
    run_.transmission = tx.state_at(v_.mode_index[1], 0.0, 0.0);
    run_.control = ecu.initial_state(false, 1);
  }
  run_.applied_nm = transmission::MemberVector::Zero(static_cast<Eigen::Index>(tx.member_count()));
  run_.kinetic_energy_start_j = tx.kinetic_energy_j(run_.transmission);
}

int Simulation::transmission_mode() const {
  return v_.control_mode_of(run_.shift.active ? run_.shift.from : run_.transmission.mode) + 1;
}

sim::EnergyAudit Simulation::audit() const {
  sim::EnergyAudit a = run_.totals.audit;
  a.kinetic_change_j = v_.transmission.kinetic_energy_j(run_.transmission) - run_.kinetic_energy_start_j;
  return a;
}

void Simulation::step(const driver::DriverCommand& cmd, double grade, double h) {
  const auto& tx = v_.transmission;
  const auto& body = v_.body();
  const double r = body.wheel_radius_m;
  const double mass = v_.mass_kg();
  auto& a = run_.totals.audit;
  run_.command = cmd;
  run_.grade = grade;

  // 1. Sensors.
  const double w_engine = run_.transmission.speed_rad_s(ie_), w_gen = run_.transmission.speed_rad_s(ig_), w_tm = run_.transmission.speed_rad_s(it_),
               w_wheels = run_.transmission.speed_rad_s(iw_);
  const double speed = w_wheels * r;

  // 3. Control unit.
  control::ControlInputs in;
  in.pedal = cmd.pedal;
  in.brake = cmd.brake;
  in.wheel_rad_s = w_wheels;
  in.engine_rad_s = w_engine;
  in.generator_rad_s = w_gen;
  in.traction_motor_rad_s = w_tm;
  in.acceleration_m_s2 = run_.acceleration_m_s2;
  in.soc = run_.battery.soc;
  in.battery_max_discharge_w = v_.battery.max_discharge_power_w(run_.battery);
  in.battery_max_charge_w = -v_.battery.max_charge_power_w(run_.battery);
  in.auxiliary_power_w = body.auxiliary_load_w;
  in.brake_max_torque_nm = body.friction_brake_max_torque_nm;
  // The transmission as the control unit sees it. During a shift's overlap the control runs the
  // mode the shift left: its offgoing clutch still holds, and the mode control keeps the set point
  // on the shift line, the overlap's own ratio. The overlap told to the control unit: the mode it
  // goes to, and whether its time is up at this step's end (step 6c).
  auto tell_transmission = [&] {
    in.transmission_mode = v_.control_mode_of(run_.shift.active ? run_.shift.from : run_.transmission.mode);
    in.engine_held = run_.transmission.engine_held;
    in.overlap_oncoming_mode = run_.shift.active ? v_.control_mode_of(run_.shift.to) : -1;
    in.overlap_ends = run_.shift.active && overlap_time_up(run_.shift.elapsed_s + h, h);
    in.overlap_step_fraction = run_.shift.active ? std::min(1.0, h / v_.shift_time_s()) : 0.0;
  };
  tell_transmission();
  in.grade = grade;
  // The control unit's state before this cycle: a shift engaged at the step's start (step 4)
  // takes the cycle again in the engaged mode.
  const control::ControlState control_before = run_.control;
  run_.control_out = v_.control_unit().step(run_.control, maps_, in, h);

  // 4. Mode shift on synchronous clutches; a shift whose clutches are not yet synchronous is
  // made at the step's end if their slips pass through zero within the step (step 6b). The 1-2
  // shift takes the transmission's shift time (thesis 4.4.4: the clutches move): the oncoming
  // clutch engages while the offgoing one still holds, which at the synchronous point leaves
  // the one ratio both modes share, and the offgoing clutch opens when the time is up. Lock-up
  // only adds a clutch to mode 2's (and its release only opens it): nothing to overlap.
  const std::size_t wanted = v_.mode_index[static_cast<std::size_t>(run_.control_out.wanted_transmission_mode)];
  auto record_shift = [&](const transmission::ShiftResult& done) {
    ++run_.totals.mode_shifts;
    run_.totals.max_shift_slip_relative = std::max(run_.totals.max_shift_slip_relative, done.worst_relative_slip);
    for (const auto& c : done.slips())
      run_.totals.max_shift_slip_rad_s = std::max(run_.totals.max_shift_slip_rad_s, std::abs(c.slip_rad_s));
    a.engagement_loss_j += done.kinetic_energy_loss_j;
  };
  // With the engine held at rest the overlap would hold the wheels too (one freedom fewer):
  // electric shifts, made at a standstill of the clutches, stay instant; so do shifts while the
  // engine is cranked or let down (the control holds the engine coordinate then, which the
  // overlap ties to the wheels).
  auto begin_shift = [&](bool crossed) {
    const std::size_t overlap = v_.shift_overlap(run_.transmission.mode, wanted);
    if (overlap == transmission::npos || run_.transmission.engine_held ||
        run_.control_out.engine_state != control::EngineState::running) {
      record_shift(tx.shift(run_.transmission, wanted, crossed));
      return;
    }
    const std::size_t from = run_.transmission.mode;
    record_shift(tx.shift(run_.transmission, overlap, crossed));
    run_.shift = {true, from, wanted, 0.0};
  };
  bool shift_waits = false;  // the wanted shift's clutches are not synchronous at the step's start
  if (!run_.shift.active && wanted != run_.transmission.mode) {
    if (const auto approaching = tx.synchronous_slip(run_.transmission, wanted); !approaching.ok) {
      shift_waits = approaching.count > 0;
    } else {
      begin_shift(false);
      // The torques were split for the mode left: in the engaged mode's kinematics they act
      // otherwise (on the 2-1 shift the generator's torque changes sign, and one step of
      // mode 2's torques in mode 1 gave -0.9 kN under the pedal and the engine +36 rpm). The
      // control unit commands the shift and the new mode's torques in the same cycle. A shift
      // into its overlap keeps the mode left's control (the offgoing clutch still holds) until
      // the offgoing clutch opens at a step's end (step 6c), told of the overlap: its split is
      // the overlap's one degree of freedom's.
      run_.control = control_before;
      tell_transmission();
      run_.control_out = v_.control_unit().step(run_.control, maps_, in, h);
    }
  }
  // The engine stops (is let down) in an overlap: the control ran the mode left, whose clutch
  // still holds, and its letting-down needs the engine coordinate free: the oncoming clutch
  // opens again at the step's start (a release: the speeds stay), and the shift is made again,
  // instantly, when the control wants it (the WLTC 3b at SOC 0.4: the letting-down's torques in
  // the overlap gave -2.0 kN under the pedal for 0.2 s, then +0.35 kN as the overlap ended).
  if (run_.shift.active && run_.control_out.engine_state != control::EngineState::running) {
    a.engagement_loss_j += tx.shift(run_.transmission, run_.shift.from).kinetic_energy_loss_j;
    run_.shift.active = false;
  }
  const bool overlap_step = run_.shift.active;  // this step runs with both clutches closed
  run_.overlap_step = overlap_step;

  // 5. Component limits; the battery bounds the bus.
  run_.engine_out = v_.engine.evaluate(run_.engine, w_engine, run_.control_out.engine_torque_nm, run_.control_out.fuel_on);
  run_.engine_out_rad_s = w_engine;
  run_.generator_out = v_.generator.evaluate(w_gen, run_.control_out.generator_torque_nm, run_.generator);
  run_.traction_motor_out = v_.traction_motor.evaluate(w_tm, run_.control_out.traction_motor_torque_nm, run_.traction_motor);
  double bus = run_.generator_out.electric_power_w + run_.traction_motor_out.electric_power_w + body.auxiliary_load_w;
  bool limited = false;
  if (const double allowed = v_.battery.allowed_power_w(run_.battery, bus); std::abs(allowed - bus) > 1e-6) {
    limited = true;
    ++run_.totals.battery_limited_steps;
    const double tm_power_w = allowed - run_.generator_out.electric_power_w - body.auxiliary_load_w;
    run_.traction_motor_out = v_.traction_motor.evaluate(
        w_tm, v_.traction_motor.torque_for_electric_power_nm(w_tm, tm_power_w, run_.traction_motor), run_.traction_motor);
    bus = run_.generator_out.electric_power_w + run_.traction_motor_out.electric_power_w + body.auxiliary_load_w;
    if (std::abs(bus - allowed) > 1.0) {
      const double gen_power_w = allowed - run_.traction_motor_out.electric_power_w - body.auxiliary_load_w;
      run_.generator_out = v_.generator.evaluate(
          w_gen, v_.generator.torque_for_electric_power_nm(w_gen, gen_power_w, run_.generator), run_.generator);
    }
  }

  // 6. Transmission dynamics.
  const double f_aero = components::aerodynamic_force_n(body, speed);
  const double f_roll = components::rolling_force_n(body, speed, grade, mass);
  const double f_grade = components::grade_force_n(body, grade, mass);
  const double wheel_load_nm = -(f_aero + f_roll + f_grade) * r;
  const double brake_nm = run_.control_out.friction_brake_torque_nm;
  // Standing with the wheels and the engine held, the same torques as in the last step (which
  // stood still too) give the same step: the transmission is not solved again (a quarter of the
  // NEDC stands; same numbers as solving it).
  const bool repeat_rest = run_.rest.at_rest && run_.transmission.mode == run_.rest.mode && run_.transmission.engine_held == run_.rest.engine_held &&
                           h == run_.rest.step_s && brake_nm == run_.rest.brake_nm && run_.applied_nm(ie_) == run_.engine_out.torque_nm &&
                           run_.applied_nm(ig_) == run_.generator_out.torque_nm && run_.applied_nm(it_) == run_.traction_motor_out.torque_nm &&
                           run_.applied_nm(iw_) == wheel_load_nm;
  run_.applied_nm(ie_) = run_.engine_out.torque_nm;
  run_.applied_nm(ig_) = run_.generator_out.torque_nm;
  run_.applied_nm(it_) = run_.traction_motor_out.torque_nm;
  run_.applied_nm(iw_) = wheel_load_nm;
  if (!repeat_rest) {
    run_.rest.mode = run_.transmission.mode;
    run_.rest.engine_held = run_.transmission.engine_held;
    const bool was_still = (run_.transmission.speed_rad_s.array() == 0.0).all();
    const transmission::TransmissionState start = run_.transmission;
    tx.advance(run_.transmission, run_.applied_nm, h, brake_nm, run_.step, transmission::StepDetail::powers);
    // The battery's bound at the speeds the step used: step 5 held the bus at the start speeds,
    // but the machines draw their shaft power at the step's mean speeds. A draw beyond the bound
    // (beyond the matched load the battery cannot deliver it at all) is cut at the traction
    // motor, then the generator, and the step taken again: a secant on the machine's torque.
    auto step_bus_w = [&] {
      const auto& wm = run_.step.mean_speed_rad_s;
      return run_.generator_out.torque_nm * wm(ig_) + run_.generator_out.loss_w + run_.traction_motor_out.torque_nm * wm(it_) +
             run_.traction_motor_out.loss_w + body.auxiliary_load_w;
    };
    constexpr double bus_tolerance_w = 1e-3;
    double step_bus = step_bus_w();
    if (const double bound = v_.battery.allowed_power_w(run_.battery, step_bus); std::abs(bound - step_bus) > bus_tolerance_w) {
      if (!limited) ++run_.totals.battery_limited_steps;
      auto within = [&] { return std::abs(v_.battery.allowed_power_w(run_.battery, step_bus) - step_bus) <= bus_tolerance_w; };
      struct Cut {
        const components::Machine& machine;
        components::MachineOutput& out;
        components::Machine::Lookup& lookup;
        double start_rad_s;
        Eigen::Index member;
      };
      for (const Cut& c : {Cut{v_.traction_motor, run_.traction_motor_out, run_.traction_motor, w_tm, it_},
                           Cut{v_.generator, run_.generator_out, run_.generator, w_gen, ig_}}) {
        // A cut: between the machine's torque and zero, never more torque nor the other sign.
        const double lo = std::min(0.0, c.out.torque_nm), hi = std::max(0.0, c.out.torque_nm);
        const double wm = run_.step.mean_speed_rad_s(c.member);
        const double draw_w = c.out.torque_nm * wm + c.out.loss_w;
        if ((draw_w - c.machine.loss_w(c.start_rad_s, 0.0, c.lookup)) * (step_bus - bound) <= 0.0) continue;  // a cut would not help
        double t_a = c.out.torque_nm, bus_a = step_bus;
        double t = c.machine.torque_for_electric_power_nm(wm, bound - step_bus + draw_w, c.lookup);
        if (std::clamp(t, lo, hi) == c.out.torque_nm) t = 0.0;  // no guess near standstill: the full cut first
        for (int k = 0; k < 6 && std::abs(step_bus - bound) > bus_tolerance_w; ++k) {
          t = std::clamp(t, lo, hi);
          if (t == c.out.torque_nm) break;  // nothing more to cut here
          c.out = c.machine.evaluate(c.start_rad_s, t, c.lookup);
          run_.applied_nm(c.member) = c.out.torque_nm;
          run_.transmission = start;
          tx.advance(run_.transmission, run_.applied_nm, h, brake_nm, run_.step, transmission::StepDetail::powers);
          const double bus_b = step_bus_w();
          t = bus_b == bus_a ? 0.0 : c.out.torque_nm - (bus_b - bound) * (c.out.torque_nm - t_a) / (bus_b - bus_a);
          t_a = c.out.torque_nm;
          bus_a = step_bus = bus_b;
        }
        if (within()) break;
      }
    }
    // 6b. The wanted shift's clutches met within the step (a slip changed sign): they engage at
    // the step's end. Waiting for a step that lands within the tolerance lets a fast crossing
    // pass by (at 0.01 s steps the generator's speed crosses zero between two steps on the 1-2
    // shift, and the shift came a second late, the engine overshooting its set point).
    if (shift_waits) {
      const auto before = tx.synchronous_slip(start, wanted), now = tx.synchronous_slip(run_.transmission, wanted);
      bool crossed = now.count == before.count;
      for (std::size_t k = 0; crossed && k < now.count; ++k)
        crossed = before.engaged[k].slip_rad_s * now.engaged[k].slip_rad_s <= 0.0;
      if (crossed) begin_shift(true);
    }
    run_.rest.at_rest = was_still && run_.transmission.mode == run_.rest.mode && run_.transmission.engine_held == run_.rest.engine_held &&
               (run_.transmission.speed_rad_s.array() == 0.0).all();
    run_.rest.step_s = h;
    run_.rest.brake_nm = brake_nm;
  }
  // 6c. The shift's time is up (resolved to the nearest step): the offgoing clutch opens at the
  // step's end, so that the next step's control runs the new mode from its start; or the
  // oncoming one again if the control now wants the mode the shift left. A release: the speeds
  // stay (their projection moves them by rounding).
  if (overlap_step) {
    run_.shift.elapsed_s += h;
    if (overlap_time_up(run_.shift.elapsed_s, h)) {
      const std::size_t to = wanted == run_.shift.from ? run_.shift.from : run_.shift.to;
      a.engagement_loss_j += tx.shift(run_.transmission, to).kinetic_energy_loss_j;
      run_.shift.active = false;
    }
  }

  // 7. Integrate component states; energy audit at the step's mean speeds (the mid-step speeds;
  // a step split at a one-way-clutch or brake catch weights its parts), those the transmission's
  // powers use. The machines' electric power over the step is their shaft power at these speeds
  // plus their loss, so that the battery sees the same energy the shafts exchanged and the audit
  // closes. The loss is the one at the step's start (the speed moves by a fraction of a per cent
  // in a step, the loss by less: re-reading the maps at the mid-step speed moved the cycles' fuel
  // by at most 1.4e-5 of it, on the FTP-75, and cost two map lookups a step).
  const auto& mean = run_.step.mean_speed_rad_s;  // a repeated rest step's are the last step's
  const double wm_engine = mean(ie_), wm_gen = mean(ig_), wm_tm = mean(it_), wm_wheels = mean(iw_);
  run_.generator_out.electric_power_w = run_.generator_out.torque_nm * wm_gen + run_.generator_out.loss_w;
  run_.traction_motor_out.electric_power_w = run_.traction_motor_out.torque_nm * wm_tm + run_.traction_motor_out.loss_w;
  // The battery carries what the machines draw over the step (within its bound, step 6).
  run_.battery_out = v_.battery.solve(run_.battery, run_.generator_out.electric_power_w + run_.traction_motor_out.electric_power_w + body.auxiliary_load_w);
  v_.engine.advance(run_.engine, h, run_.engine_out, w_engine);
  v_.battery.advance(run_.battery, h, run_.battery_out);
  const double v_mid = wm_wheels * r;
  a.fuel_j += run_.engine_out.fuel_power_w * h;
  a.engine_work_j += run_.engine_out.torque_nm * wm_engine * h;
  a.generator_loss_j += (run_.generator_out.electric_power_w - run_.generator_out.torque_nm * wm_gen) * h;
  a.traction_motor_loss_j += (run_.traction_motor_out.electric_power_w - run_.traction_motor_out.torque_nm * wm_tm) * h;
  a.battery_terminal_j += run_.battery_out.terminal_power_w * h;
  a.battery_stored_change_j += run_.battery_out.stored_power_w * h;
  a.battery_resistive_loss_j += run_.battery_out.resistive_loss_w * h;
  a.battery_coulombic_loss_j += run_.battery_out.coulombic_loss_w * h;
  a.auxiliary_j += body.auxiliary_load_w * h;
  a.transmission_drag_j += run_.step.drag_loss_w * h;
  a.friction_brake_j += run_.step.brake_loss_w * h;
  a.engagement_loss_j += run_.step.impact_loss_j;
  a.aerodynamic_j += f_aero * v_mid * h;
  a.rolling_j += f_roll * v_mid * h;
  a.potential_change_j += f_grade * v_mid * h;
  run_.totals.fuel_g += run_.engine_out.fuel_rate_g_s * h;
  run_.acceleration_m_s2 = (speed_m_s() - speed) / h;
  run_.totals.distance_m += v_mid * h;
  run_.totals.time_s += h;
  run_.mode_time_s[static_cast<std::size_t>(run_.control_out.mode)] += h;
  if (run_.control_out.engine_state == control::EngineState::running && run_.last_engine_state == control::EngineState::cranking)
    ++run_.totals.engine_starts;
  run_.last_engine_state = run_.control_out.engine_state;
  run_.takeoff_stall_s = run_.control_out.hill_hold && cmd.pedal >= 0.999 ? run_.takeoff_stall_s + h : 0.0;
  if (run_.takeoff_stall_s > run_.totals.takeoff_stall_s) {
    run_.totals.takeoff_stall_s = run_.takeoff_stall_s;
    run_.totals.takeoff_stall_at_s = run_.totals.time_s;
  }
}

std::vector<std::pair<std::string, double>> Simulation::mode_time_s() const {
  std::vector<std::pair<std::string, double>> t;
  for (int m = 0; m < control::operating_mode_count; ++m)
    t.emplace_back(control::name(static_cast<control::OperatingMode>(m)), run_.mode_time_s[static_cast<std::size_t>(m)]);
  return t;
}

sim::DrivabilityScope Simulation::drivability_scope() const {
  return {true, true, true, true, v_.calibration.start.min_run_s};
}

sim::DrivabilityReading Simulation::drivability_reading() const {
  using control::OperatingMode;
  const auto& c = run_.control_out;
  sim::DrivabilityReading r = sim::driveline_drivability(driveline(0.0));
  r.engine_running = c.fuel_on;
  r.lockup = transmission_mode() == 3;
  r.speed_loop = c.mode == OperatingMode::hybrid_1 || c.mode == OperatingMode::hybrid_2;
  r.engine_rad_s = run_.transmission.speed_rad_s(ie_);
  r.engine_set_rad_s = c.set_point_rad_s;
  r.power_loop = c.fuel_on && run_.command.brake <= 0.0;
  r.battery_w = run_.battery_out.terminal_power_w;
  r.battery_set_w = c.battery_power_set_w;
  return r;
}

sim::DrivelineReading Simulation::driveline(double target_speed_m_s) const {
  return {run_.totals, target_speed_m_s, speed_m_s(), run_.acceleration_m_s2, run_.grade, run_.command, v_.transmission, run_.step,
          run_.applied_nm, iw_, v_.body().wheel_radius_m};
}

Sample Simulation::sample(double target_speed_m_s) const {
  Sample x{sim::driveline_sample(driveline(target_speed_m_s))};
  x.effective_pedal = run_.control_out.effective_pedal;
  x.operating_mode = static_cast<int>(run_.control_out.mode);
  x.engine_state = static_cast<int>(run_.control_out.engine_state);
  x.transmission_mode = transmission_mode();
  x.shift_overlap = run_.overlap_step ? 1 : 0;
  x.holding_line = run_.control_out.holding_line;
  x.engine_speed_rpm = run_.transmission.speed_rad_s(ie_) * rad_s_to_rpm;
  x.engine_set_point_rpm = run_.control_out.set_point_rad_s * rad_s_to_rpm;
  x.engine_raw_set_point_rpm = run_.control_out.raw_set_point_rad_s * rad_s_to_rpm;
  x.engine_torque_nm = run_.engine_out.torque_nm;
  x.engine_operating_speed_rpm = run_.engine_out_rad_s * rad_s_to_rpm;
  x.fuel_rate_g_s = run_.engine_out.fuel_rate_g_s;
  x.coolant_temp_c = run_.engine.coolant_temp_c;
  x.cold_factor = run_.engine_out.cold_factor;
  x.generator_speed_rpm = run_.transmission.speed_rad_s(ig_) * rad_s_to_rpm;
  x.generator_torque_nm = run_.generator_out.torque_nm;
  x.generator_electric_power_w = run_.generator_out.electric_power_w;
  x.traction_motor_speed_rpm = run_.transmission.speed_rad_s(it_) * rad_s_to_rpm;
  x.traction_motor_torque_nm = run_.traction_motor_out.torque_nm;
  x.traction_motor_electric_power_w = run_.traction_motor_out.electric_power_w;
  x.battery_power_w = run_.battery_out.terminal_power_w;
  x.battery_power_set_w = run_.control_out.battery_power_set_w;
  x.battery_current_a = run_.battery_out.current_a;
  x.battery_voltage_v = run_.battery_out.terminal_voltage_v;
  x.soc = run_.battery.soc;
  x.compensation_torque_nm = run_.control_out.compensation_torque_nm;
  x.regen_wheel_torque_nm = run_.control_out.regen_wheel_torque_nm;
  return x;
}

sim::RunResult run_cycle(const HybridVehicle& v, const cycle::DriveCycle& cycle_once, const sim::RunOptions& o) {
  return sim::run_cycle_with<Simulation>(v, cycle_once, o);
}

}  // namespace hevsim::hybrid
