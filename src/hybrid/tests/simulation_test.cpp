// Whole-vehicle behaviour of the reference hybrid: cycle following, energy audit,
// mode logic in closed loop, SOC window, determinism and an allocation-free step.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>
#include <tuple>
#include <vector>

#include "cycle/drive_cycle.h"
#include "io/error.h"
#include "numerics/units.h"
#include "hybrid/control/torque_split.h"
#include "hybrid/simulation.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;

// Counts heap allocations made while `counting` is set (the step loop must make none).
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace
// The replacements pair malloc with free on purpose; GCC cannot see that through gtest.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

const fs::path kData = HEVSIM_TEST_DATA_DIR;

const vehicle::VehicleSpec& spec() {
  static const auto s = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}

sim::RunResult run(const std::string& cycle, double soc = 0.6, int repeat = 1, bool record = false) {
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.soc_start = soc;
  o.repeat = repeat;
  o.record = record;
  return run_cycle(*car, cycle::load_cycle(kData / "cycles" / (cycle + ".csv")), o);
}

}  // namespace

// With one battery string, a high SOC floor and a heavy car (the gross mass: at 1900 kg the two
// machines sharing the electric drive at their least losses leave 11 such steps) and a brisk
// take-off (30 km/h in 6 s: a gentler one is taken in electric mode 1, whose draw stays within
// the limits) the battery's limits bind in many steps. The limits are applied to the bus at the
// step's start speeds, but the machines draw
// their shaft power at the step's mean speeds; a draw beyond the battery's matched load cannot
// be delivered, and the battery's clamp leaked energy no source gave. The step is cut back and
// taken again at the speeds it used, so the audit closes to rounding.
TEST(Simulation, AuditClosesWhereTheBatteryLimitsBind) {
  const fs::path vehicle_toml = kData / "vehicles" / "reference-hev" / "vehicle.toml";
  const auto limited = vehicle::load_vehicle(
      vehicle_toml, {{vehicle::role_file(vehicle_toml, "battery"), "parallel_strings", 1, std::nullopt},
                     {vehicle::role_file(vehicle_toml, "control"), "electric_propulsion.soc_min", 0.59, std::nullopt},
                     {vehicle_toml, "body.test_mass_kg", 2000, std::nullopt}});
  const fs::path cycle_csv = fs::temp_directory_path() / "hevsim_battery_limited_cycle.csv";
  std::ofstream(cycle_csv) << "time_s,speed_kmh\n0,0\n5,0\n11,30\n35,50\n45,20\n55,0\n60,0\n";
  auto car = hybrid::HybridVehicle::build(limited);
  sim::RunOptions o;
  o.record = false;
  const auto r = run_cycle(*car, cycle::load_cycle(cycle_csv), o).summary;
  EXPECT_GT(r.battery_limited_steps, 20);
  EXPECT_LT(std::abs(r.audit.residual_relative()), 1e-9);
}

// The same on US06 with a one-string battery (its matched load, about 22 kW, binds for seconds
// at a time): the run closes its audit to rounding, far within max_audit_residual.
TEST(Simulation, OneStringBatteryOnUs06ClosesItsAudit) {
  const fs::path vehicle_toml = kData / "vehicles" / "reference-hev" / "vehicle.toml";
  const auto one_string =
      vehicle::load_vehicle(vehicle_toml, {{vehicle::role_file(vehicle_toml, "battery"), "parallel_strings", 1, std::nullopt}});
  auto car = hybrid::HybridVehicle::build(one_string);
  sim::RunOptions o;
  o.record = false;
  const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / "us06.csv"), o).summary;
  EXPECT_GT(r.battery_limited_steps, 1000);
  EXPECT_LT(std::abs(r.audit.residual_relative()), 1e-9);
}

class ReferenceCycle : public ::testing::TestWithParam<const char*> {};

TEST_P(ReferenceCycle, FollowsTheTraceAndClosesTheEnergyAudit) {
  const auto r = run(GetParam()).summary;
  // Distance within 0.5 % of the cycle's (issue criterion).
  EXPECT_NEAR(r.distance_m, r.cycle_distance_m, 0.005 * r.cycle_distance_m);
  // Trace following within 2 km/h everywhere on these cycles (the reference car's limits
  // allow it; measured max 0.98, 1.92, 0.72 km/h), and the report is consistent with it.
  EXPECT_LT(r.trace_error_max_kmh, 2.0);
  EXPECT_EQ(r.missed_s, 0.0);
  EXPECT_TRUE(r.missed_intervals_s.empty());
  // The audit closes to integration rounding: every flow is accounted at mid-step speeds,
  // so anything above 1e-5 of the energy turnover is a leak in the bookkeeping.
  EXPECT_LT(std::abs(r.audit.residual_relative()), 1e-5);
  EXPECT_GT(r.audit.fuel_j, 0.0);
  // Mode times cover the run; the engine was started and the battery stayed in its window.
  double total = 0;
  for (const auto& [mode, t] : r.mode_time_s) total += t;
  EXPECT_NEAR(total, r.duration_s, 1e-6);
  EXPECT_GE(r.engine_starts, 1);
  EXPECT_GT(r.soc_end, spec().battery->soc_min);
  EXPECT_LT(r.soc_end, spec().battery->soc_max);
  // Shifts only at synchronous clutches: within the transmission data's tolerance
  // (1 rad/s absolute, or 0.2 % relative at speed).
  EXPECT_GT(r.mode_shifts, 0);
  EXPECT_LE(r.max_shift_slip_rad_s, 1.0);
  // The drivability figures: every start of the control unit's is a fuelled start (restarts
  // of an engine being let down count too), an engine stopped as often as started (give or
  // take the last), the loops' figures present.
  const auto& d = r.drivability;
  EXPECT_GE(d.engine_starts, r.engine_starts);
  ASSERT_TRUE(d.engine_stops && d.stalls && d.lockup_engagements && d.engine_speed_error_rms_rpm &&
              d.battery_outside_band_s);
  EXPECT_LE(std::abs(*d.engine_stops - d.engine_starts), 1);
  EXPECT_LE(*d.stalls, *d.engine_stops);
  EXPECT_GT(d.jerk_rms_m_s3, 0.0);
  EXPECT_LE(d.jerk_p99_m_s3, d.jerk_max_m_s3);
  EXPECT_GT(*d.engine_speed_error_rms_rpm, 0.0);
  EXPECT_LE(*d.engine_speed_error_rms_rpm, *d.engine_speed_error_max_rpm);
  EXPECT_TRUE(r.to_json().at("drivability").at("stalls").is_number());
}

