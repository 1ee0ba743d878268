#pragma once
// The control unit of the thesis (sections 4.2-4.4), run every step as in the vehicle:
//
//   pedal, brake, measured speeds, SOC  ->  engine torque request and fuel, generator
//   torque, traction-motor torque, friction-brake torque, wanted transmission mode.
//
// Modules, in the order they run each step:
//   1. pedal interpretation: kickdown (1.0), maximum performance (1.1) latched by full
//      pedal below a low speed;
//   2. electric propulsion (4.4.2): electric mode 1 or 2 chosen by the take-off pedal, no
//      mode change while electric, engine start on full pedal, above the pedal's
//      electric speed limit or below the SOC limit; back to electric only from
//      standstill or after the pedal was released below the re-entry speed;
//   3. engine start and stop: the generator cranks the engine through the planetary
//      set; fuel on above the firing speed; a stopping engine is let down to rest, where
//      the one-way clutch holds it;
//   4. variogram (4.4.1) and mode control with hysteresis (4.2.4, 4.4.4): the set point
//      follows a shift line while the pedal's own line is in the shift zone; shifts
//      are asked for only on the line (synchronous clutches); lock-up after a steady
//      time on the lock-up line, released when the pedal line leaves the zone or on braking;
//   5. charge control (4.4.5, 4.4.6): SOCogram battery power by pedal and SOC, tracked
//      with the traction motor (the generator in lock-up); torque compensation raises
//      the engine torque while charging so that the wheel torque does not change;
//   6. engine-speed PI through the generator (4.2.1);
//   7. brakes: regenerative first within the SOCogram's regen line and the machines'
//      and battery's limits, friction brakes for the rest.
//
// Sign convention: machine torque positive = motoring; battery power positive = discharge.
#include <array>

#include "control/calibration.h"
#include "control/plant.h"
#include "control/speed_controller.h"
#include "control/variogram.h"

namespace hevsim::control {

// The operating modes the control unit reports (and the time series records).
enum class OperatingMode : int { electric_1 = 0, electric_2 = 1, hybrid_1 = 2, hybrid_2 = 3, lockup = 4 };
inline constexpr int operating_mode_count = 5;
const char* name(OperatingMode m);

enum class EngineState : int { off = 0, cranking = 1, running = 2, stopping = 3 };
const char* name(EngineState s);

// The ECU's view of its machines: limits at a speed and the electric power maps.
class MachineMaps {
 public:
  virtual ~MachineMaps() = default;
  // The machines' peak torque limits at their speeds (one call a step: the control unit needs all four).
  struct TorqueLimits {
    double generator_min_nm, generator_max_nm, traction_motor_min_nm, traction_motor_max_nm;
  };
  virtual TorqueLimits torque_limits(double generator_rad_s, double traction_motor_rad_s) const = 0;
  virtual double generator_torque_for_power_nm(double speed_rad_s, double electric_power_w) const = 0;
  virtual double traction_motor_torque_for_power_nm(double speed_rad_s, double electric_power_w) const = 0;
  virtual double generator_electric_power_w(double speed_rad_s, double torque_nm) const = 0;
  virtual double traction_motor_electric_power_w(double speed_rad_s, double torque_nm) const = 0;
  // Electric power less shaft power.
  virtual double generator_loss_w(double speed_rad_s, double torque_nm) const = 0;
  virtual double traction_motor_loss_w(double speed_rad_s, double torque_nm) const = 0;
};

struct ControlInputs {
  double pedal = 0.0;  // accelerator, 0 ... 1
  double brake = 0.0;  // brake pedal, 0 ... 1 (fraction of the friction brakes' maximum torque)
  double wheel_rad_s = 0.0, engine_rad_s = 0.0, generator_rad_s = 0.0, traction_motor_rad_s = 0.0;
  double acceleration_m_s2 = 0.0;  // measured vehicle acceleration
  double soc = 0.0;
  double battery_max_discharge_w = 0.0;  // >= 0
  double battery_max_charge_w = 0.0;     // <= 0
  double auxiliary_power_w = 0.0;
  double brake_max_torque_nm = 0.0;  // friction brakes' maximum torque at the wheels
  int transmission_mode = 0;         // 0 mode 1, 1 mode 2, 2 mode 3 (actual)
  bool engine_held = true;           // the one-way clutch holds the engine at rest
};

struct ControlOutputs {
  double engine_torque_nm = 0.0;
  bool fuel_on = false;
  double generator_torque_nm = 0.0;
  double traction_motor_torque_nm = 0.0;
  double friction_brake_torque_nm = 0.0;  // magnitude, at the wheels
  int wanted_transmission_mode = 0;

