#pragma once
// The rule-based strategy's torque split: the engine, generator and traction-motor torques
// that hold the engine on its set point (the engine-speed PI through the generator, thesis
// 4.2.1), deliver the battery power set point through the machines and keep the wheel torque
// the pedal asks for (torque compensation while charging, 4.4.5); in lock-up the generator
// charges; in electric drive both machines drive (fig. 4.7: the wheel torque matched to the
// hybrid traction at the changeover, shared between traction motor and generator at the least
// electric power, the engine held on the one-way clutch), the generator cranks or lets down
// the engine, the pair compensating the reaction of the engine's inertia at the wheels, or both
// machines brake regeneratively (with the engine at rest or while it is let down).
//
// The hybrid split's memory (its last losses) is kept only from one hybrid step to the next.
//
// Sign convention: machine torque positive = motoring; battery power positive = discharge.
#include <algorithm>
#include <array>
#include <limits>

#include "hybrid/control/brakes.h"
#include "hybrid/control/calibration.h"
#include "hybrid/control/machine_maps.h"
#include "hybrid/control/modes.h"
#include "hybrid/control/plant.h"
#include "hybrid/control/speed_controller.h"
#include "hybrid/control/variogram.h"

namespace hevsim::control {

struct TorqueSplitState {
  SpeedControllerState engine_speed;
  // Fired and not yet at its set point since: the engine runs up on its own torque and the
  // speed loop's proportional action, the traction motor keeping the electric drive's traction.
  bool running_up = false;
  // The hybrid split's last losses (the start of its fixed-point passes) and the conditions
  // they were found in.
  struct SplitMemory {
    bool valid = false;
    int transmission_mode = 0;
    bool adjust = false, compensate = false;
    double neutral_loss_w = 0.0, loss_w = 0.0;
  } memory;
  std::array<numerics::Hint2D, 2> ev_torque_hints;
  std::array<numerics::SegmentHint, 2> pedal_demand_hints;
  // A 1-2 shift's overlap: how far its torque phase has gone from the mode left's split (0) to
  // the oncoming mode's (1); 0 outside an overlap.
  double overlap_blend = 0.0;
  // The last step's electric drive at full pedal (engine off, not braking): the wheel torque it
  // gave, and whether that fell short of what it was asked (the battery's discharge bound, the
  // machines' limits at their speeds or the one-way clutch's reaction cut it); none otherwise.
  double electric_wheel_nm = 0.0;
  bool electric_short = false;
};

// What every split reads: the measured speeds and the machines' limits.
struct SplitInputs {
  double wheel_rad_s = 0.0, speed_m_s = 0.0;
  double engine_rad_s = 0.0, generator_rad_s = 0.0, traction_motor_rad_s = 0.0;
  double pedal = 0.0;  // the driver's accelerator, 0 ... 1
  MachineMaps::TorqueLimits limits{};
  BrakeDemand brake;
  double auxiliary_power_w = 0.0;
  double acceleration_m_s2 = 0.0;  // measured vehicle acceleration (the last step's)
  double soc = 0.0;  // the battery's state of charge (the electric torque matches the SOCogram's assist at it)
  bool max_performance = false;  // the supervisor's maximum-performance line (full pedal): no traction ceiling
  double battery_max_charge_w = -std::numeric_limits<double>::infinity();  // <= 0: the battery's charge limit
  // The battery's discharge bound, W (the hybrid split's traction floors stay within it).
  double battery_max_discharge_w = std::numeric_limits<double>::infinity();
};

struct SplitTorques {
  double engine_nm = 0.0, generator_nm = 0.0, traction_motor_nm = 0.0;
  double compensation_nm = 0.0;   // engine torque added while charging
  double regen_wheel_nm = 0.0;    // regenerative braking torque at the wheels
  double set_point_rad_s = 0.0;   // electric drive: the cranking (or letting-down) target
  double battery_power_set_w = 0.0;  // electric regenerative braking: the regen line
};

// The wheel torque of electric mode `electric_mode` at the machines' calibrated caps with the
// engine held: the traction motor's, and the generator's where its motoring torque towards the
// wheels loads the one-way clutch rather than turning the engine forward (`generator_drives`).
bool generator_drives(const PlantFigures& plant, const ControlCalibration& cal, int electric_mode);
double electric_wheel_cap_nm(const PlantFigures& plant, const ControlCalibration& cal, int electric_mode);
// The most hybrid mode 1 gives at the wheels, at rest or at any speed (its torques' bound): the
// generator holds the engine speed, so it reacts the engine's torque (at most the engine's peak
// torque, within the generator's) and adds only that torque's share at the wheels; the traction
// motor adds its peak torque.
double hybrid_wheel_bound_nm(const PlantFigures& plant);

class TorqueSplit {
 public:
  // `maps` (may be null: no machine losses) is read only while the electric torque table is built.
  TorqueSplit(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
              const MachineMaps* maps = nullptr);