INSTANTIATE_TEST_SUITE_P(Cycles, ReferenceCycle, ::testing::Values("nedc", "ftp75", "hwfet"));

TEST(Simulation, SameInputsSameResultsBitForBit) {
  const auto a = run("eudc").summary;
  const auto b = run("eudc").summary;
  EXPECT_EQ(a.fuel_g, b.fuel_g);
  EXPECT_EQ(a.soc_end, b.soc_end);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.audit.residual_j(), b.audit.residual_j());
}

TEST(Simulation, SocogramKeepsTheSocInItsWindowOverARepeatedCityCycle) {
  const auto r = run("ece15x4", 0.6, 3, true);
  double lo = 1, hi = 0;
  for (const auto& s : r.series.rows<hybrid::Sample>()) {
    lo = std::min(lo, s.soc);
    hi = std::max(hi, s.soc);
  }
  const auto& cal = spec();
  EXPECT_GT(lo, cal.battery->soc_min + 0.1);  // the SOCogram charges long before the floor
  EXPECT_LT(hi, cal.battery->soc_max);
  ASSERT_EQ(r.summary.repetitions.size(), 3u);
  // Electric driving is used: the city cycle is mostly electric at this SOC (thesis 5.2).
  EXPECT_GT(r.summary.mode_time_s[0].second + r.summary.mode_time_s[1].second, 0.5 * r.summary.duration_s);
}

TEST(Simulation, NoElectricDrivingBelowTheSocLimit) {
  const auto r = run("ece15x4", 0.40, 1, true);
  auto car = hybrid::HybridVehicle::build(spec());
  const double soc_min = car->calibration.electric.soc_min;
  int electric_below = 0;
  for (const auto& s : r.series.rows<hybrid::Sample>()) {
    const bool electric_drive = s.engine_state == 0.0 && s.speed_kmh > 1.0;
    if (electric_drive && s.soc < soc_min - 1e-3) ++electric_below;
  }
  EXPECT_EQ(electric_below, 0);
  EXPECT_GT(r.summary.soc_end, r.summary.soc_start);  // the SOCogram charges from below the limit
}

namespace {
// A synthetic trace: accelerate to 90 km/h, hold; grade of `grade` from t_grade on.
cycle::DriveCycle hold_90(double t_grade, double grade, double t_end) {
  cycle::DriveCycle c;
  c.name = "hold-90";
  for (double t = 0; t <= t_end + 1e-9; t += 1.0) {
    c.time_s.push_back(t);
    c.speed_m_s.push_back(std::min(t / 30.0, 1.0) * 90.0 / 3.6);
    c.grade.push_back(t >= t_grade ? grade : 0.0);
  }
  return c;
}
}  // namespace

TEST(Simulation, LockupEngagesWhenLevelledAt90AndReleasesOnATwoPercentGradient) {
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.record = true;
  o.record_interval_s = 1.0;
  const auto r = run_cycle(*car, hold_90(100.0, 0.02, 160.0), o);
  auto mode_at = [&](double t) {
    for (const auto& s : r.series.rows<hybrid::Sample>())
      if (s.time_s >= t - 1e-9) return static_cast<int>(s.transmission_mode);
    return -1;
  };
  EXPECT_EQ(mode_at(95.0), 3);   // levelled on the flat: lock-up
  EXPECT_NE(mode_at(150.0), 3);  // on 2 %: the pedal leaves the lock-up zone (thesis table 4.1: 1.6 % at 90)
  EXPECT_LT(r.summary.trace_error_max_kmh, 3.0);
}

namespace {
// Issue 18 item 5: accelerate to `kmh`, level out on the flat, then the grade in steps of
// 0.1 percentage point every 15 s, uphill (sign +1) or downhill (-1), to 0.8 point beyond
// `to_pct`.
cycle::DriveCycle grade_steps(double kmh, double sign, double to_pct) {
  cycle::DriveCycle c;
  c.name = "grade-steps";
  const double t_level = kmh / 3.6 / 1.0 + 40.0;  // 1 m/s2, then 40 s on the level
  const int steps = static_cast<int>(std::round(to_pct / 0.1)) + 8;
  const double t_end = t_level + 15.0 * steps;
  for (double t = 0; t <= t_end + 1e-9; t += 1.0) {
    c.time_s.push_back(t);
    c.speed_m_s.push_back(std::min(t * 1.0, kmh / 3.6));
    const double k = t < t_level ? 0.0 : std::floor((t - t_level) / 15.0) + 1.0;
    c.grade.push_back(sign * 0.001 * std::min(k, static_cast<double>(steps)));
  }
  return c;
}
}  // namespace

// Lock-up is left at the gradients of the thesis' table 4.1 (within 0.2 percentage point: two
// of the test's steps), uphill and downhill at 70, 90 and 110 km/h, and neither hunts: one
// engagement on the level and one release on the grade. Before, the lock-up zone read on the
// driver's pedal released it uphill at 1.11/1.16/1.27 % and downhill at -0.74/-0.76/-0.87 %, and
// engaged and released 13-18 times on a gentle downhill.
TEST(Lockup, ReleasesAtTheThesisGradientsUpAndDownhillWithoutHunting) {
  const auto& rules = spec().hybrid_control->mode;
  for (const double kmh : {70.0, 90.0, 110.0}) {
    for (const double sign : {1.0, -1.0}) {
      const auto& table = sign > 0 ? rules.lockup_release_uphill : rules.lockup_release_downhill;
      const double release_pct = 100.0 * table(kmh / 3.6);
      SCOPED_TRACE(std::to_string(kmh) + " km/h, " + (sign > 0 ? "uphill " : "downhill ") + std::to_string(release_pct) + " %");
      auto car = hybrid::HybridVehicle::build(spec());
      sim::RunOptions o;
      o.record = true;
      o.record_interval_s = 0.1;
      const auto cycle = grade_steps(kmh, sign, release_pct);
      const auto r = run_cycle(*car, cycle, o);
      int engagements = 0, releases = 0;
      double released_at_pct = 0.0;
      int last = 0;
      for (const auto& x : r.series.rows<hybrid::Sample>()) {
        const int mode = static_cast<int>(x.transmission_mode);
        if (mode == 3 && last != 3 && last != 0) ++engagements;
        if (mode != 3 && last == 3) {
          ++releases;
          if (releases == 1) released_at_pct = 100.0 * std::abs(cycle.grade_at(x.time_s));
        }
        last = mode;
      }
      EXPECT_EQ(engagements, 1);
      EXPECT_EQ(releases, 1);
      EXPECT_NEAR(released_at_pct, release_pct, 0.2 + 1e-9);
      EXPECT_LT(r.summary.trace_error_max_kmh, 3.0);
    }
  }
}

