// The take-off's electric mode (thesis 4.4.2): chosen at rest on the driver's take-off demand,
// mode 1 above [electric_propulsion] mode_1_pedal_min, mode 2 below, and kept until hybrid
// propulsion. The driver model presses for the force the trace asks through the car's pedal
// progression (driver.h), so the pedal the supervisor reads when the car leaves rest is the
// one it holds through the take-off, not a pedal its feedback has still to raise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "cycle/drive_cycle.h"
#include "hybrid/simulation.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;

namespace {

const fs::path kData = HEVSIM_TEST_DATA_DIR;
constexpr int kElectric1 = 0, kElectric2 = 1;
constexpr double kRestKmh = 0.36;  // the control unit's standstill (0.1 m/s)

const hybrid::HybridVehicle& car() {
  static const auto c = hybrid::HybridVehicle::build(vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml"));
  return *c;
}

std::vector<hybrid::Sample> run(const cycle::DriveCycle& trace) {
  sim::RunOptions o;
  o.soc_start = 0.6;
  o.record = true;
  o.record_interval_s = o.dt_s;
  const auto r = run_cycle(car(), trace, o);
  const auto span = r.series.rows<hybrid::Sample>();
  return std::vector<hybrid::Sample>(span.begin(), span.end());
}

struct Takeoff {
  double t_s = 0;
  double choice_pedal = 0;   // the pedal the driver has put down at rest: its highest before the car leaves rest
  double settled_pedal = 0;  // the mean pedal while the car runs from 2 to 10 km/h electrically
  int mode = -1;             // the operating mode of the step that leaves rest
  bool kept = true;          // the electric mode held until the engine ran
};

std::vector<Takeoff> takeoffs(const std::vector<hybrid::Sample>& rows) {
  std::vector<Takeoff> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (!(rows[i - 1].speed_kmh < kRestKmh && rows[i].speed_kmh >= kRestKmh && rows[i].pedal > 0)) continue;
    Takeoff k;
    k.t_s = rows[i].time_s;
    // Step i began at rest (the supervisor read its pedal there), and so did the pressed ones before.
    k.choice_pedal = rows[i].pedal;
    for (std::size_t j = i - 1; j > 0 && rows[j].pedal > 0; --j) k.choice_pedal = std::max(k.choice_pedal, rows[j].pedal);
    k.mode = rows[i].operating_mode;
    double sum = 0;
    int n = 0;
    for (std::size_t j = i; j < rows.size() && rows[j].speed_kmh < 10.0 && rows[j].speed_kmh >= kRestKmh; ++j) {
      const bool electric = rows[j].operating_mode == kElectric1 || rows[j].operating_mode == kElectric2;
      if (!electric) break;
      if (rows[j].operating_mode != k.mode) k.kept = false;
      if (rows[j].speed_kmh >= 2.0) sum += rows[j].pedal, ++n;
    }
    k.settled_pedal = n > 0 ? sum / n : std::nan("");
    out.push_back(k);
  }
  return out;
}

// The band the choice's pedal keeps about the settled one: the driver presses half a second
// ahead of the trace, so the car creeps off before the trace does and the feedback takes back
// a little of the feed-forward at the choice; and the settled pedal makes up for the battery's
// assist falling with the SOC over the cycle (the feel is the start SOC's). A few hundredths.
constexpr double kBand = 0.04;

}  // namespace

// The ECE's 1.04 m/s2 take-offs settle above the threshold by more than half the band: electric
// mode 1. Its 0.83 m/s2 take-offs (and the EUDC's) ask for the threshold's pedal itself (settled
// within half the band of it): the mode is the one their pedal at the choice calls for.
TEST(TakeoffChoice, EveryNedcTakeoffRunsInTheElectricModeItsSettledPedalCallsFor) {
  const double threshold = car().calibration.electric.mode_1_pedal_min;
  const auto list = takeoffs(run(cycle::load_cycle(kData / "cycles" / "nedc.csv")));
  ASSERT_EQ(list.size(), 13u);  // 12 ECE take-offs and the EUDC's
  int mode_1 = 0;
  for (const auto& k : list) {
    SCOPED_TRACE(k.t_s);
    std::printf("take-off at %7.2f s: pedal at the choice %.3f, settled %.3f, %s\n", k.t_s, k.choice_pedal,
                k.settled_pedal, k.mode == kElectric1 ? "electric mode 1" : "electric mode 2");
    ASSERT_FALSE(std::isnan(k.settled_pedal));
    EXPECT_NEAR(k.choice_pedal, k.settled_pedal, kBand);
    EXPECT_EQ(k.mode, k.choice_pedal > threshold ? kElectric1 : kElectric2);
    if (std::abs(k.settled_pedal - threshold) > 0.5 * kBand) {
      EXPECT_EQ(k.mode, k.settled_pedal > threshold ? kElectric1 : kElectric2);
    }
    EXPECT_TRUE(k.kept);
    mode_1 += k.mode == kElectric1;
  }
  EXPECT_GE(mode_1, 4);  // the four 1.04 m/s2 take-offs
}

// A gentle take-off (0.4 m/s2 to 10 km/h) asks for less than the threshold's pedal: mode 2.
TEST(TakeoffChoice, ALowDemandTakeoffStillChoosesElectricMode2) {
  cycle::DriveCycle trace;
  trace.name = "gentle take-off";
  const double a = 0.4, v_end = 10.0 / 3.6, t0 = 5.0, t1 = t0 + v_end / a;
  for (double t = 0.0; t <= 30.0 + 1e-9; t += 0.5)
    trace.time_s.push_back(t), trace.speed_m_s.push_back(t < t0 ? 0.0 : t < t1 ? a * (t - t0) : v_end);
  const auto list = takeoffs(run(trace));
  ASSERT_EQ(list.size(), 1u);
  const auto& k = list.front();
  std::printf("gentle take-off: pedal at the choice %.3f, settled %.3f\n", k.choice_pedal, k.settled_pedal);
  EXPECT_LT(k.settled_pedal, car().calibration.electric.mode_1_pedal_min);
  EXPECT_NEAR(k.choice_pedal, k.settled_pedal, kBand);
  EXPECT_EQ(k.mode, kElectric2);
  EXPECT_TRUE(k.kept);
}
