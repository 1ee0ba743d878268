#pragma once
// Performance tests (thesis section 5.1): 0-100 and 80-120 km/h acceleration, sustained top
// speed, the largest grade held at a speed, the largest take-off grade, and the traction-force
// diagrams (figs. 5.1-5.3), on either architecture (the power-split hybrid or the conventional
// car, by the vehicle's architecture; the traction diagrams on the hybrid only).
//
// Every figure is measured on the simulated car: each run builds a fresh vehicle and steps
// its simulation (hybrid::Simulation or conventional::ConventionalSimulation: the same driver, control and
// physics as the cycle runs) through the one run loop, sim/run_loop.h, with a pedal programme
// as the target and an observer for what the test records and when it stops; nothing is
// computed from a formula for the result. For the conventional car "transmission mode" is the
// gear and the fixed ratio that ends a rolling start's levelling is the clutch locked. The
// test definitions (speeds, time limits, settling times, tolerances, pedals, grades,
// masses, SOCs) are data: data/tests/performance.toml, read strictly.
//
// Criteria (also in the data file's comments):
//  - acceleration: the time from the first full-pedal step to the end speed (interpolated
//    within the step), and the distance in that time. From 0: full pedal from rest (the
//    control unit latches maximum performance, pedal 1.1). From v > 0: rolling start at v,
//    the driver model holds v until lock-up has been engaged for a while (or a limit),
//    then kickdown (pedal 1.0); the test time starts at the kickdown.
//  - sustained (top speed, grade at speed): over the last window the speed stays within a
//    band and the battery is not the source: its mean terminal power is at most a small
//    figure (the auxiliaries' order), or the engine's reserve at its operating point
//    (full-load power at its speed minus its power, mean over the window) covers the
//    battery's mean discharge, so that the engine alone could take over.
//  - top speed: kickdown on a level road until the sustained criterion holds: the run
//    lasts until the SOCogram's charge-sustaining behaviour shows. The top speed is the
//    window's mean speed.
//  - grade at speed: bisection on the grade; a trial starts rolling at the speed on the
//    grade, the driver holds the speed for the settling time; held = the last window's
//    speed within tolerance below the target, not falling, and sustained.
//  - take-off: bisection on the grade; full pedal from rest must reach the stated speed
//    within the stated time.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/time_series.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {

struct PerformanceDefinition {
  std::filesystem::path file;
  double dt_s = 0.01;
  double engine_temp_c = 90.0;
  double soc_start = 0.7;
  double record_interval_s = 0.1;

  std::vector<std::string> summary_masses;  // "test_mass", "gvw"
  std::vector<double> summary_soc_starts;

  struct Acceleration {
    double full_pedal = 1.0;
    double time_limit_s = 60.0;
    double level_time_limit_s = 60.0;
    double level_lockup_hold_s = 2.0;
    double standing_from_kmh = 0.0, standing_to_kmh = 100.0;
    double rolling_from_kmh = 80.0, rolling_to_kmh = 120.0;
  } acceleration;

  struct Sustained {
    double window_s = 30.0;
    double speed_band_kmh = 0.5;
    double battery_neutral_w = 500.0;
  } sustained;

  struct TopSpeed {
    double start_kmh = 120.0;
    double time_limit_s = 1800.0;
  } top_speed;

  struct Grade {
    double speed_kmh = 90.0;
    double settle_s = 60.0;
    double speed_tolerance_kmh = 1.5;
    double grade_min_percent = 0.0, grade_max_percent = 40.0, resolution_percent = 0.1;
  } grade;

  struct Takeoff {
    double target_kmh = 15.0;
    double within_s = 10.0;
    double grade_min_percent = 0.0, grade_max_percent = 60.0, resolution_percent = 0.1;
  } takeoff;

  struct Traction {
    std::vector<double> pedals;
    double kickdown_hold_pedal = 0.99;
    double to_kmh = 200.0;
    double time_limit_s = 120.0;
    double level_accel_m_s2 = 0.02;
    double level_time_s = 5.0;
    double speed_step_kmh = 2.0;
    std::vector<double> road_grades_percent;
    double road_speed_max_kmh = 220.0;
    std::vector<double> soc_starts;
  } traction;
};

// data/tests/performance.toml (under the data folder).
std::filesystem::path default_performance_file();
PerformanceDefinition load_performance_definition(const std::filesystem::path& toml);

// "test_mass" -> body.test_mass_kg, "gvw" -> body.gross_vehicle_mass_kg; else an error.
double mass_for_selector(const vehicle::VehicleSpec& spec, const std::string& selector);

// The conditions of one test: mass, start SOC and engine temperature, step.
struct PerformanceConditions {
  double mass_kg = 0.0;  // 0: the vehicle's test mass
  double soc_start = 0.7;
  double engine_temp_c = 90.0;
  double dt_s = 0.01;
  double record_interval_s = 0.1;
};
PerformanceConditions default_conditions(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def);

struct AccelerationResult {
  double mass_kg = 0, soc_start = 0;
  double from_kmh = 0, to_kmh = 0;
  bool reached = false;
  double time_s = 0, distance_m = 0;  // from the first full-pedal step
  double level_time_s = 0;            // rolling start: levelling before the kickdown
  bool lockup_at_kickdown = false;    // rolling start: fixed ratio when the test started (hybrid: lock-up,
                                      // mode 3; conventional car: clutch locked in gear)
  // Transmission modes during the test (after the kickdown): the hybrid's modes 1-3, the
  // conventional car's gears 1-n; the time in each (index mode - 1).
  int min_transmission_mode = 0, max_transmission_mode = 0;
  std::vector<double> transmission_mode_time_s;
  double soc_end = 0;
  sim::TimeSeries series;  // the whole run, time 0 and distance 0 at the test start
  nlohmann::json to_json() const;
};

