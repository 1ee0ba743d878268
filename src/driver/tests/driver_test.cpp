#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "driver/driver.h"
#include "io/error.h"
#include "testing/test_files.h"

using namespace hevsim::driver;

namespace {

DriverParams params() {
  DriverParams p;
  p.look_ahead_s = 0.5;
  p.kp_n_per_m_s = 8000;
  p.ki_n_per_m = 2000;
  p.full_pedal_force_n = 6000;
  p.full_pedal_power_w = 90000;
  p.coast_force_n = -150;
  p.standstill_brake = 0.3;
  p.pedal_rate_per_s = 5.0;
  p.takeoff_feel_speed_m_s = 5.0 / 3.6;
  p.linear_feel_speed_m_s = 15.0 / 3.6;
  return p;
}
DriverVehicleFeel feel() { return {1736.0, 158.4, 0.3828, 18987.0, {}, {}}; }

// A point mass driven by the pedal as the driver imagines it (force = pedal * full force,
// brake = brake * brake force), to check the closed loop.
struct PointMass {
  double v = 0;
  void step(const DriverCommand& c, double dt) {
    const auto f = feel();
    const double full = std::min(6000.0, 90000.0 / std::max(v, 1.0));
    const double force = c.pedal * full - c.brake * f.brake_max_force_n - (v > 0 ? f.road_load_a_n + f.road_load_c_n_s2_m2 * v * v : 0);
    v = std::max(0.0, v + force / f.effective_mass_kg * dt);
  }
};

}  // namespace

TEST(Driver, HoldsTheBrakeAtRestAndReleasesItToMoveOff) {
  Driver d(params(), feel());
  for (int i = 0; i < 100; ++i) {
    const auto c = d.step(0.0, 0.0, 0.0, 0.0, 0.0, 0.01);
    EXPECT_EQ(c.pedal, 0.0);
    if (i > 10) {
      EXPECT_DOUBLE_EQ(c.brake, 0.3);
    }
  }
  DriverCommand c{};
  for (int i = 0; i < 100; ++i) c = d.step(1.0, 2.0, 1.0, 0.0, 0.0, 0.01);
  EXPECT_GT(c.pedal, 0.3);
  EXPECT_EQ(c.brake, 0.0);
}

TEST(Driver, FollowsARampAndAHoldOnAPointMass) {
  Driver d(params(), feel());
  PointMass car;
  double worst = 0;
  const double dt = 0.01;
  auto target = [](double t) { return std::min(t, 15.0) * (25.0 / 15.0); };  // 0 -> 90 km/h in 15 s, hold
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const auto c = d.step(target(t + dt), target(t + 0.5), (target(t + 0.51) - target(t + 0.49)) / 0.02, car.v, 0.0, dt);
    car.step(c, dt);
    if (t > 1.0) worst = std::max(worst, std::abs(car.v - target(t + dt)));
  }
  // Within the cycle tolerance band (2 km/h) once under way; the corner at the end of the
  // ramp is the worst point (about 1 km/h).
  EXPECT_LT(worst * 3.6, 2.0);
  EXPECT_NEAR(car.v, 25.0, 0.05);  // settled on the hold
}

TEST(Driver, PedalsMoveAtAFiniteRate) {
  Driver d(params(), feel());
  const auto c = d.step(30.0, 30.0, 3.0, 0.0, 0.0, 0.01);
  EXPECT_NEAR(c.pedal, 0.05, 1e-12);  // 5 per second for 0.01 s
}

TEST(Driver, OverrideGivesTheManoeuvresPedal) {
  Driver d(params(), feel());
  d.override_pedal(1.0);
  DriverCommand c{};
  for (int i = 0; i < 50; ++i) c = d.step(0.0, 0.0, 0.0, 10.0, 0.0, 0.01);
  EXPECT_DOUBLE_EQ(c.pedal, 1.0);
  EXPECT_EQ(c.brake, 0.0);
}

TEST(Driver, BadDriverFileIsRefusedWithTheKey) {
  const auto p = hevsim::testing::write("driver.toml",
                                        "look_ahead_s = 0.5\nkp_n_per_m_s = -1\nki_n_per_m = 1\nfull_pedal_force_n = 1\n"
                                        "full_pedal_power_kw = 1\ncoast_force_n = -1\nstandstill_brake = 0.3\npedal_rate_per_s = 5\n"
                                        "takeoff_feel_speed_kmh = 5\nlinear_feel_speed_kmh = 15\n");
  const auto msg = hevsim::testing::error_of([&] { load_driver(p); });
  EXPECT_NE(msg.find("driver.toml:2: kp_n_per_m_s: expected a number in [0, 1e+06], found the integer -1"), std::string::npos) << msg;
}

// The take-off feel must hand over to the linear one at a higher speed: the file's line of the
// later key is named.
TEST(Driver, ALinearFeelSpeedNotAboveTheTakeoffFeelsIsRefusedWithItsLine) {
  const auto p = hevsim::testing::write("driver.toml",
                                        "look_ahead_s = 0.5\nkp_n_per_m_s = 1\nki_n_per_m = 1\nfull_pedal_force_n = 1\n"
                                        "full_pedal_power_kw = 1\ncoast_force_n = -1\nstandstill_brake = 0.3\npedal_rate_per_s = 5\n"
                                        "takeoff_feel_speed_kmh = 15\nlinear_feel_speed_kmh = 15\n");
  const auto msg = hevsim::testing::error_of([&] { load_driver(p); });
  EXPECT_NE(msg.find("driver.toml:10: linear_feel_speed_kmh: must be above takeoff_feel_speed_kmh"), std::string::npos) << msg;
}