// Issue 18 item 6a (thesis 4.4.4: "since the mode shifts involve movement of mechanical
// clutches, there must be a time interval in which these shifts take place"). Full pedal from
// rest through the 1-2 shift: at the synchronous point C22 engages while C71 still holds, the
// transmission turning at the one ratio both modes share, and C71 opens after the
// transmission's shift_time_s. So for that time (to a step) the speeds satisfy both modes'
// constraints, the engine turns on the shift line with its set point held there, the traction
// carries on (no step in the wheels' acceleration beyond kAccelStep between two steps), the car
// goes on in mode 2, and the audit closes. Before, the shift was instant: the speeds met both
// modes' constraints in no step, the engine leaving the line the step after.
TEST(ShiftInterval, FullPedalThroughTheOneTwoShiftHoldsTheShiftLineForTheShiftTime) {
  auto car = hybrid::HybridVehicle::build(spec());
  const auto& tx = car->transmission;
  const double shift_time = tx.description().shift_time_s;
  constexpr double h = 0.01;
  // m/s2 between two 0.01 s steps (10 m/s3 of jerk for a step): the engagement takes from the
  // wheels the torque that turns the engine up the line with the car (0.088 m/s2 measured).
  constexpr double kAccelStep = 0.1;
  hybrid::Simulation s(*car, sim::InitialState{0.7, 90.0, 0.0});
  const auto m1 = car->mode_index[0], m2 = car->mode_index[1];
  const double i12 = car->plant.itot_shift_1_2;
  const auto ie = static_cast<Eigen::Index>(car->m_engine), iw = static_cast<Eigen::Index>(car->m_wheels);
  double held_from = -1.0, held_to = -1.0, last_accel = std::nan(""), worst_step = 0.0;
  int held_runs = 0;
  bool was_held = false;
  std::vector<std::pair<double, double>> accel;  // (time, acceleration)
  while (s.time_s() < 30.0 && s.speed_m_s() < 115.0 / 3.6) {
    const double w_wheels_start = s.state().transmission.speed_rad_s(iw);
    s.step({1.0, 0.0, 0.0}, 0.0, h);
    accel.emplace_back(s.time_s(), s.acceleration_m_s2());
    const auto& w = s.state().transmission.speed_rad_s;
    const double ref = w.cwiseAbs().maxCoeff();
    const bool both = ref > 1.0 && s.state().transmission.speed_rad_s(ie) > 0.0 &&
                      (tx.constraint_matrix(m1) * w).cwiseAbs().maxCoeff() < 1e-9 * ref &&
                      (tx.constraint_matrix(m2) * w).cwiseAbs().maxCoeff() < 1e-9 * ref;
    if (both) {
      if (!was_held) {
        ++held_runs;
        held_from = s.time_s();
      }
      held_to = s.time_s();
      EXPECT_NEAR(w(iw) / w(ie), i12, 1e-9 * i12) << "at " << s.time_s();
      EXPECT_EQ(s.control_outputs().holding_line, 1) << "at " << s.time_s();
      EXPECT_NEAR(s.control_outputs().set_point_rad_s, w_wheels_start / i12, 1e-9 * w_wheels_start / i12) << "at " << s.time_s();
    }
    was_held = both;
  }
  EXPECT_EQ(held_runs, 1);
  // The shift time resolved to a step; a shift begun at a step's start shows its first state at
  // the step's end.
  EXPECT_NEAR(held_to - held_from, shift_time, h + 1e-9);
  EXPECT_EQ(s.transmission_mode(), 2);
  ASSERT_GT(held_to, 0.0);
  std::fprintf(stderr, "held from %.3f to %.3f\n", held_from, held_to);
  // The traction across the shift: one second either side of the overlap.
  for (const auto& [t, a] : accel) {
    if (t < held_from - 1.0 || t > held_to + 1.0) continue;
    if (!std::isnan(last_accel)) worst_step = std::max(worst_step, std::abs(a - last_accel));
    last_accel = a;
  }
  std::fprintf(stderr, "worst acceleration step %.4f m/s2\n", worst_step);
  EXPECT_LT(worst_step, kAccelStep);
  EXPECT_LT(std::abs(s.audit().residual_relative()), 1e-5);
}

