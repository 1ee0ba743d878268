// The drivability meter (sim/drivability.h) on made-up step readings: what counts as a start, a
// stop and a stall, a traction reversal under pedal, the jerk's RMS and percentile, and the
// figures a car without them leaves null.
#include "sim/drivability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using namespace hevsim;

constexpr double h = 0.01;

sim::DrivabilityScope hybrid_scope() { return {true, true, true, true, 5.0}; }

sim::DrivabilityReading cruising(double traction_n, double pedal = 0.3) {
  sim::DrivabilityReading r;
  r.speed_m_s = 10.0;
  r.traction_force_n = traction_n;
  r.pedal = pedal;
  return r;
}

TEST(Drivability, StopWithinTheMinimumRunTimeIsAStallALaterOneIsNot) {
  sim::DrivabilityMeter m(hybrid_scope());
  auto run = [&](bool on, double seconds) {
    auto r = cruising(500.0);
    r.engine_running = on;
    for (int k = 0; k < static_cast<int>(seconds / h + 0.5); ++k) m.observe(r, h);
  };
  run(false, 1.0);
  run(true, 2.0);   // a stop after 2 s: a stall
  run(false, 1.0);
  run(true, 6.0);   // after 6 s: a stop, no stall
  run(false, 1.0);
  const auto f = m.figures();
  EXPECT_EQ(f.engine_starts, 2);
  EXPECT_EQ(f.engine_stops.value(), 2);
  EXPECT_EQ(f.stalls.value(), 1);
}

TEST(Drivability, TractionReversalCountsOnlyUnderPedalWithTheBrakeReleased) {
  sim::DrivabilityMeter m(hybrid_scope());
  for (double f : {800.0, 500.0, 50.0, -50.0, 300.0}) m.observe(cruising(f), h);  // within the band: none
  EXPECT_EQ(m.figures().traction_reversals, 0);
  m.observe(cruising(-900.0), h);  // + -> -: one
  m.observe(cruising(1200.0), h);  // - -> +: two
  EXPECT_EQ(m.figures().traction_reversals, 2);
  m.observe(cruising(-900.0, 0.0), h);  // pedal released: the driver asked for it
  m.observe(cruising(900.0), h);        // pressed again: a new interval, no reversal
  auto braked = cruising(-900.0);
  braked.brake = 0.2;
  m.observe(braked, h);
  m.observe(cruising(900.0), h);
  EXPECT_EQ(m.figures().traction_reversals, 2);
}

TEST(Drivability, JerkRmsAndPercentileOfAnAccelerationRamp) {
  sim::DrivabilityMeter m(hybrid_scope());
  // 2 m/s3 for 10 s, then 1 % of the moving time at 20 m/s3.
  auto r = cruising(500.0);
  for (int k = 0; k < 1000; ++k) {
    r.acceleration_m_s2 = 2.0 * k * h;
    m.observe(r, h);
  }
  for (int k = 0; k < 10; ++k) {
    r.acceleration_m_s2 += 20.0 * h;
    m.observe(r, h);
  }
  const auto f = m.figures();
  // 999 steps of 2, 10 of 20 (the first step has no jerk).
  EXPECT_NEAR(f.jerk_rms_m_s3, std::sqrt((999 * 4.0 + 10 * 400.0) / 1009.0), 1e-9);
  EXPECT_NEAR(f.jerk_p99_m_s3, 2.0, sim::jerk_bin_m_s3 + 1e-9);
  EXPECT_NEAR(f.jerk_max_m_s3, 20.0, 1e-9);
  // Standing still counts no jerk.
  sim::DrivabilityMeter still(hybrid_scope());
  auto s = r;
  s.speed_m_s = 0.0;
  for (int k = 0; k < 100; ++k) {
    s.acceleration_m_s2 = k % 2 == 0 ? 0.0 : 1.0;
    still.observe(s, h);
  }
  EXPECT_EQ(still.figures().jerk_max_m_s3, 0.0);
}

TEST(Drivability, SpeedErrorLockupAndBatteryBand) {
  sim::DrivabilityMeter m(hybrid_scope());
  auto r = cruising(500.0);
  r.engine_running = true;
  r.speed_loop = true;
  r.engine_set_rad_s = 100.0;
  r.engine_rad_s = 110.0;
  r.power_loop = true;
  r.battery_set_w = -2000.0;
  r.battery_w = -2000.0 - 1.5 * sim::battery_band_w;
  for (int k = 0; k < 100; ++k) m.observe(r, h);
  r.lockup = true;
  r.speed_loop = false;  // no speed loop in lock-up
  r.battery_w = r.battery_set_w;
  for (int k = 0; k < 100; ++k) m.observe(r, h);
  const auto f = m.figures();
  EXPECT_NEAR(f.engine_speed_error_rms_rpm.value(), 10.0 * 60.0 / (2.0 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(f.engine_speed_error_max_rpm.value(), 10.0 * 60.0 / (2.0 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(f.battery_outside_band_s.value(), 1.0, 1e-9);
  EXPECT_EQ(f.lockup_engagements.value(), 1);
}

TEST(Drivability, ACarWithoutStopsLockupOrLoopsReportsThemNull) {
  sim::DrivabilityMeter m(sim::DrivabilityScope{});
  auto r = cruising(500.0);
  r.engine_running = true;
  for (int k = 0; k < 10; ++k) m.observe(r, h);
  const auto j = m.figures().to_json();
  EXPECT_EQ(j["engine_starts"], 0);
  EXPECT_EQ(j["traction_reversals_under_pedal"], 0);
  for (const char* k : {"engine_stops", "stalls", "lockup_engagements", "engine_speed_error_rms_rpm",
                        "engine_speed_error_max_rpm", "battery_outside_set_point_s"})
    EXPECT_TRUE(j[k].is_null()) << k;
}

}  // namespace