// A car with a progressive pedal (a quarter of its take-off traction at half pedal): the driver
// presses, at rest, the pedal whose take-off traction is the force the trace asks for, and at
// speed the progression scaled to the power. A linear feel would press 0.33 for the 1 963 N
// below (6 000 N at full pedal); this car gives that force at about 0.63.
TEST(Driver, PressesThePedalWhoseTakeoffTractionIsTheForceWanted) {
  DriverVehicleFeel f = feel();
  set_progression(f, {0.0, 0.5, 1.0}, {0.0, 1250.0, 5000.0});
  Driver d(params(), f);
  EXPECT_DOUBLE_EQ(d.takeoff_full_force_n(), 5000.0);
  EXPECT_DOUBLE_EQ(d.pedal_for_takeoff_force(625.0), 0.25);
  EXPECT_DOUBLE_EQ(d.pedal_for_takeoff_force(3125.0), 0.75);
  EXPECT_DOUBLE_EQ(d.pedal_for_takeoff_force(6000.0), 1.0);
  // At rest, the trace taking off at 1.04 m/s2 half a look-ahead from now: feed-forward only.
  const double force = 1736.0 * 1.04 + 158.4 + 0.3828 * 0.3 * 0.3;
  DriverCommand c{};
  for (int i = 0; i < 100; ++i) c = d.step(0.0, 0.3, 1.04, 0.0, 0.0, 0.01);
  EXPECT_NEAR(c.pedal, 0.5 + 0.5 * (force - 1250.0) / 3750.0, 1e-9);
  // At 30 m/s, past the take-off, the linear feel: the full force is the power's, 3 000 N, and
  // 1 000 N is a third of the pedal (the progression would press 0.56).
  Driver at_speed(params(), f);
  DriverCommand s{};
  for (int i = 0; i < 100; ++i) s = at_speed.step(30.0, 30.0, (1000.0 - 158.4 - 0.3828 * 900.0) / 1736.0, 30.0, 0.0, 0.01);
  EXPECT_NEAR(s.pedal, 1000.0 / 3000.0, 1e-9);
  // At 10 km/h, half way from the take-off feel (5 km/h) to the linear one (15 km/h): the mean
  // of the two pedals for 1 000 N (full force 6 000 N linear, 5 000 N progressive).
  const double v = 10.0 / 3.6;
  Driver blended(params(), f);
  DriverCommand b{};
  for (int i = 0; i < 100; ++i) b = blended.step(v, v, (1000.0 - 158.4 - 0.3828 * v * v) / 1736.0, v, 0.0, 0.01);
  EXPECT_NEAR(b.pedal, 0.5 * (1000.0 / 6000.0) + 0.5 * (0.5 * 1000.0 / 1250.0), 1e-9);
}

// A force the car gives at two pedals (a dip in its table) is pressed for at the first.
TEST(Driver, AProgressionIsFeltAsItsRunningMaximumAndABadOneIsRefused) {
  DriverVehicleFeel f = feel();
  set_progression(f, {0.0, 0.5, 0.8, 1.0}, {0.0, 2000.0, 1500.0, 4000.0});
  EXPECT_EQ(f.progression_force_n, (std::vector<double>{0.0, 2000.0, 2000.0, 4000.0}));
  Driver d(params(), f);
  EXPECT_DOUBLE_EQ(d.pedal_for_takeoff_force(2000.0), 0.5);
  EXPECT_DOUBLE_EQ(d.pedal_for_takeoff_force(3000.0), 0.9);
  DriverVehicleFeel short_axis = feel();
  set_progression(short_axis, {0.0, 0.5}, {0.0, 2000.0});
  EXPECT_THROW(Driver(params(), short_axis), std::invalid_argument);
  DriverVehicleFeel no_force = feel();
  set_progression(no_force, {0.0, 1.0}, {0.0, 0.0});
  EXPECT_THROW(Driver(params(), no_force), std::invalid_argument);
}

// The progression is the car's electric take-off: with its engine running the car takes off
// in its hybrid mode (a traction near standstill the progression does not describe) and the
// driver presses the linear feel's pedal, force / full_pedal_force_n.
TEST(Driver, ATakeoffWithTheEngineRunningIsFeltAsLinear) {
  DriverVehicleFeel f = feel();
  set_progression(f, {0.0, 0.5, 1.0}, {0.0, 1250.0, 5000.0});
  f.takeoff_effective_mass_kg = 1824.0;
  Driver d(params(), f);
  d.hear_engine(true);
  const double force = 1736.0 * 1.04 + 158.4 + 0.3828 * 0.3 * 0.3;
  DriverCommand c{};
  for (int i = 0; i < 100; ++i) c = d.step(0.0, 0.3, 1.04, 0.0, 0.0, 0.01);
  EXPECT_NEAR(c.pedal, force / 6000.0, 1e-9);
  // The engine stopped: the electric take-off's feel again (with its inertia).
  d.hear_engine(false);
  for (int i = 0; i < 100; ++i) c = d.step(0.0, 0.3, 1.04, 0.0, 0.0, 0.01);
  const double electric = 1824.0 * 1.04 + 158.4 + 0.3828 * 0.3 * 0.3;
  EXPECT_NEAR(c.pedal, 0.5 + 0.5 * (electric - 1250.0) / 3750.0, 1e-9);
}
