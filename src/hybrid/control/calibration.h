#pragma once
// The control unit's calibration: everything the thesis' control strategies need that
// is a choice rather than a property of the hardware. Loaded from the vehicle's
// control.toml; the variogram itself is generated from these figures and the vehicle
// data (calibration generator, variogram.h), never typed in.
#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include "numerics/table.h"

namespace hevsim::control {

struct VariogramRules {
  std::vector<double> cruise_pedals;     // pedal lines drawn between 0 and 0.99
  std::vector<double> level_out_pedals;  // lines that meet the lock-up line where they level the car (0.2 ... 0.6)
  double shift_zone_1_2 = 0.0;           // half width of the 1-2 shift zone, relative to Itot
  double shift_zone_2_3 = 0.0;           // half width of the 2-3 (lock-up) zone, relative to Itot
  double max_performance_below_m_s = 0.0;  // full pedal below this speed selects the 1.1 line
  double grid_max_speed_m_s = 0.0;
  double grid_step_m_s = 0.0;
  int level_out_pedals_line = 0;  // where level_out_pedals stands in control.toml (for messages)
};

struct ModeControlRules {
  double lockup_steady_time_s = 0.0;       // steady speed this long on the lock-up line engages mode 3
  double lockup_steady_accel_m_s2 = 0.0;   // |acceleration| below this counts as steady
  double downshift_delay_s = 0.0;          // raw set point beyond the 1-2 zone this long forces a downshift
  // Thesis table 4.1: the road gradients (rise over run, positive numbers) at which lock-up is
  // left uphill and downhill, against speed (m/s); it engages only on gradients within
  // lockup_engage_fraction of them.
  numerics::Table1D lockup_release_uphill, lockup_release_downhill;
  double lockup_engage_fraction = 0.0;
};

struct ElectricPropulsionRules {
  double soc_min = 0.0;                    // electric modes only above this SOC
  double soc_stop_margin = 0.0;            // a running engine stops only above soc_min + this
  double mode_1_pedal_min = 0.0;           // take-off pedal above this chooses electric mode 1
  double choice_pedal_rate_per_s = 0.0;    // ... read at rest once the pedal rises slower than this
  numerics::Table1D max_speed_m_s;         // against pedal: the engine starts above it
  double reentry_speed_m_s = 0.0;          // pedal released below this speed: back to electric
  double stop_speed_margin_m_s = 0.0;      // a running engine stops only this far below max_speed_m_s
  double traction_motor_max_torque_nm = 0.0;  // electric propulsion torque cap (thesis fig. 4.7)
  double match_speed_m_s = 0.0;            // hybrid take-off: the electric torque's wheel torque as a floor, faded out by this speed; the ECMS' pedal demand's speed
  double ceiling_speed_m_s = 0.0;          // hybrid near standstill: the electric torque's wheel torque as a ceiling, divided by the fade to this speed
};

struct EngineStartRules {
  double crank_target_rad_s = 0.0;  // generator cranks the engine towards this speed
  double stop_below_rad_s = 0.0;    // a stopping engine below this is let down to rest
  double min_run_s = 0.0;           // a fired engine runs at least this long (a stop sooner is a stall)
  double min_off_s = 0.0;           // a stopped engine stays off this long unless full pedal or the SOC limit
};

struct SpeedControllerGains {
  double kp_nm_per_rad_s = 0.0;  // on the engine coordinate's generalized torque
  double ki_nm_per_rad = 0.0;
};

struct Socogram {
  // Battery power set point (W, positive = discharge) against pedal and SOC, per mode:
  // 0 hybrid mode 1, 1 hybrid mode 2, 2 lock-up.
  std::array<numerics::Table2D, 3> power_w;
  numerics::Table1D regen_power_w;  // against SOC, <= 0: the regenerative-braking line
};

// The control strategies a control.toml can choose (`strategy`); replay is set in code only.
enum class StrategyKind { rule_based, ecms, replay };
const char* to_string(StrategyKind kind);

// The equivalent consumption minimisation strategy's calibration (control.toml [ecms], ecms.h).
enum class Equivalence { constant, adaptive };
const char* to_string(Equivalence e);
// A schedule to follow (StrategyKind::replay: an optimal control sequence through the forward
// model, optimal/replay.h): each entry holds from its time on.
struct ScheduleEntry {
  double time_s = 0.0;
  int transmission_mode = 0;  // 0 mode 1, 1 mode 2, 2 lock-up
  bool engine_on = false;     // fuelled
  double engine_rad_s = 0.0, engine_nm = 0.0;
};

struct EcmsCalibration {
  Equivalence equivalence = Equivalence::constant;
  double s = 2.5;              // equivalence factor: W of fuel power per W of battery power (adaptive: s0)
  double kp_per_soc = 0.0;     // adaptive: s = s0 + kp (soc_target - soc)
  double soc_target = 0.6;     // adaptive
  double s_min = 0.0, s_max = 10.0;  // adaptive: bounds of s
  double decision_period_s = 0.5;    // the operating point is chosen anew this often
  int engine_speed_points = 30;      // idle ... maximum speed
  int engine_torque_points = 15;     // 0 ... full load
  double switch_margin_w = 500.0;     // another engine speed or mode must be this much cheaper
};

struct ControlCalibration {
  std::filesystem::path file;
  StrategyKind strategy = StrategyKind::rule_based;
  // Engine torque request in hybrid modes = min(f(pedal) * peak torque, full load at the speed):
  // a torque-demand pedal map, so that a steady pedal levels the car in lock-up.
  numerics::Table1D pedal_peak_torque_fraction;
  numerics::Table1D pedal_of_peak_torque_fraction;  // its inverse (the map rises strictly)
  VariogramRules variogram;
  ModeControlRules mode;
  ElectricPropulsionRules electric;
  EngineStartRules start;
  SpeedControllerGains engine_speed;
  Socogram socogram;
  double regen_speed_min_m_s = 0.0;  // below this the friction brakes take over
  EcmsCalibration ecms;              // [ecms]: read when present (required with strategy = "ecms")
  std::shared_ptr<const std::vector<ScheduleEntry>> schedule;  // StrategyKind::replay
};

ControlCalibration load_control_calibration(const std::filesystem::path& control_toml);

}  // namespace hevsim::control