// In a 1-2 shift's overlap the generator stands still at the synchronous point (mode 1's and
// mode 2's generator speed both pass through zero there): its torque does no work, it only
// turns battery power into losses, and the closed clutches can react the engine instead. The
// control unit, told of the overlap, leaves it unloaded but on the overlap's last step, when it
// takes up the reaction of the mode that stays so that the clutch that opens carries none. So in
// every overlap of the US06, in all steps but the last, the generator draws no more than with no
// torque at its speed (1 W for rounding); and in its full-pedal kick-downs (mode 2 -> 1; the two
// take-offs and one at 32 km/h) the traction at the overlap's first step is not more than 100 N
// below the traction of the step before it (the motor, not the generator, gives the wheels
// their torque). Before, the mode-2 split ran on in the overlap: 137-150 N m on the standing
// generator, 5.5-7.5 kW of loss, the traction falling.
TEST(ShiftInterval, TheStandingGeneratorIsUnloadedInTheOverlap) {
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.record = true;
  o.record_interval_s = 0.01;
  const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / "us06.csv"), o);
  const auto& rows = r.series.rows<hybrid::Sample>();
  int overlaps = 0, kickdowns = 0;
  double worst_draw_w = -1e300;
  for (std::size_t i = 1; i + 1 < rows.size(); ++i) {
    if (!rows[i].shift_overlap || rows[i - 1].shift_overlap) continue;
    ++overlaps;
    std::size_t last = i;
    while (last + 1 < rows.size() && rows[last + 1].shift_overlap) ++last;
    for (std::size_t j = i; j < last; ++j) {
      const auto& x = rows[j];
      const double no_torque_w = car->generator.electric_power_w(x.generator_speed_rpm / units::rad_s_to_rpm, 0.0);
      worst_draw_w = std::max(worst_draw_w, x.generator_electric_power_w - no_torque_w);
      EXPECT_LE(x.generator_electric_power_w, no_torque_w + 1.0) << "at " << x.time_s;
    }
    const auto& before = rows[i - 1];
    if (before.pedal >= 0.999 && before.transmission_mode == 2 && last + 1 < rows.size() &&
        rows[last + 1].transmission_mode == 1) {
      ++kickdowns;
      // The torque phase starts from the mode left's split: no step in the traction (the band of
      // TheTractionRampsThroughTheOverlapWithTheDriversDemand, the pedal held).
      EXPECT_GE(rows[i].traction_force_n, before.traction_force_n - 100.0) << "at " << rows[i].time_s;
      std::fprintf(stderr, "kick-down at %.2f s: traction before %.0f N, in the overlap %.0f ... %.0f N\n", before.time_s,
                   before.traction_force_n, rows[i].traction_force_n, rows[last].traction_force_n);
    }
  }
  std::fprintf(stderr, "%d overlaps, %d full-pedal kick-downs; the generator's worst draw above no torque %.1f W\n",
               overlaps, kickdowns, worst_draw_w);
  EXPECT_GE(overlaps, 2);
  EXPECT_GE(kickdowns, 2);
}

// A 1-2 shift's overlap is a clutch-to-clutch handover's torque phase: the engine's torque and
// the traction felt ramp from the mode left's split to the oncoming mode's, so what the wheels
// feel moves with the driver's demand and does not step at the overlap's start, within it
// or at its end (the oncoming split is run as the mode's first step after the overlap runs it).
// The band, per 0.01 s step: 100 N (5.9 m/s3 of jerk at the 1700 kg test mass, below the
// 10 m/s3 usually taken as a shift's noticeable jerk) plus what the driver's own change in that
// step may ask (the pedal's: 6 kN, about the hybrid's traction at full pedal near the shift speed,
// per unit; the brake's: the friction brakes' force per unit; a step in which the driver touches
// or releases the brake is the driver's: the engine's fuel cut ends or begins). Every overlap of
// the FTP-75, each with a pedal (or brake) moving less than 0.2 a step, 1-2 and 2-1 shifts, under
// the pedal and braking. Before, the overlap's own split (the pedal's engine torque, the motor on the battery's
// set point) stepped the traction at the start: +130 N at pedal 0.38 (charging), -3.0 and -5.2 kN
// in two 2-1 shifts while braking lightly (the motor at its limit on the regenerative line, past
// the driver's demand), up to +0.7 kN at a 1-2 shift's end. The audit closes.
TEST(ShiftInterval, TheTractionRampsThroughTheOverlapWithTheDriversDemand) {
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.record = true;
  o.record_interval_s = 0.01;
  const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / "ftp75.csv"), o);
  const auto& rows = r.series.rows<hybrid::Sample>();
  constexpr double kBaseN = 100.0, kPedalN = 6000.0;
  const double brake_n = car->body().friction_brake_max_torque_nm / car->body().wheel_radius_m;
  int up = 0, down = 0;
  double worst_excess_n = -1e300;
  for (std::size_t i = 1; i + 1 < rows.size(); ++i) {
    if (!rows[i].shift_overlap || rows[i - 1].shift_overlap) continue;
    std::size_t last = i;
    while (last + 1 < rows.size() && rows[last + 1].shift_overlap) ++last;
    const int from = rows[i - 1].transmission_mode, to = rows[last + 1].transmission_mode;
    up += from == 1 && to == 2;
    down += from == 2 && to == 1;
    for (std::size_t j = i; j <= last + 1; ++j) {  // the step into the overlap to the first after it
      const auto& x = rows[j];
      const auto& p = rows[j - 1];
      if ((x.brake > 0.0) != (p.brake > 0.0)) continue;  // the driver touches or releases the brake
      const double band = kBaseN + kPedalN * std::abs(x.pedal - p.pedal) + brake_n * std::abs(x.brake - p.brake);
      const double step = std::abs(x.traction_force_n - p.traction_force_n);
      worst_excess_n = std::max(worst_excess_n, step - band);
      EXPECT_LE(step, band) << "at " << x.time_s << " (" << from << " -> " << to << ", overlap from " << rows[i].time_s << ")";
    }
  }
  std::fprintf(stderr, "%d 1-2 and %d 2-1 shifts through the overlap; worst traction step less its band %.0f N\n", up,
               down, worst_excess_n);
  EXPECT_GE(up, 5);
  EXPECT_GE(down, 2);
  EXPECT_LT(std::abs(r.summary.audit.residual_relative()), 1e-9);
}

// The engine's torque and fuel are evaluated at the step's start speed (its full-load limit
// there): the recorded operating point pairs the torque with that speed, so every point lies
// within the full-load line. The step's end speed (engine_speed_rpm) of an engine slowing at
// full load is lower, where the line is lower too: paired with it, points lay above the line.
TEST(Simulation, RecordedEngineOperatingPointsLieWithinTheFullLoadLine) {
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.record = true;
  o.record_interval_s = 0.01;
  const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / "us06.csv"), o);
  int points = 0, over_at_operating = 0, over_at_end = 0;
  for (const auto& x : r.series.rows<hybrid::Sample>()) {
    if (x.engine_state != 2 || x.engine_torque_nm <= 0.0) continue;
    ++points;
    auto over = [&](double rpm) { return x.engine_torque_nm > car->engine.max_torque_nm(rpm / units::rad_s_to_rpm) * (1 + 1e-12) + 1e-9; };
    if (over(x.engine_operating_speed_rpm)) ++over_at_operating;
    if (over(x.engine_speed_rpm)) ++over_at_end;
  }
  std::fprintf(stderr, "%d points; above the full load at the operating speed %d, at the step's end speed %d\n", points,
               over_at_operating, over_at_end);
  EXPECT_GT(points, 10000);
  EXPECT_EQ(over_at_operating, 0);
}