  // The engine-speed loop's action on the engine coordinate toward the set point `sp`: while
  // the engine runs up after firing (state.running_up, until it first reaches `sp` or the car
  // brakes; cleared here then) the proportional action alone, otherwise the PI. Both strategies'
  // hybrid splits use it.
  double speed_action(TorqueSplitState& state, double sp, double engine_rad_s, bool braking, double dt_s) const;
  // Hybrid modes 1 and 2 (the engine speed a free coordinate).
  SplitTorques hybrid(TorqueSplitState& state, const MachineMaps& maps, const SplitInputs& in, int transmission_mode,
                      double set_point_rad_s, double engine_pedal_torque_nm, double engine_full_load_nm,
                      double battery_power_set_w, double dt_s) const;
  // Lock-up (mode 3): the traction motor stands still, the generator charges.
  SplitTorques lockup(TorqueSplitState& state, const MachineMaps& maps, const SplitInputs& in,
                      double engine_pedal_torque_nm, double engine_full_load_nm, double battery_power_set_w) const;
  // A 1-2 shift's overlap (PlantFigures::overlap_1_2: one degree of freedom, the engine at the
  // ratio both modes share, the generator at rest), the torque phase of a clutch-to-clutch
  // handover: the engine's torque and the traction felt ramp linearly from the offgoing mode's
  // split (`offgoing`, its hybrid split at the overlap's speeds, in hybrid mode `offgoing_mode`) to
  // the oncoming one's (`oncoming`, the split the oncoming mode `oncoming_mode` would run after the
  // overlap), `blend` the ramp's position (TorqueSplitState::overlap_blend: 0 the one, 1 the
  // other); the traction motor, the one machine that turns, gives what the engine leaves of the
  // wheels' torque, within its limits. The traction felt in a hybrid mode is its wheels' torque
  // less the reaction of the engine's acceleration through the coupled inertia (ReducedInertia);
  // in the overlap the engine moves with the wheels. So the traction moves from the one split's to
  // the other's with no step at the overlap's start or end (by virtual power the machines' own
  // torques would give the same wheel torque in both only with the engine's acceleration matching
  // the wheels'). The standing generator, whose torque would do no work and only turn battery
  // power into losses, gives none: the closed clutches react the engine. On the overlap's last
  // step (`ends`) it takes up the torque of the split whose mode stays (the oncoming one's at
  // blend 1, else the mode left's), so that the clutch that opens carries none.
  SplitTorques overlap(const SplitTorques& offgoing, int offgoing_mode, const SplitTorques& oncoming, int oncoming_mode,
                       double blend, bool ends, bool braking, const SplitInputs& in) const;
  // The generator torque that balances hybrid mode `mode`'s engine coordinate under the engine's
  // and the traction motor's torques (steady: the engine not accelerated), within its limits.
  double overlap_reaction_nm(int mode, double engine_nm, double traction_motor_nm,
                             const MachineMaps::TorqueLimits& limits) const;
  // Electric drive (engine off, cranking or stopping) in electric mode `electric_mode`, the
  // machines asked for the wheel torque `drive_wheel_nm` while not braking; `engaging`: the
  // take-off mode is being engaged at rest (no torque).
  SplitTorques electric(TorqueSplitState& state, const MachineMaps& maps, const SplitInputs& in, int electric_mode,
                        EngineState engine_state, bool engaging, double drive_wheel_nm, double regen_line_w,
                        double battery_max_discharge_w, double dt_s) const;

  // Electric propulsion torque (thesis fig. 4.7) against pedal and SOC: the wheel torque that,
  // in electric mode `electric_mode`, matches what the hybrid mode it hands over to gives at the
  // same pedal and SOC at the pedal's changeover speed (the engine starts above it): the engine's
  // pedal torque at the variogram's set point through the split, the SOCogram's battery power
  // (the torque compensation keeps a charging power off the wheels), less the auxiliaries and
  // the machines' losses; never negative, within what the two machines' calibrated caps give
  // (`electric_wheel_cap_nm`).
  const numerics::Table2D& electric_wheel_torque_nm(int electric_mode) const { return ev_torque_[electric_mode]; }
  double electric_wheel_torque_nm(int electric_mode, double pedal, double soc, numerics::Hint2D& hint) const {
    return ev_torque_[electric_mode](std::clamp(pedal, 0.0, 1.0), soc, hint);
  }
  // The wheel torque of electric drive at the machines' calibrated caps: the traction motor's,
  // and the generator's where it drives (`generator_drives`).
  double electric_wheel_cap_nm(int electric_mode) const { return wheel_cap_nm_[electric_mode]; }
  // Whether, in electric mode `electric_mode` with the engine held, the generator's motoring
  // torque towards the wheels pushes the engine backwards onto the one-way clutch (or not at
  // all), so that it can add wheel torque; otherwise it would turn the engine forward.
  bool generator_drives(int electric_mode) const { return generator_drives_[electric_mode]; }
  // The ECMS' pedal demand in wheel torque of electric mode `electric_mode`: the engine's pedal
  // torque at the variogram's set point at match_speed_kmh through the split's mechanical path
  // (the generator reacting it, the motor idle), within the traction motor's cap; no SOC in it.
  double pedal_demand_wheel_nm(int electric_mode, double pedal, numerics::SegmentHint& hint) const {
    return pedal_demand_[electric_mode](std::clamp(pedal, 0.0, 1.0), hint);
  }

 private:
  // Electric drive with the engine held: the generator's and the motor's torques for the wheel
  // torque q_wheels (see electric()).
  void electric_drive(const MachineMaps& maps, const SplitInputs& in, int electric_mode, double q_wheels,
                      double battery_max_discharge_w, double& t_gen, double& t_tm) const;

  const PlantFigures& plant_;
  const ControlCalibration& cal_;
  EngineSpeedController pi_;
  std::array<numerics::Table2D, 2> ev_torque_;
  std::array<numerics::Table1D, 2> pedal_demand_;
  std::array<double, 2> wheel_cap_nm_{};
  std::array<bool, 2> generator_drives_{};
};

}  // namespace hevsim::control
