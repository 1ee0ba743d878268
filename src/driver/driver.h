#pragma once
// Driver model: follows a speed trace with accelerator and brake pedals.
//
// Each step the driver wants the force that the trace needs a look-ahead time from now,
//   F = m_eff a_trace(t + t_look) + F_road(v_trace(t + t_look))      (feed-forward)
//     + kp e + ki integral(e),  e = v_trace(t + t_look / 2) - v       (feedback)
// and turns it into a pedal through its feel for the car, or, when F is below what coasting
// gives, into brake pedal, brake = (F_coast - F) / F_brake_max. The feel: the car's full-pedal
// force F_full(v) = min(F_0, P_max / v) and its pedal progression, the take-off traction F_t(p)
// the car gives against pedal (F_0 = F_t(1)); the pedal for F is the one whose take-off
// traction is F F_0 / F_full(v), so at take-off it is the pedal that gives the force wanted
// (thesis 4.4.2 reads the take-off's electric mode on it), at speed the progression scaled to
// the power. The progression is felt at take-off only: from a speed it blends into the linear
// feel F_full(v) = min(F_max, P_max / v), pedal F / F_full(v), which alone drives the cruise
// and the braking; a car that gives no progression, or whose engine runs (the take-off is
// then not the electric one the progression describes), is felt as linear throughout. At a standstill with the trace at
// rest the driver holds the brake. The integral stops growing while a pedal saturates.
// A manoeuvre can override the accelerator (full pedal, kickdown at a time).
#include <filesystem>
#include <optional>
#include <vector>

namespace hevsim::driver {

struct DriverParams {
  double look_ahead_s = 0.0;
  double kp_n_per_m_s = 0.0;
  double ki_n_per_m = 0.0;
  double full_pedal_force_n = 0.0;   // the driver's feel: force at full pedal at low speed (a car without a progression)
  double full_pedal_power_w = 0.0;   // ... and the power at full pedal
  double coast_force_n = 0.0;        // below this force demand (negative) the brake is used
  double standstill_brake = 0.0;     // brake pedal held at rest
  double pedal_rate_per_s = 0.0;     // how fast the feet move (pedal units per second)
  // The progression is a take-off feel: felt alone up to takeoff_feel_speed_m_s, blended into
  // the linear feel of full_pedal_force_n by linear_feel_speed_m_s (> takeoff_feel_speed_m_s),
  // the linear feel alone from there (and the car's mass without the take-off's inertia).
  double takeoff_feel_speed_m_s = 0.0;
  double linear_feel_speed_m_s = 0.0;
};

DriverParams load_driver(const std::filesystem::path& driver_toml);

// What the driver knows of the car: its mass and road load (for the feed-forward) and its
// pedal progression (for the pedal that gives a force).
struct DriverVehicleFeel {
  double effective_mass_kg = 0.0;  // mass plus rotating inertia
  double road_load_a_n = 0.0;      // F_road = a + c v^2 on a level road
  double road_load_c_n_s2_m2 = 0.0;
  double brake_max_force_n = 0.0;
  // The take-off traction F_t (N) at the pedals: pedals rising from 0 to 1, forces not falling,
  // the last positive. Both empty: the linear feel of DriverParams::full_pedal_force_n.
  std::vector<double> progression_pedal;
  std::vector<double> progression_force_n;
  // The effective mass at take-off (with the machines the wheels drive then); 0: effective_mass_kg.
  double takeoff_effective_mass_kg = 0.0;
};

// The progression of `force` against `pedal` as the driver feels it: the running maximum (a
// force the car gives at some pedal is pressed for at the first pedal that gives it).
void set_progression(DriverVehicleFeel& feel, std::vector<double> pedal, std::vector<double> force_n);

// The feel for a car of this body and mass: its inertia, level road load and brakes.
DriverVehicleFeel feel_for(double mass_kg, double wheel_radius_m, double wheel_inertia_kg_m2, double rolling_coefficient,
                           double gravity_m_s2, double air_density_kg_m3, double cd_a_m2, double brake_max_torque_nm);

struct DriverCommand {
  double pedal = 0.0;  // 0 ... 1
  double brake = 0.0;  // 0 ... 1
  double force_demand_n = 0.0;
};

class Driver {
 public:
  // Throws std::invalid_argument for a progression that breaks the rules above.
  Driver(DriverParams params, DriverVehicleFeel feel);

  // target_now and target_ahead: trace speeds (m/s) at the end of this step and at t + t_look;
  // accel_ahead: the trace's acceleration at t + t_look.
  DriverCommand step(double target_now_m_s, double target_ahead_m_s, double accel_ahead_m_s2, double speed_m_s,
                     double grade_ahead, double dt_s);

  void override_pedal(std::optional<double> pedal) { override_ = pedal; }
  // What the driver hears of the car: its engine running (fuelled) or not. The progression is
  // the car's electric take-off (engine held); a take-off with the engine running is the
  // hybrid's, whose traction near standstill grows with the speed above the electric one's
  // (the split's ceiling, torque_split.h): it is felt as linear, as at speed.
  void hear_engine(bool running) { engine_running_ = running; }
  void reset() {
    integral_ = 0.0;
    pedal_ = brake_ = 0.0;
  }
  const DriverParams& params() const { return p_; }
  // The pedal whose take-off traction is `force_n` (0 ... 1; 1 beyond the full-pedal force).
  double pedal_for_takeoff_force(double force_n) const;
  // The full-pedal force at take-off the driver feels: F_t(1), or full_pedal_force_n.
  double takeoff_full_force_n() const;

 private:
  DriverParams p_;
  DriverVehicleFeel feel_;
  std::optional<double> override_;
  double integral_ = 0.0;
  double pedal_ = 0.0, brake_ = 0.0;
  bool engine_running_ = false;
};

}  // namespace hevsim::driver
