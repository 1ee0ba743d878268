#pragma once
// What the control unit knows about the vehicle it runs in: figures derived from the
// vehicle's data (transmission kinematics, engine curves, machine and road-load data).
// The simulation fills this from the loaded components; tests fill it by hand.
#include <array>

#include "numerics/table.h"

namespace hevsim::control {

// The three torque sources the control unit commands, in this order in every array.
enum Source : int { engine = 0, generator = 1, traction_motor = 2 };

// Linear kinematics of one transmission mode restricted to the three machines:
//   speed_k = per_wheel[k] * w_wheels + per_engine[k] * w_engine
// By virtual power the same numbers give the generalized torques of a torque tau_k:
//   Q_wheels = sum_k per_wheel[k] tau_k,  Q_engine = sum_k per_engine[k] tau_k.
// One-degree-of-freedom modes (lock-up, electric) have per_engine = 0 and the engine
// row of per_wheel set by the mode (1/Itot in lock-up, 0 with the engine held).
struct ModeKinematics {
  std::array<double, 3> per_wheel{};
  std::array<double, 3> per_engine{};
  bool engine_coordinate = false;  // the engine speed is a free coordinate (CVT mode)

  double speed(int k, double w_wheels, double w_engine) const {
    return per_wheel[k] * w_wheels + per_engine[k] * w_engine;
  }
};

// The driveline's inertia in a mode with the engine free, reduced onto its two coordinates
// (wheels, engine): M = S' J S, S the member speeds per unit wheel and engine speed, J the
// members' inertias (the vehicle's mass at the wheels). The equations of motion read
//   wheels * a_wheels + coupling * a_engine = Q_wheels + load,
//   coupling * a_wheels + engine * a_engine = Q_engine + load,
// so accelerating the engine moves the wheels unless Q_wheels carries coupling * a_engine.
// With the engine held, `wheels` alone is the electric mode's inertia.
struct ReducedInertia {
  double wheels_kgm2 = 0.0, coupling_kgm2 = 0.0, engine_kgm2 = 0.0;

  bool known() const { return engine_kgm2 > 0.0; }
  // The engine's acceleration under the generalized torque q_engine_nm (all of it: machines,
  // engine, drag) with the wheels accelerating at a_wheels_rad_s2.
  double engine_acceleration(double q_engine_nm, double a_wheels_rad_s2) const {
    return (q_engine_nm - coupling_kgm2 * a_wheels_rad_s2) / engine_kgm2;
  }
  // The wheel torque that cancels, at the wheels, the reaction of the engine's acceleration
  // under q_engine_nm: coupling * a_engine (0 where the inertia is not known).
  double wheel_reaction_nm(double q_engine_nm, double a_wheels_rad_s2) const {
    return known() ? coupling_kgm2 * (q_engine_nm - coupling_kgm2 * a_wheels_rad_s2) / engine_kgm2 : 0.0;
  }
};

struct PlantFigures {
  // Transmission, engine free: mode 1, mode 2, mode 3 (lock-up); engine held: electric 1, 2.
  std::array<ModeKinematics, 3> hybrid{};
  std::array<ModeKinematics, 2> electric{};
  double itot_shift_1_2 = 0.0;  // w_wheels / w_engine at the synchronous 1->2 shift
  // The 1-2 shift's overlap (both modes' clutches closed): one degree of freedom at
  // itot_shift_1_2, where the generator stands still (per_wheel[generator] ~ 0: its torque does
  // no work, the clutches react it). Not known (all zero) for a transmission without that mode.
  ModeKinematics overlap_1_2{};
  bool overlap_1_2_known = false;
  double itot_lockup = 0.0;     // w_wheels / w_engine in mode 3
  double engine_inertia_at_engine_kgm2 = 0.0;  // reflected on the engine coordinate, mode 1
  std::array<ReducedInertia, 2> free_engine_inertia{};  // hybrid modes 1 and 2 (zero: not known)

  // Engine
  numerics::Table1D engine_full_load_nm;  // against speed in rad/s
  numerics::Table1D engine_motoring_nm;   // closed-throttle torque (< 0) against speed in rad/s
  double engine_idle_rad_s = 0.0, engine_max_rad_s = 0.0, engine_firing_rad_s = 0.0;
  double engine_max_power_rad_s = 0.0, engine_max_torque_rad_s = 0.0, engine_peak_torque_nm = 0.0;
  // The hot fuel map over (speed rad/s, torque N m), g/s, and the fuel's heating value (ECMS).
  numerics::Table2D engine_fuel_rate_hot_g_s;
  double engine_fuel_lhv_j_per_g = 0.0;

  // Machines (peak and continuous ratings)
  double generator_continuous_power_w = 0.0;
  double generator_peak_torque_nm = 0.0;
  double traction_motor_peak_torque_nm = 0.0;
  double generator_max_rad_s = 0.0, traction_motor_max_rad_s = 0.0;

  // Road load on level road, for the calibration generator
  double wheel_radius_m = 0.0, mass_kg = 0.0, cd_a_m2 = 0.0, rolling_coefficient = 0.0;
  double air_density_kg_m3 = 0.0, gravity_m_s2 = 0.0;
  double auxiliary_power_w = 0.0;  // the electrical auxiliaries' load on the battery
  double road_load_force_n(double speed_m_s, double grade = 0.0) const;
};

}  // namespace hevsim::control