  // Recorded state of the modules
  OperatingMode mode = OperatingMode::electric_2;
  EngineState engine_state = EngineState::off;
  double effective_pedal = 0.0;
  double raw_set_point_rad_s = 0.0;  // the pedal's own variogram line
  double set_point_rad_s = 0.0;      // after the mode hysteresis
  int holding_line = 0;              // 0 none, 1 the 1-2 shift line, 2 the lock-up line
  double battery_power_set_w = 0.0;  // SOCogram (or regen line)
  double compensation_torque_nm = 0.0;
  double regen_wheel_torque_nm = 0.0;
  bool max_performance = false;
};

// The control unit's run state: the modules' states, the PI's integrator, the torque split's
// last losses and the calibration tables' segments found last. Copied and restored with the run.
struct ControlState {
  EngineState engine_state = EngineState::off;
  int electric_mode = 1;  // 0 electric 1, 1 electric 2
  bool max_performance = false;
  bool electric_allowed = true;
  double steady_time_s = 0.0;
  double downshift_time_s = 0.0;
  int last_mode = -1;
  SpeedControllerState engine_speed;
  // The hybrid torque split's last losses (the start of its fixed-point passes) and the
  // conditions they were found in.
  struct SplitMemory {
    bool valid = false;
    int transmission_mode = 0;
    bool adjust = false, compensate = false;
    double neutral_loss_w = 0.0, loss_w = 0.0;
  } split_memory;
  struct TableHints {
    numerics::Hint2D variogram;
    std::array<numerics::Hint2D, 3> socogram;
    numerics::SegmentHint regen_line, pedal_torque, electric_max_speed, full_load;
    std::array<numerics::SegmentHint, 2> ev_torque;
  } hints;
};

// The control software with its calibration: immutable, shared by every run of a vehicle.
class ControlUnit {
 public:
  ControlUnit(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram);

  // One control cycle: reads the inputs and the run's state, updates the state. The machine
  // maps are the run's (they keep the run's lookup memory).
  ControlOutputs step(ControlState& state, const MachineMaps& maps, const ControlInputs& in, double dt_s) const;

  // The starting state: engine at rest (electric) or running (warm start in hybrid).
  ControlState initial_state(bool engine_running, int transmission_mode) const;

  // Electric propulsion torques matched to the hybrid traction force (thesis fig. 4.7).
  const numerics::Table1D& electric_motor_torque_nm(int electric_mode) const { return ev_torque_[electric_mode]; }

  // Engine torque change that keeps the wheel torque (and the engine-speed balance) when
  // the charging machine's torque changes by one N m, in a transmission mode (seed 3.1.4).
  double compensation_factor(int transmission_mode) const { return compensation_[transmission_mode]; }

  // Wheel torque per N m of traction-motor torque with the engine speed held by the PI.
  double motor_wheel_factor(int transmission_mode) const;

 private:
  const PlantFigures& plant_;
  const ControlCalibration& cal_;
  const Variogram& variogram_;
  EngineSpeedController pi_;
  std::array<numerics::Table1D, 2> ev_torque_;
  std::array<double, 3> compensation_{};
};

}  // namespace hevsim::control