AccelerationResult run_acceleration(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                                    const PerformanceConditions& c, double from_kmh, double to_kmh);

// The state of a car holding a speed over the last window of a run.
struct SustainedState {
  double mean_speed_kmh = 0, speed_min_kmh = 0, speed_max_kmh = 0, speed_change_kmh = 0;  // end - window start
  double battery_mean_w = 0;         // terminal power, > 0 discharge
  double engine_mean_power_w = 0;
  double engine_reserve_w = 0;       // full-load power at its speed minus its power, mean
  double engine_load_fraction = 0;   // engine torque / full-load torque, mean
  double engine_speed_rpm = 0;       // mean
  double traction_force_n = 0;       // wheel force, mean
  double road_load_n = 0;            // at the mean speed and the grade, body road-load functions
  double soc_start = 0, soc_end = 0; // window
  int transmission_mode = 0;         // at the end
  bool speed_steady = false, battery_not_source = false;
  nlohmann::json to_json() const;
};

struct TopSpeedResult {
  double mass_kg = 0, soc_start = 0;
  bool sustained = false;
  double top_speed_kmh = 0;
  double time_to_steady_s = 0;
  double peak_speed_kmh = 0;  // the run's momentary peak (not the result)
  SustainedState state;
  std::string criterion;
  sim::TimeSeries series;
  nlohmann::json to_json() const;
};

TopSpeedResult run_top_speed(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                             const PerformanceConditions& c);

struct GradeTrial {
  double grade_percent = 0;
  bool held = false;
  SustainedState state;
};

struct GradeResult {
  double mass_kg = 0, soc_start = 0, speed_kmh = 0;
  std::optional<double> grade_percent;  // none: not even the lowest grade is held
  bool at_search_limit = false;         // the highest grade searched was held
  std::vector<GradeTrial> trials;
  std::string criterion;
  sim::TimeSeries series;               // the trial at the reported grade
  sim::TimeSeries failing_series;       // the lowest grade tried that was not held
  nlohmann::json to_json() const;
};

// One trial of the grade test: held at the speed on the grade? (series optional)
GradeTrial run_grade_trial(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                           const PerformanceConditions& c, double speed_kmh, double grade_percent,
                           sim::TimeSeries* series = nullptr);
GradeResult run_grade_at_speed(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                               const PerformanceConditions& c, double speed_kmh);

struct TakeoffTrial {
  double grade_percent = 0;
  bool reached = false;
  double time_s = 0;  // to the target speed
};

struct TakeoffResult {
  double mass_kg = 0, soc_start = 0, target_kmh = 0, within_s = 0;
  std::optional<double> grade_percent;
  bool at_search_limit = false;
  std::vector<TakeoffTrial> trials;
  std::string criterion;
  sim::TimeSeries series;          // the trial at the reported grade
  sim::TimeSeries failing_series;  // the lowest grade tried that was not reached
  nlohmann::json to_json() const;
};

TakeoffTrial run_takeoff_trial(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                               const PerformanceConditions& c, double grade_percent,
                               sim::TimeSeries* series = nullptr);
TakeoffResult run_takeoff(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                          const PerformanceConditions& c);

struct TractionPoint {
  double speed_kmh = 0, traction_force_n = 0;
  int transmission_mode = 0;
};
struct TractionCurve {
  double pedal = 0;  // 1.1: full pedal from rest (maximum performance)
  double soc_start = 0;
  std::string end;   // why the run ended: "to_kmh", "lock-up", "levelled", "time_limit"
  std::vector<TractionPoint> points;
};
struct RoadLoadCurve {
  double grade_percent = 0;
  std::vector<std::pair<double, double>> points;  // speed_kmh, force_n
};
struct TractionResult {
  double mass_kg = 0, soc_start = 0;
  std::vector<TractionCurve> pedal_curves;  // at soc_start
  std::vector<TractionCurve> soc_curves;    // full pedal from rest, over the start SOCs
  std::vector<RoadLoadCurve> road_load;
  nlohmann::json to_json() const;
  std::string curves_csv() const;     // curve,pedal,soc_start,speed_kmh,traction_force_n,transmission_mode
  std::string road_load_csv() const;  // grade_percent,speed_kmh,road_load_n
};

// One traction curve: pedal p (<= 1.0 held from rest, 1.0 kickdown after the latch
// speed, 1.1 full pedal from rest).
TractionCurve run_traction_curve(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                                 const PerformanceConditions& c, double pedal);
TractionResult run_traction(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                            const PerformanceConditions& c);

struct SummaryRow {
  std::string mass_selector;
  double mass_kg = 0, soc_start = 0;
  std::optional<double> accel_0_100_s, accel_80_120_s, top_speed_kmh, grade_at_90_percent, takeoff_grade_percent;
  nlohmann::json to_json() const;
};

// Every test at the definition's masses and start SOCs (engine temperature and step from c).
std::vector<SummaryRow> run_summary(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                                    const PerformanceConditions& c);

}  // namespace hevsim::scenarios