TEST(Simulation, TimeSeriesRecordsEveryModulesState) {
  const auto r = run("nedc", 0.6, 1, true);
  const auto csv = r.series.to_csv();
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* col : {"time_s", "speed_kmh", "target_speed_kmh", "pedal", "brake", "operating_mode", "engine_state",
                          "transmission_mode", "holding_line", "engine_speed_rpm", "engine_set_point_rpm",
                          "fuel_rate_g_s", "coolant_temp_c", "generator_torque_nm", "traction_motor_torque_nm",
                          "battery_power_w", "battery_power_set_w", "soc", "compensation_torque_nm",
                          "friction_brake_torque_nm", "regen_wheel_torque_nm"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  // The engine warms up over the cycle and each operating mode but electric 1 shows up.
  EXPECT_GT(r.series.rows<hybrid::Sample>().back().coolant_temp_c, r.series.rows<hybrid::Sample>().front().coolant_temp_c + 30.0);
  bool seen[5] = {};
  for (const auto& s : r.series.rows<hybrid::Sample>()) seen[static_cast<int>(s.operating_mode)] = true;
  EXPECT_TRUE(seen[1] && seen[3] && seen[4]);
}

// A run's lookup memory keeps the machines' last point's loss and the last speed's map segment
// (the control unit and the plant ask for the same points): whatever the order of speeds and
// torques asked, the answers are those of a machine that has just been built (nothing kept),
// bit for bit.
TEST(ComponentMaps, KeptLossAndSpeedSegmentGiveTheMapsOwnValues) {
  auto car = hybrid::HybridVehicle::build(spec());
  components::Machine::Lookup gen_lookup, tm_lookup;
  const hybrid::ComponentMaps maps(car->generator, gen_lookup, car->traction_motor, tm_lookup);
  auto fresh_gen = [&](double w, double t) { return components::Machine(car->generator.params()).electric_power_w(w, t); };
  auto fresh_tm = [&](double w, double t) { return components::Machine(car->traction_motor.params()).electric_power_w(w, t); };
  const double speeds[] = {300.0, 300.0, -150.0, 0.0, -0.0, 1200.0, 300.0, 42.5, 42.5, 1e-3};
  for (double w : speeds)
    for (double t = -160.0; t <= 160.0; t += 37.3) {
      ASSERT_EQ(maps.generator_electric_power_w(w, t), fresh_gen(w, t)) << w << " " << t;
      ASSERT_EQ(maps.generator_electric_power_w(w, t), fresh_gen(w, t)) << "asked twice " << w << " " << t;
      ASSERT_EQ(maps.traction_motor_electric_power_w(w, t), fresh_tm(w, t)) << w;
      ASSERT_EQ(maps.traction_motor_loss_w(w, t), components::Machine(car->traction_motor.params()).loss_w(w, t)) << w;
      // Interleaved with another speed on the other machine and on the same one.
      ASSERT_EQ(maps.generator_electric_power_w(-w + 7.0, t), fresh_gen(-w + 7.0, t));
      ASSERT_EQ(maps.generator_electric_power_w(w, -t), fresh_gen(w, -t));
      ASSERT_EQ(car->generator.evaluate(w, t, gen_lookup).loss_w,
                components::Machine(car->generator.params()).evaluate(w, t).loss_w);
    }
}

// A step standing still with the last step's torques is not solved again: standing stays
// exactly at rest with the SOC draining, and a change of input (the brake released facing
// down a gradient, the brake pedal moved) is solved at once: the car rolls down, and the
// audit closes. (Facing up the gradient the hill hold would keep it standing.)
TEST(Simulation, StandingStepsRepeatUntilAnInputChanges) {
  auto car = hybrid::HybridVehicle::build(spec());
  hybrid::Simulation s(*car, {0.6, 20.0, 0.0});
  driver::DriverCommand cmd{0.0, 0.3, 0.0};
  for (int i = 0; i < 300; ++i) s.step(cmd, -0.05, 0.01);
  ASSERT_EQ(s.speed_m_s(), 0.0);
  EXPECT_LT(s.soc(), 0.6);  // the auxiliaries drain the battery while standing
  cmd.brake = 0.29;  // another brake torque, still holding
  for (int i = 0; i < 10; ++i) s.step(cmd, -0.05, 0.01);
  ASSERT_EQ(s.speed_m_s(), 0.0);
  cmd.brake = 0.0;
  for (int i = 0; i < 50; ++i) s.step(cmd, -0.05, 0.01);
  EXPECT_GT(s.speed_m_s(), 0.05);  // 5 % down the hill, within half a second
  const auto a = s.audit();
  EXPECT_LT(std::abs(a.residual_relative()), 1e-6);
  EXPECT_LT(a.potential_change_j, 0.0);  // rolled down
}

// Standing uphill with the brake released and no pedal, the hill hold keeps the car at rest
// (it does not roll back against the driver); it lets go once the drive holds the car.
TEST(Simulation, HillHoldKeepsTheCarStandingUphillUntilTheDriveHoldsIt) {
  auto car = hybrid::HybridVehicle::build(spec());
  hybrid::Simulation s(*car, {0.6, 20.0, 0.0});
  driver::DriverCommand cmd{0.0, 0.3, 0.0};
  for (int i = 0; i < 100; ++i) s.step(cmd, 0.16, 0.01);
  cmd.brake = 0.0;
  for (int i = 0; i < 300; ++i) s.step(cmd, 0.16, 0.01);
  EXPECT_EQ(s.speed_m_s(), 0.0);
  EXPECT_TRUE(s.control_outputs().hill_hold);
  double v_min = 0.0;
  cmd.pedal = 1.0;
  for (int i = 0; i < 500; ++i) {
    s.step(cmd, 0.16, 0.01);
    v_min = std::min(v_min, s.speed_m_s());
  }
  EXPECT_FALSE(s.control_outputs().hill_hold);
  EXPECT_GT(s.speed_m_s(), 15.0 / 3.6);  // moved off up 16 %
  EXPECT_GE(v_min, 0.0);
}

// Standing starts on 12 % and 16 %, start SOC 0.6 and 0.9, as a city cycle asks for them
// (2 s standing with the brake held, then 20 km/h in 10 s): the hill hold keeps the car at rest
// while the take-off mode engages and the engine starts, and the car moves off and reaches
// 15 km/h without rolling back (it used to roll back at full pedal with the engine cranking and
// both machines giving no torque). Up 40 % it cannot: held at rest, and the run is refused.
class TakeoffOnAGrade : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(TakeoffOnAGrade, MovesOffWithoutRollingBack) {
  const auto [grade, soc] = GetParam();
  const auto file = fs::temp_directory_path() /
                    ("hevsim_takeoff_" + std::to_string(static_cast<int>(grade)) + "_" +
                     std::to_string(static_cast<int>(soc * 10)) + ".csv");
  const std::string g = std::to_string(grade);
  std::ofstream(file) << "time_s,speed_kmh,grade_percent\n0,0," << g << "\n2,0," << g << "\n12,20," << g
                      << "\n20,20," << g << "\n";
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.soc_start = soc;
  o.record_interval_s = 0.01;
  const auto r = run_cycle(*car, cycle::load_cycle(file), o);
  // No rollback: at most the rounding of the hold's catch at rest (a car creeping at 1 mm/s when
  // the take-off mode engages is caught at -3e-12 m/s).
  EXPECT_GE(r.summary.min_speed_m_s, -1e-9);
  double t15 = -1.0;
  for (const auto& x : r.series.rows<hybrid::Sample>())
    if (x.speed_kmh >= 15.0) {
      t15 = x.time_s;
      break;
    }
  EXPECT_GT(t15, 2.0);
  EXPECT_LT(t15, 12.0);
  EXPECT_LT(r.summary.takeoff_stall_s, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Grades, TakeoffOnAGrade,
                         ::testing::Combine(::testing::Values(12.0, 16.0), ::testing::Values(0.6, 0.9)));

namespace {

// The powertrain's wheel torque at rest with `pedal` held: on a grade no pedal can climb the
// hill hold keeps the car at rest, and the drive's torque is what the pedal gets there (the mean
// of the last second of 3 s, the pedal pressed at the driver's rate after the brake is let go).
double traction_at_rest_nm(const hybrid::HybridVehicle& car, double pedal) {
  hybrid::Simulation s(car, {0.7, 20.0, 0.0});
  const double grade = 1.2;  // 4 kN m at the wheels of the test mass: more than both machines give
  const double dt = 0.01;
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < 350; ++i) {
    const double t = i * dt;
    const double p = t < 0.5 ? 0.0 : std::min(pedal, 5.0 * (t - 0.5));
    s.step({p, t < 0.5 ? 1.0 : 0.0, 0.0}, grade, dt);
    EXPECT_LT(std::abs(s.speed_m_s()), 0.01) << "pedal " << pedal << " moved the car at " << t << " s";
    if (t >= 2.5) {
      sum += s.sample(0.0).wheel_torque_nm;
      ++n;
    }
  }
  return sum / n;
}

}  // namespace

// More pedal never gives less traction at rest: full pedal, which starts the engine, does not
// hand the take-off to hybrid mode 1 while electric mode 1 with both machines gives more at the
// wheels (with the engine running the generator reacts the engine and adds only that torque's
// share).
TEST(Simulation, TractionAtRestDoesNotFallAsThePedalRises) {
  auto car = hybrid::HybridVehicle::build(spec());
  double last = 0.0;
  for (double pedal : {0.4, 0.6, 0.8, 0.9, 1.0}) {
    const double q = traction_at_rest_nm(*car, pedal);
    EXPECT_GE(q, 0.999 * last) << "pedal " << pedal;
    EXPECT_GT(q, 0.0) << "pedal " << pedal;
    last = q;
  }
  // Full pedal gets more at rest than hybrid mode 1 can give at all.
  EXPECT_GT(last, control::hybrid_wheel_bound_nm(car->plant));
}

// A grade the powertrain cannot leave at any pedal: the car heavier, so that 40 % (the steepest
// a cycle may have) needs 10 % more at rest than full pedal gives there (the most of any pedal,
// TractionAtRestDoesNotFallAsThePedalRises).
TEST(Simulation, ATakeOffUpAGradeThePowertrainCannotClimbIsHeldAndRefused) {
  const double grade = 0.4;
  const auto& b = spec().body;
  const double most_nm = traction_at_rest_nm(*hybrid::HybridVehicle::build(spec()), 1.0);
  const double theta = std::atan(grade);
  const double mass_kg = 1.1 * most_nm /
                         (b.gravity_m_s2 * (std::sin(theta) + b.rolling_resistance_coefficient * std::cos(theta)) *
                          b.wheel_radius_m);
  ASSERT_GT(mass_kg, b.test_mass_kg);
  const fs::path vehicle_toml = kData / "vehicles" / "reference-hev" / "vehicle.toml";
  auto car = hybrid::HybridVehicle::build(vehicle::load_vehicle(
      vehicle_toml, {{vehicle_toml, "body.gross_vehicle_mass_kg", mass_kg, std::nullopt},
                     {vehicle_toml, "body.test_mass_kg", mass_kg, std::nullopt}}));
  const auto file = fs::temp_directory_path() / "hevsim_takeoff_40.csv";
  std::ofstream(file) << "time_s,speed_kmh,grade_percent\n0,0,40\n2,0,40\n12,20,40\n20,20,40\n";
  sim::RunOptions o;
  o.record = false;
  const auto c = cycle::load_cycle(file);
  try {
    run_cycle(*car, c, o);
    ADD_FAILURE() << "a take-off up 40 % was not refused at " << mass_kg << " kg";
  } catch (const io::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("could not take off"), std::string::npos) << e.what();
  }
  o.refuse_failed_takeoff = false;
  const auto held = run_cycle(*car, c, o).summary;
  EXPECT_GE(held.min_speed_m_s, -sim::max_rollback_m_s);
  EXPECT_GT(held.takeoff_stall_s, sim::max_takeoff_stall_s);
  EXPECT_LT(held.distance_m, 0.5);
}

