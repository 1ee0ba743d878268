// Engine start and stop transients of the reference hybrid on the NEDC: the traction the
// driver feels while the generator cranks the engine up or lets it down, the engine's speed
// after firing, and regenerative braking while the engine is being stopped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cycle/drive_cycle.h"
#include "hybrid/simulation.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;

namespace {

const fs::path kData = HEVSIM_TEST_DATA_DIR;

constexpr int kOff = 0, kCranking = 1, kRunning = 2, kStopping = 3;

const vehicle::VehicleSpec& spec() {
  static const auto s = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}

// Every step recorded.
const std::vector<hybrid::Sample>& nedc_rows() {
  static const std::vector<hybrid::Sample> rows = [] {
    auto car = hybrid::HybridVehicle::build(spec());
    sim::RunOptions o;
    o.soc_start = 0.6;
    o.record = true;
    o.record_interval_s = o.dt_s;
    const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / "nedc.csv"), o);
    const auto span = r.series.rows<hybrid::Sample>();
    return std::vector<hybrid::Sample>(span.begin(), span.end());
  }();
  return rows;
}

// A transient: the rows [begin, end) in one engine state, entered from another.
struct Transient {
  std::size_t begin = 0, end = 0;
};
std::vector<Transient> transients(const std::vector<hybrid::Sample>& rows, int state) {
  std::vector<Transient> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].engine_state != state || rows[i - 1].engine_state == state) continue;
    std::size_t j = i;
    while (j < rows.size() && rows[j].engine_state == state) ++j;
    out.push_back({i, j});
  }
  return out;
}

bool driving(const hybrid::Sample& s) { return s.pedal > 0.0 && s.brake <= 0.0; }

}  // namespace

// While the generator spins the engine up through the planetary set, the reaction of the
// engine's inertia would reach the wheels; the traction motor compensates it, so that the
// traction is what electric drive alone gives for the pedal. The pedal moves little in a
// crank of a few tenths of a second (the NEDC's ramps are steady): within 10 % of the traction
// just before the crank (and 150 N of it at small traction, about 0.1 m/s2 on the reference
// car), where without compensation it doubles. The firing does not turn the traction negative
// under the pedal, and the engine, handed to the hybrid speed loop, does not overshoot its set
// point by more than 150 rpm (the loop's settling, not a run-up on the crank's momentum).
TEST(Transients, CrankingKeepsTheTractionOfElectricDriveAndFiringDoesNotReverseIt) {
  const auto& rows = nedc_rows();
  const auto cranks = transients(rows, kCranking);
  ASSERT_GE(cranks.size(), 3u);
  const double dt = rows[1].time_s - rows[0].time_s;
  for (const auto& c : cranks) {
    SCOPED_TRACE("crank at " + std::to_string(rows[c.begin].time_s) + " s");
    const double before = rows[c.begin - 1].traction_force_n;
    const double band = std::max(0.10 * std::abs(before), 150.0);
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = c.begin; i < c.end; ++i) {
      lo = std::min(lo, rows[i].traction_force_n);
      hi = std::max(hi, rows[i].traction_force_n);
    }
    std::printf("crank %.2f s .. %.2f s: traction before %.0f N, during %.0f ... %.0f N\n", rows[c.begin].time_s,
                rows[c.end - 1].time_s, before, lo, hi);
    EXPECT_GE(lo, before - band);
    EXPECT_LE(hi, before + band);
    if (c.end >= rows.size() || rows[c.end].engine_state != kRunning) continue;
    // From the crank's start to 2 s after firing.
    const std::size_t after = std::min(rows.size(), c.end + static_cast<std::size_t>(std::lround(2.0 / dt)));
    double worst = 1e300;
    for (std::size_t i = c.begin; i < after; ++i)
      if (driving(rows[i])) worst = std::min(worst, rows[i].traction_force_n);
    double overshoot = -1e300;
    for (std::size_t i = c.end; i < after && rows[i].engine_state == kRunning; ++i)
      overshoot = std::max(overshoot, rows[i].engine_speed_rpm - rows[i].engine_set_point_rpm);
    std::printf("  fired %.2f s: least traction under the pedal %.0f N, overshoot %.0f rpm\n", rows[c.end].time_s, worst,
                overshoot);
    EXPECT_GE(worst, 0.0);
    EXPECT_LE(overshoot, 150.0);
  }
}

