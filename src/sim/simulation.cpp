#include "sim/simulation.h"

#include <algorithm>
#include <cmath>

#include "components/body.h"
#include "numerics/units.h"

namespace hevsim::sim {

namespace {

using units::m_s_to_kmh;
using units::rad_s_to_rpm;

// The cycle driven `n` times back to back (the shared standstill sample once).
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

}  // namespace

RunResult run_cycle(HybridVehicle& v, const cycle::DriveCycle& cycle_once, const RunOptions& o) {
  const cycle::DriveCycle trace = repeated(cycle_once, o.repeat);
  const double dt = o.dt_s;
  const double duration = trace.duration_s();
  const auto steps = static_cast<long>(std::ceil(duration / dt - 1e-9));
  const auto& body = v.body();
  const double r = body.wheel_radius_m;
  const double mass = v.mass_kg();
  const double look = v.driver_params.look_ahead_s;
  const double fuel_density = v.engine.params().fuel_density_g_per_l;
  const double co2_per_l_g = v.engine.params().co2_kg_per_l * 1000.0;
  const auto& tx = v.transmission;
  const auto ie = static_cast<Eigen::Index>(v.m_engine), ig = static_cast<Eigen::Index>(v.m_generator),
             it = static_cast<Eigen::Index>(v.m_traction_motor), iw = static_cast<Eigen::Index>(v.m_wheels);
  const double wheel_inertia = tx.inertia_kgm2()(iw);

  // Initial state: at rest, engine stopped and held, electric mode 2 (the take-off chooses).
  v.battery.set_soc(o.soc_start);
  v.engine.set_coolant_temp_c(o.engine_temp_c);
  auto state = tx.state_at(v.mode_index[1], 0.0, 0.0);
  auto& ecu = v.control_unit();
  ecu.reset(false, 1);
  driver::Driver driver(v.driver_params, v.driver_feel());

  RunResult result;
  RunSummary& s = result.summary;
  s.vehicle = v.spec().name;
  s.cycle = trace.name;
  s.dt_s = dt;
  s.mass_kg = mass;
  s.cycle_distance_m = trace.distance_m();
  s.soc_start = o.soc_start;
  s.engine_temp_start_c = o.engine_temp_c;
  const long record_every = std::max(1L, std::lround(o.record_interval_s / dt));
  if (o.record) result.series.samples.reserve(static_cast<std::size_t>(steps / record_every + 2));

  EnergyAudit& a = s.audit;
  const double ke_start = tx.kinetic_energy_j(state);
  transmission::MemberVector applied = transmission::MemberVector::Zero(static_cast<Eigen::Index>(tx.member_count()));
  double accel = 0.0, distance = 0.0, err_sq = 0.0;
  bool in_miss = false;
  control::EngineState last_engine_state = control::EngineState::off;
  const double rep_T = cycle_once.duration_s();
  RepetitionSummary rep{0, 0, o.soc_start, 0, 0, 0};
  double rep_fuel0 = 0, rep_dist0 = 0;
  int rep_index = 0;

  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double h = std::min(dt, duration - t);

    // 1. Sensors.
    const double w_engine = state.speed_rad_s(ie), w_gen = state.speed_rad_s(ig), w_tm = state.speed_rad_s(it),
                 w_wheels = state.speed_rad_s(iw);
    const double speed = w_wheels * r;
    const double grade_ahead = trace.grade_at(t + look);

    // 2. Driver.
    const auto cmd = driver.step(trace.speed_at(t + h), trace.speed_at(t + look), trace.accel_at(t + look),
                                 speed, grade_ahead, h);

    // 3. Control unit.
    control::ControlInputs in;
    in.pedal = cmd.pedal;
    in.brake = cmd.brake;
    in.wheel_rad_s = w_wheels;
    in.engine_rad_s = w_engine;
    in.generator_rad_s = w_gen;
    in.traction_motor_rad_s = w_tm;
    in.acceleration_m_s2 = accel;
    in.soc = v.battery.soc();
    in.battery_max_discharge_w = v.battery.max_discharge_power_w();
    in.battery_max_charge_w = -v.battery.max_charge_power_w();
    in.auxiliary_power_w = body.auxiliary_load_w;
    in.brake_max_torque_nm = body.friction_brake_max_torque_nm;
    in.transmission_mode = v.control_mode_of(state.mode);
    in.engine_held = state.engine_held;
    const auto out = ecu.step(in, h);

    // 4. Mode shift on synchronous clutches.
    const std::size_t wanted = v.mode_index[static_cast<std::size_t>(out.wanted_transmission_mode)];
    if (wanted != state.mode) {
      const auto slip = tx.synchronous_slip(state, wanted);
      if (slip.ok) {
        const auto done = tx.shift(state, wanted);
        ++s.mode_shifts;
        s.max_shift_slip_relative = std::max(s.max_shift_slip_relative, done.worst_relative_slip);
        a.engagement_loss_j += done.kinetic_energy_loss_j;
      }
    }

    // 5. Component limits; the battery bounds the bus.
    const auto eng = v.engine.evaluate(w_engine, out.engine_torque_nm, out.fuel_on);
    auto gen = v.generator.evaluate(w_gen, out.generator_torque_nm);
    auto tm = v.traction_motor.evaluate(w_tm, out.traction_motor_torque_nm);
    double bus = gen.electric_power_w + tm.electric_power_w + body.auxiliary_load_w;
    auto batt = v.battery.evaluate(bus);
    if (std::abs(batt.terminal_power_w - bus) > 1e-6) {
      ++s.battery_limited_steps;
      const double allowed = batt.terminal_power_w;
      tm = v.traction_motor.evaluate(
          w_tm, v.traction_motor.torque_for_electric_power_nm(w_tm, allowed - gen.electric_power_w - body.auxiliary_load_w));
      bus = gen.electric_power_w + tm.electric_power_w + body.auxiliary_load_w;
      if (std::abs(bus - allowed) > 1.0) {
        gen = v.generator.evaluate(
            w_gen, v.generator.torque_for_electric_power_nm(w_gen, allowed - tm.electric_power_w - body.auxiliary_load_w));
        bus = gen.electric_power_w + tm.electric_power_w + body.auxiliary_load_w;
      }
      batt = v.battery.evaluate(bus);
    }

    // 6. Transmission dynamics.
    const double f_aero = components::aerodynamic_force_n(body, speed);
    const double f_roll = components::rolling_force_n(body, speed, trace.grade_at(t), mass);
    const double f_grade = components::grade_force_n(body, trace.grade_at(t), mass);
    applied(ie) = eng.torque_nm;
    applied(ig) = gen.torque_nm;
    applied(it) = tm.torque_nm;
    applied(iw) = -(f_aero + f_roll + f_grade) * r;
    const auto old_speeds = state.speed_rad_s;
    const auto res = tx.advance(state, applied, h, out.friction_brake_torque_nm);

    // 7. Integrate component states; energy audit at mid-step speeds.
    v.engine.advance(h, eng, w_engine);
    v.battery.advance(h, batt);
    auto mid = [&](Eigen::Index i) { return 0.5 * (old_speeds(i) + state.speed_rad_s(i)); };
    const double v_mid = mid(iw) * r;
    a.fuel_j += eng.fuel_power_w * h;
    a.engine_work_j += eng.torque_nm * mid(ie) * h;
    a.generator_loss_j += (gen.electric_power_w - gen.torque_nm * mid(ig)) * h;
    a.traction_motor_loss_j += (tm.electric_power_w - tm.torque_nm * mid(it)) * h;
    a.battery_terminal_j += batt.terminal_power_w * h;
    a.battery_stored_change_j += batt.stored_power_w * h;
    a.battery_resistive_loss_j += batt.resistive_loss_w * h;
    a.battery_coulombic_loss_j += batt.coulombic_loss_w * h;
    a.auxiliary_j += body.auxiliary_load_w * h;
    a.transmission_drag_j += res.drag_loss_w * h;
    a.friction_brake_j += res.brake_loss_w * h;
    a.engagement_loss_j += res.impact_loss_j;
    a.aerodynamic_j += f_aero * v_mid * h;
    a.rolling_j += f_roll * v_mid * h;
    a.potential_change_j += f_grade * v_mid * h;
    s.fuel_g += eng.fuel_rate_g_s * h;

    const double speed_new = state.speed_rad_s(iw) * r;
    accel = (speed_new - speed) / h;
    distance += v_mid * h;
    const double err_kmh = (speed_new - trace.speed_at(t + h)) * m_s_to_kmh;
    err_sq += err_kmh * err_kmh * h;
    s.trace_error_max_kmh = std::max(s.trace_error_max_kmh, std::abs(err_kmh));
    const bool miss = std::abs(err_kmh) > o.trace_tolerance_kmh;
    if (miss) {
      s.missed_s += h;
      if (!in_miss) s.missed_intervals_s.emplace_back(t, t + h);
      else s.missed_intervals_s.back().second = t + h;
    }
    in_miss = miss;
    s.mode_time_s[static_cast<std::size_t>(out.mode)] += h;
    if (out.engine_state == control::EngineState::running && last_engine_state == control::EngineState::cranking)
      ++s.engine_starts;
    last_engine_state = out.engine_state;

    // Repetition boundaries (multicycle).
    if (o.repeat > 1 && (t + h >= (rep_index + 1) * rep_T - 1e-9 || k == steps - 1)) {
      rep.fuel_g = s.fuel_g - rep_fuel0;
      rep.distance_m = distance - rep_dist0;
      rep.soc_end = v.battery.soc();
      rep.fuel_l_per_100km = rep.distance_m > 0 ? rep.fuel_g / fuel_density / (rep.distance_m / 1e5) : 0.0;
      rep.engine_temp_end_c = v.engine.coolant_temp_c();
      s.repetitions.push_back(rep);
      rep = RepetitionSummary{0, 0, v.battery.soc(), 0, 0, 0};
      rep_fuel0 = s.fuel_g;
      rep_dist0 = distance;
      ++rep_index;
    }

    // 8. Record.
    if (o.record && (k % record_every == 0 || k == steps - 1)) {
      const double w_torque = wheel_inertia * res.acceleration_rad_s2(iw) - applied(iw) - res.wheel_brake_nm -
                              res.drag_nm(iw);
      Sample x{};
      x.time_s = t + h;
      x.target_speed_kmh = trace.speed_at(t + h) * m_s_to_kmh;
      x.speed_kmh = speed_new * m_s_to_kmh;
      x.acceleration_m_s2 = accel;
      x.distance_m = distance;
      x.grade_percent = trace.grade_at(t) * 100.0;
      x.pedal = cmd.pedal;
      x.brake = cmd.brake;
      x.effective_pedal = out.effective_pedal;
      x.operating_mode = static_cast<double>(out.mode);
      x.engine_state = static_cast<double>(out.engine_state);
      x.transmission_mode = static_cast<double>(v.control_mode_of(state.mode) + 1);
      x.holding_line = out.holding_line;
      x.engine_speed_rpm = state.speed_rad_s(ie) * rad_s_to_rpm;
      x.engine_set_point_rpm = out.set_point_rad_s * rad_s_to_rpm;
      x.engine_raw_set_point_rpm = out.raw_set_point_rad_s * rad_s_to_rpm;
      x.engine_torque_nm = eng.torque_nm;
      x.fuel_rate_g_s = eng.fuel_rate_g_s;
      x.coolant_temp_c = v.engine.coolant_temp_c();
      x.cold_factor = eng.cold_factor;
      x.generator_speed_rpm = state.speed_rad_s(ig) * rad_s_to_rpm;
      x.generator_torque_nm = gen.torque_nm;
      x.generator_electric_power_w = gen.electric_power_w;
      x.traction_motor_speed_rpm = state.speed_rad_s(it) * rad_s_to_rpm;
      x.traction_motor_torque_nm = tm.torque_nm;
      x.traction_motor_electric_power_w = tm.electric_power_w;
      x.battery_power_w = batt.terminal_power_w;
      x.battery_power_set_w = out.battery_power_set_w;
      x.battery_current_a = batt.current_a;
      x.battery_voltage_v = batt.terminal_voltage_v;
      x.soc = v.battery.soc();
      x.compensation_torque_nm = out.compensation_torque_nm;
      x.friction_brake_torque_nm = std::abs(res.wheel_brake_nm);
      x.regen_wheel_torque_nm = out.regen_wheel_torque_nm;
      x.wheel_torque_nm = w_torque;
      x.traction_force_n = w_torque / r;
      x.transmission_drag_w = res.drag_loss_w;
      result.series.samples.push_back(x);
    }
  }

  a.kinetic_change_j = tx.kinetic_energy_j(state) - ke_start;
  s.duration_s = duration;
  s.distance_m = distance;
  s.fuel_l = s.fuel_g / fuel_density;
  s.fuel_l_per_100km = distance > 0 ? s.fuel_l / (distance / 1e5) : 0.0;
  s.co2_g_per_km = distance > 0 ? s.fuel_l * co2_per_l_g / (distance / 1000.0) : 0.0;
  s.soc_end = v.battery.soc();
  s.battery_energy_change_kj = a.battery_stored_change_j / 1000.0;
  s.engine_temp_end_c = v.engine.coolant_temp_c();
  s.trace_error_rms_kmh = duration > 0 ? std::sqrt(err_sq / duration) : 0.0;
  return result;
}

nlohmann::json RunSummary::to_json() const {
  nlohmann::json modes;
  for (int m = 0; m < control::operating_mode_count; ++m)
    modes[control::name(static_cast<control::OperatingMode>(m))] = mode_time_s[static_cast<std::size_t>(m)];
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
  return {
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
      {"battery_limited_steps", battery_limited_steps},
      {"repetitions", reps},
  };
}

}  // namespace hevsim::sim