TEST(Simulation, TheStepAllocatesNothing) {
  auto car = hybrid::HybridVehicle::build(spec());
  hybrid::Simulation s(*car, {0.6, 20.0, 0.0});
  driver::DriverCommand cmd{0.5, 0.0, 0.0};
  for (int i = 0; i < 200; ++i) s.step(cmd, 0.0, 0.01);  // warm up: engine start, first shifts
  counting = true;
  for (int i = 0; i < 2000; ++i) {
    cmd.pedal = i < 1000 ? 0.6 : 0.0;
    cmd.brake = i < 1000 ? 0.0 : 0.2;
    s.step(cmd, 0.01, 0.01);
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GT(s.totals().distance_m, 10.0);  // the car did drive
}

namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

std::string pergear_text() { return hevsim::testing::read_text(kData / "vehicles" / "reference-hev" / "pergear.toml"); }

}  // namespace

// The strategy finds its transmission modes by their roles in the data, not by their names:
// the reference transmission with its modes renamed (and listed in another order) gives the
// same NEDC to the last digit.
TEST(ModeRoles, ModesAreFoundByRoleNotByName) {
  std::string text = replaced(replaced(replaced(pergear_text(), "\"mode_1\"", "\"input\""), "\"mode_2\"", "\"compound\""),
                              "\"mode_3\"", "\"locked\"");
  // The lock-up mode first: its table moves ahead of the others.
  const auto lock_at = text.find("[[mode]]\nname = \"locked\"");
  ASSERT_NE(lock_at, std::string::npos);
  const std::string lock_table = text.substr(lock_at);
  text = text.substr(0, lock_at);
  const auto first_mode = text.find("\n[[mode]]\n");
  ASSERT_NE(first_mode, std::string::npos);
  text.insert(first_mode + 1, lock_table + "\n");
  auto renamed = spec();
  renamed.transmission = transmission::parse_description(text, "renamed.toml");
  ASSERT_EQ(renamed.transmission.modes.front().name, "locked");
  const auto nedc = cycle::load_cycle(kData / "cycles" / "nedc.csv");
  sim::RunOptions o;
  o.record = false;
  const auto a = run_cycle(*hybrid::HybridVehicle::build(spec()), nedc, o).summary;
  const auto b = run_cycle(*hybrid::HybridVehicle::build(renamed), nedc, o).summary;
  EXPECT_EQ(a.fuel_g, b.fuel_g);
  EXPECT_EQ(a.soc_end, b.soc_end);
  EXPECT_EQ(a.mode_time_s, b.mode_time_s);
}