// Letting the engine down to rest: the generator brakes it and the traction motor holds the
// traction the car had before the stop (the same band as the crank). The traction felt is the
// drive's less what the driver's brake asks of the machines: the traction plus the
// regenerative braking torque at the wheels (the brake pedal's own share is not the engine's).
TEST(Transients, StoppingKeepsTheTraction) {
  const auto& rows = nedc_rows();
  const double r = spec().body.wheel_radius_m;
  auto felt = [r](const hybrid::Sample& x) { return x.traction_force_n + x.regen_wheel_torque_nm / r; };
  const auto stops = transients(rows, kStopping);
  ASSERT_GE(stops.size(), 3u);
  for (const auto& s : stops) {
    SCOPED_TRACE("stop at " + std::to_string(rows[s.begin].time_s) + " s");
    const double before = felt(rows[s.begin - 1]);
    const double band = std::max(0.10 * std::abs(before), 150.0);
    double lo = 1e300, hi = -1e300, t_lo = 1e300, t_hi = -1e300;
    for (std::size_t i = s.begin; i < s.end; ++i) {
      lo = std::min(lo, felt(rows[i]));
      hi = std::max(hi, felt(rows[i]));
      t_lo = std::min(t_lo, rows[i].traction_force_n);
      t_hi = std::max(t_hi, rows[i].traction_force_n);
    }
    std::printf("stop %.2f s .. %.2f s: felt traction before %.0f N, during %.0f ... %.0f N (traction %.0f ... %.0f N)\n",
                rows[s.begin].time_s, rows[s.end - 1].time_s, before, lo, hi, t_lo, t_hi);
    EXPECT_GE(lo, before - band);
    EXPECT_LE(hi, before + band);
    // The stop ends with the engine at rest, caught by the one-way clutch.
    if (s.end < rows.size()) {
      EXPECT_TRUE(rows[s.end].engine_state == kOff || rows[s.end].engine_state == kCranking);
    }
  }
}

// Braking while the engine is let down: the machines brake the wheels regeneratively (within
// the regenerative line) as with the engine at rest, and the battery charges with at least
// half the energy the regenerative torque takes from the wheels (the machines' and the
// battery's losses are well below half of it).
TEST(Transients, BrakingWhileTheEngineStopsRecoversEnergy) {
  const auto& rows = nedc_rows();
  const double dt = rows[1].time_s - rows[0].time_s;
  const double r = spec().body.wheel_radius_m;
  double battery_j = 0.0, regen_j = 0.0, regen_s = 0.0, braking_s = 0.0;
  for (const auto& s : transients(rows, kStopping))
    for (std::size_t i = s.begin; i < s.end; ++i) {
      if (rows[i].brake <= 0.0 || rows[i].speed_kmh < 5.0) continue;
      braking_s += dt;
      battery_j += rows[i].battery_power_w * dt;
      regen_j += rows[i].regen_wheel_torque_nm * rows[i].speed_kmh / 3.6 / r * dt;
      if (rows[i].regen_wheel_torque_nm > 0.0) regen_s += dt;
    }
  std::printf("braking while stopping: %.2f s, regenerative %.2f s, %.1f kJ from the wheels, battery %.1f kJ\n",
              braking_s, regen_s, regen_j / 1e3, battery_j / 1e3);
  ASSERT_GT(braking_s, 1.0);
  EXPECT_GT(regen_s, 0.9 * braking_s);
  EXPECT_LT(battery_j, -0.5 * regen_j);  // charged
}

// The US06's full-pedal take-offs: the fired engine, run up by the speed loop's proportional
// action with the traction motor holding the traction, is not dragged back below its firing
// speed (a stall: a stop within the minimum run time).
TEST(Transients, NoStallOnTheUs06) {
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.soc_start = 0.6;
  o.record = false;
  const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / "us06.csv"), o);
  EXPECT_EQ(r.summary.drivability.stalls.value(), 0);
  EXPECT_GE(r.summary.drivability.engine_starts, 1);
}
