#pragma once
// The conventional car's controls: the driver's clutch pedal and gear lever, the throttle and
// the engine's idle governor. Pure logic: it decides, the simulation applies (and tells it
// back whether the clutch has locked).
//
// Inputs per step: pedal, brake, speeds (wheels, engine, clutch input shaft), the gear in the
// transmission and whether its clutch is engaged, the time into the cycle (for a regulated
// gear table), dt.
// Outputs: the lever's gear, the clutch phase, the clutch's friction torque while it slips
// (magnitude), the engine torque request and fuel flag.
//
// Clutch phases:
//   open      clutch disengaged (standstill, declutched coasting, gear 0 of a regulated
//             table): the idle governor holds the engine at idle; the accelerator above
//             engage_pedal starts engaging, also with the brake held (a hill start);
//   shifting  a gear change while moving: clutch open and throttle closed for
//             shift_open_time_s (the lever moves and the synchroniser matches the input shaft
//             at its start), then engaging;
//   engaging  the clutch slips; the simulation locks it when the slip crosses zero.
//             A launch (engaging begun with the input shaft below idle, pedal above engage_pedal),
//             as a driver starts: the engine is held near w_target = max(w_input, w_launch(pedal))
//             and the clutch passes what the engine gives there beyond holding that speed:
//               T_hold = T_alt + J_e k (w_target - w_e),
//               T_e = max(T_mot + pedal (T_max - T_mot), T_hold)   (the throttle, at least T_hold),
//               T_c = clip(min(T_e, T_max(w_e)) - T_hold, 0, capacity);
//             at full pedal the clutch takes the full-load torque at the launch speed, less the
//             alternator. Otherwise (a re-engagement after a shift, or at light pedal) the engine
//             follows w_target = w_input: T_c = min(capacity, reengage_torque_fraction x pedal x
//             T_max(w_e)) (0 at light pedal), T_e = +-T_c + T_alt + J_e k (w_target - w_e);
//   locked    throttle T_e = T_mot(w) + pedal (T_max(w) - T_mot(w)) (pedal 0: fuel cut-off
//             on overrun), the idle governor below idle unless braking.
// Gear choice: a regulated gear table by time when the cycle has one (R83 Annex 4a: gear 0
// = clutch disengaged); otherwise by engine speed: up above upshift(pedal) (if the next gear
// lands above upshift_margin x downshift(pedal)), down below downshift(pedal), at full pedal
// up at the power peak and kickdown to the most powerful gear (the lowest whose engine speed
// is below the power peak); braking below the downshift speed declutches instead. Shifts
// except the power-peak upshift wait min_time_in_gear_s after the last one (no hunting); after
// a kickdown the part-load upshifts wait until the pedal falls below kickdown_release_pedal
// (a speed held on a steep grade keeps its gear).
// An engine speed above the maximum always forces an upshift. No allocation, no I/O.
#include "components/engine.h"
#include "conventional/vehicle.h"

namespace hevsim::conventional {

enum class ClutchPhase : int { open = 0, engaging = 1, locked = 2, shifting = 3 };
const char* name(ClutchPhase p);

struct ConventionalInputs {
  double pedal = 0, brake = 0;
  double wheel_rad_s = 0, engine_rad_s = 0, input_rad_s = 0;
  int gear = 1;                // gear of the transmission's mode
  bool clutch_engaged = false;  // the transmission is in the gear's closed mode
  double cycle_time_s = 0;
  double alternator_torque_nm = 0;  // the load the alternator puts on the crankshaft (> 0)
};

struct ConventionalOutputs {
  int gear = 1;
  ClutchPhase phase = ClutchPhase::open;
  double clutch_torque_nm = 0;   // friction torque magnitude while slipping (0 otherwise)
  double engine_torque_nm = 0;   // request
  bool fuel_on = true;
  double engine_target_rad_s = 0;
  int scheduled_gear = -1;       // the regulated table's gear (-1: none)
};

// What the control remembers from step to step (a run's state, apart from its parameters).
struct ConventionalControlState {
  int gear = 1;
  ClutchPhase phase = ClutchPhase::open;
  double time_in_gear_s = 0, shift_timer_s = 0;
  int shifts = 0;
  bool launch = false;       // the present engagement began with the input shaft below idle
  bool kicked_down = false;  // since the last kickdown the pedal has stayed at or above kickdown_release_pedal
  std::size_t cursor = 0;    // last interval found in the regulated table (monotone time)
};

// The control's logic and parameters (the vehicle's calibration and engine): immutable, so
// one vehicle's control serves any number of runs.
class ConventionalControl {
 public:
  explicit ConventionalControl(const ConventionalVehicle& v) : v_(v), c_(v.calibration), e_(v.engine) {}

  ConventionalControlState initial_state(int gear, ClutchPhase phase) const;
  // One step; `regulated` is the cycle's regulated gear table (nullptr: the engine-speed
  // schedule).
  ConventionalOutputs step(ConventionalControlState& state, const ConventionalInputs& in,
                           const RegulatedGears* regulated, double dt_s) const;

  // The gear the driver selects while declutched at this wheel speed.
  int gear_for_speed(double wheel_rad_s, double pedal) const;

 private:
  int scheduled_gear(ConventionalControlState& s, const RegulatedGears& table, double t) const;
  // The schedule's choice from the present gear.
  int engine_speed_gear(const ConventionalControlState& s, const ConventionalInputs& in) const;
  double engine_speed_in(int gear, double wheel_rad_s) const { return v_.overall_ratio[static_cast<std::size_t>(gear)] * wheel_rad_s; }
  double idle_governor_nm(double w_engine, double alternator_nm) const;

  const ConventionalVehicle& v_;
  const ConventionalCalibration& c_;
  const components::Engine& e_;
};

}  // namespace hevsim::conventional