// A role given twice, or missing, is refused with the file (and the line of the second role).
TEST(ModeRoles, ARoleTwiceOrMissingIsRefused) {
  const auto twice = replaced(pergear_text(), "role = \"lockup\"", "role = \"input_split\"");
  const auto msg = hevsim::testing::error_of([&] { transmission::parse_description(twice, "twice.toml"); });
  EXPECT_NE(msg.find("twice.toml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("already belongs to mode \"mode_1\""), std::string::npos) << msg;

  auto missing = spec();
  missing.transmission = transmission::parse_description(replaced(pergear_text(), "role = \"lockup\"\n", ""), "missing.toml");
  const auto msg2 = hevsim::testing::error_of([&] { hybrid::HybridVehicle::build(missing); });
  EXPECT_NE(msg2.find("missing.toml"), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("role = \"lockup\""), std::string::npos) << msg2;
}

// Issue 18 item 1, start/stall loops: with the SOC at the electric limit (0.47 against 0.45)
// the city cycle used to fire and stop the engine five times in 5 s (four stalls). The rule: no
// stall (no stop within the minimum run time), so that no two starts are closer than the
// minimum run time and the starts are at most one per minimum run time and off time of the run;
// on the city cycles (one acceleration and one deceleration below the electric speed limits
// per trip) at most one start per trip of the trace (standstill to standstill) plus one.
TEST(StartStop, NoStallAndAtMostOneStartPerTripOnTheCitySuburbanAndAggressiveCycles) {
  const auto& cal = *spec().hybrid_control;
  ASSERT_GT(cal.start.min_run_s, 0.0);
  ASSERT_GT(cal.start.min_off_s, 0.0);
  struct Case {
    const char* cycle;
    double soc;
  };
  for (const Case& c : {Case{"ece15x4", 0.47}, Case{"ece15x4", 0.30}, Case{"udds", 0.47}, Case{"ftp75", 0.60},
                        Case{"ftp75", 0.47}, Case{"wltc3b", 0.47}}) {
    SCOPED_TRACE(std::string(c.cycle) + " from SOC " + std::to_string(c.soc));
    const auto trace = cycle::load_cycle(kData / "cycles" / (std::string(c.cycle) + ".csv"));
    int trips = 0;
    for (std::size_t i = 1; i < trace.speed_m_s.size(); ++i)
      if (trace.speed_m_s[i - 1] <= 0.0 && trace.speed_m_s[i] > 0.0) ++trips;
    const auto d = run(c.cycle, c.soc).summary.drivability;
    EXPECT_EQ(d.stalls.value(), 0);
    EXPECT_LE(d.engine_starts, 1.0 + trace.duration_s() / (cal.start.min_run_s + cal.start.min_off_s));
    if (std::string(c.cycle) != "ftp75" && std::string(c.cycle) != "wltc3b") {
      EXPECT_LE(d.engine_starts, trips + 1);
    }
  }
}

namespace {
// Issue 18 item 5a: accelerate at 1 m/s2 to `kmh` on level road and hold it for `hold_s`.
cycle::DriveCycle hold_at(double kmh, double hold_s) {
  cycle::DriveCycle c;
  c.name = "hold";
  const double t_end = std::ceil(kmh / 3.6) + hold_s;
  for (double t = 0; t <= t_end + 1e-9; t += 1.0) {
    c.time_s.push_back(t);
    c.speed_m_s.push_back(std::min(t * 1.0, kmh / 3.6));
    c.grade.push_back(0.0);
  }
  return c;
}

// Peak-to-peak of engine speed, pedal and acceleration, and the engine speed's largest
// distance from its set point, over the samples in [t0, t1]; with the modes seen there.
struct HoldFigures {
  double engine_pp_rpm = 0, pedal_pp = 0, accel_max_m_s2 = 0, error_max_rpm = 0;
  bool engine_running = true;
  int transmission_mode_min = 9, transmission_mode_max = 0;
};
HoldFigures hold_figures(const sim::RunResult& r, double t0, double t1) {
  HoldFigures f;
  double e_lo = 1e300, e_hi = -1e300, p_lo = 1e300, p_hi = -1e300;
  for (const auto& s : r.series.rows<hybrid::Sample>()) {
    if (s.time_s < t0 - 1e-9 || s.time_s > t1 + 1e-9) continue;
    e_lo = std::min(e_lo, s.engine_speed_rpm);
    e_hi = std::max(e_hi, s.engine_speed_rpm);
    p_lo = std::min(p_lo, s.pedal);
    p_hi = std::max(p_hi, s.pedal);
    f.accel_max_m_s2 = std::max(f.accel_max_m_s2, std::abs(s.acceleration_m_s2));
    f.error_max_rpm = std::max(f.error_max_rpm, std::abs(s.engine_speed_rpm - s.engine_set_point_rpm));
    f.engine_running = f.engine_running && s.engine_state == static_cast<int>(control::EngineState::running);
    f.transmission_mode_min = std::min(f.transmission_mode_min, s.transmission_mode);
    f.transmission_mode_max = std::max(f.transmission_mode_max, s.transmission_mode);
  }
  f.engine_pp_rpm = e_hi - e_lo;
  f.pedal_pp = p_hi - p_lo;
  return f;
}
}  // namespace

// Issue 18 item 5a, limit cycles: a steady speed on level road with the engine running settles
// and stays settled (the issue saw, at a steady 35 km/h in hybrid mode 2, a sustained 2.7 s
// oscillation through the driver: engine 725-1500 rpm, pedal 0-0.46, +-0.5 m/s2). From 20 s
// after reaching the speed (the engine-speed PI, 2.2 rad/s in mode 2, and the driver's speed
// loop have settled many times over), for 60 s:
// - engine speed peak-to-peak below 20 rpm and within 20 rpm of its set point: the set point
//   moves only with the pedal, and a held speed needs a held pedal; 20 rpm is 1/40 of the
//   issue's swing and below a tachometer's resolution;
// - acceleration within +-0.1 m/s2, about the threshold a passenger perceives (and 1/5 of the
//   issue's);
// - the pedal still within 0.02.
// 35 km/h from SOC 0.4: above that SOC the car holds 35 km/h electrically (engine off); 50 km/h
// in mode 2 and 90 km/h in lock-up from SOC 0.6.
TEST(LimitCycle, SteadySpeedOnTheLevelSettlesAt35And50And90) {
  struct Case {
    double kmh, soc;
    int mode;
  };
  for (const Case c : {Case{35.0, 0.4, 2}, Case{50.0, 0.6, 2}, Case{90.0, 0.6, 3}}) {
    SCOPED_TRACE(c.kmh);
    auto car = hybrid::HybridVehicle::build(spec());
    sim::RunOptions o;
    o.soc_start = c.soc;
    o.record = true;
    o.record_interval_s = 0.1;
    const double t_reach = std::ceil(c.kmh / 3.6);
    const auto r = run_cycle(*car, hold_at(c.kmh, 80.0), o);
    const auto f = hold_figures(r, t_reach + 20.0, t_reach + 80.0);
    EXPECT_TRUE(f.engine_running);
    EXPECT_EQ(f.transmission_mode_min, c.mode);
    EXPECT_EQ(f.transmission_mode_max, c.mode);
    EXPECT_LT(f.engine_pp_rpm, 20.0);
    EXPECT_LT(f.error_max_rpm, 20.0);
    EXPECT_LT(f.accel_max_m_s2, 0.1);
    EXPECT_LT(f.pedal_pp, 0.02);
  }
}

// The case itself: the ECE's 35 km/h holds (four in ECE x4, 13 s each, entered from
// 50 km/h with the engine running in mode 2), from 4 s into the hold to 1 s before its end
// (the driver lifts for the deceleration ahead). The bands are wider than the long holds':
// 4 s after the deceleration the engine's set point still moves with the settling pedal. Engine
// speed peak-to-peak below 100 rpm (the issue: 775), pedal within 0.05 (0.46), acceleration
// within +-0.1 m/s2 (+-0.5); the engine follows its set point within 50 rpm.
TEST(LimitCycle, Ece35KmhHoldsDoNotOscillate) {
  for (const double soc : {0.47, 0.6}) {
    SCOPED_TRACE(soc);
    const auto r = run("ece15x4", soc, 1, true);
    for (const double t_hold : {163.0, 358.0, 553.0, 748.0}) {
      SCOPED_TRACE(t_hold);
      const auto f = hold_figures(r, t_hold + 4.0, t_hold + 12.0);
      EXPECT_TRUE(f.engine_running);
      EXPECT_EQ(f.transmission_mode_min, 2);
      EXPECT_EQ(f.transmission_mode_max, 2);
      EXPECT_LT(f.engine_pp_rpm, 100.0);
      EXPECT_LT(f.error_max_rpm, 50.0);
      EXPECT_LT(f.accel_max_m_s2, 0.1);
      EXPECT_LT(f.pedal_pp, 0.05);
    }
  }
}


// Electric drive with both machines (item 6c) holds the engine on the one-way clutch, which takes
// only a backward torque: the wheels' acceleration reacts on the engine coordinate through the
// coupled inertia and turns a free engine forward, so the generator's share must take that back.
// Without it the engine crept forward under the motor alone, the generator's end was then the
// cheaper one, pushed it back, and the share jumped between the ends step by step.
TEST(ElectricDrive, BothMachinesHoldTheEngineAndTheirShareDoesNotJumpStepByStep) {
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.record_interval_s = o.dt_s;
  const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / "nedc.csv"), o);
  int steps = 0, switches = 0;
  double fastest_rpm = 0.0;
  bool last_driving = false, last_share = false;
  for (const auto& x : r.series.rows<hybrid::Sample>()) {
    const bool driving = x.engine_state == 0 && x.brake == 0.0 && x.pedal > 0.0;
    const bool share = x.generator_torque_nm > 1e-9;
    if (driving) {
      ++steps;
      if (last_driving && share != last_share) ++switches;
      fastest_rpm = std::max(fastest_rpm, x.engine_speed_rpm);
    }
    last_driving = driving;
    last_share = share;
  }
  ASSERT_GT(steps, 10000);
  // (Measured: 100 switches in 29 363 steps, 0.010 rpm; before, 2 749 and 0.087 rpm.)
  EXPECT_LT(switches, steps / 100);
  EXPECT_LT(fastest_rpm, 0.03);
}
