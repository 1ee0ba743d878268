// Engine loader: the optional torque_scale and max_power_kw keys (conventional comparison car).
#include <gtest/gtest.h>

#include "components/load.h"
#include "numerics/units.h"
#include "shipped.h"

namespace {

using namespace hevsim;
using hevsim::testing::edited_component;

components::EngineParams scaled(const std::string& keys) {
  return components::load_engine(edited_component("engine.toml", {{"idle_speed_rpm = 800.0", keys + "\nidle_speed_rpm = 800.0"}}));
}

TEST(EngineScale, AbsentKeysLeaveTheEngineUnchanged) {
  const auto a = components::load_engine(edited_component("engine.toml"));
  const auto b = scaled("torque_scale = 1.0");
  EXPECT_EQ(a.peak_torque_nm, b.peak_torque_nm);
  EXPECT_EQ(a.max_power_w, b.max_power_w);
  EXPECT_EQ(a.fuel_rate_hot_g_s(units::rpm(2000), 150.0), b.fuel_rate_hot_g_s(units::rpm(2000), 150.0));
}

TEST(EngineScale, TorqueScaleScalesCurvesAndFuelAtTheSameBsfc) {
  const auto a = components::load_engine(edited_component("engine.toml"));
  const double s = 1.125;  // exact in binary and in the file
  const auto b = scaled("torque_scale = 1.125");
  EXPECT_NEAR(b.peak_torque_nm, s * a.peak_torque_nm, 1e-9);
  EXPECT_NEAR(b.max_power_w, s * a.max_power_w, 1e-6);
  for (double rpm : {1000.0, 2000.0, 3500.0}) {
    const double w = units::rpm(rpm);
    EXPECT_NEAR(b.motoring_torque_nm(w), s * a.motoring_torque_nm(w), 1e-9);
    EXPECT_NEAR(b.fuel_rate_hot_g_s(w, s * 120.0), s * a.fuel_rate_hot_g_s(w, 120.0), 1e-9);
  }
}

TEST(EngineScale, SpeedScaleStretchesTheSpeedAxesAtTheSameFuelPerRevolution) {
  const auto a = components::load_engine(edited_component("engine.toml"));
  const double k = 1.125;
  // The governor's end is data of the scaled engine: keep it beyond the stretched map.
  const auto b = components::load_engine(edited_component(
      "engine.toml", {{"idle_speed_rpm = 800.0", "speed_scale = 1.125\nidle_speed_rpm = 800.0"},
                      {"max_speed_rpm = 4500.0", "max_speed_rpm = 5062.5"}}));
  EXPECT_NEAR(b.max_power_speed_rad_s, k * a.max_power_speed_rad_s, 1e-6);
  EXPECT_NEAR(b.max_power_w, k * a.max_power_w, 1e-3 * a.max_power_w);
  EXPECT_NEAR(b.peak_torque_nm, a.peak_torque_nm, 1e-9);
  for (double rpm : {1500.0, 2000.0, 3500.0}) {
    const double w = units::rpm(rpm);
    EXPECT_NEAR(b.max_torque_nm(k * w), a.max_torque_nm(w), 1e-9) << rpm;
    EXPECT_NEAR(b.fuel_rate_hot_g_s(k * w, 120.0), k * a.fuel_rate_hot_g_s(w, 120.0), 1e-9) << rpm;
  }
  EXPECT_NE(hevsim::testing::error_of([] { scaled("speed_scale = -2.0"); }).find("speed_scale"), std::string::npos);
}

TEST(EngineScale, MaxPowerCapsTheFullLoadCurve) {
  const auto b = scaled("max_power_kw = 80.0");
  EXPECT_LE(b.max_power_w, 80e3 * 1.0001);  // linear between nodes every 25 rpm: within 0.01 %
  EXPECT_GT(b.max_power_w, 79e3);
  EXPECT_NEAR(b.peak_torque_nm, 307.9, 0.1);  // at 2000 rpm the cap (382 Nm) does not bind
  EXPECT_NE(hevsim::testing::error_of([] { scaled("max_power_kw = -1.0"); }).find("max_power_kw"), std::string::npos);
  EXPECT_NE(hevsim::testing::error_of([] { scaled("torque_scale = 0.0"); }).find("torque_scale"), std::string::npos);
}

// full_load_curve: the engine's own curve, taken as written (no torque_scale, no extension).
TEST(EngineScale, FullLoadCurveIsTakenAsWrittenAndChecked) {
  using hevsim::testing::error_of;
  using hevsim::testing::write;
  const auto curve = write("full_load.csv", "speed_rpm,max_torque_Nm\n800,150\n2000,320\n4000,250\n");
  auto with = [&](const std::string& file) {
    return components::load_engine(edited_component(
        "engine.toml", {{"full_load_valid_from_rpm = 1500.0", "full_load_curve = \"" + file + "\"\ntorque_scale = 1.125"}}));
  };
  const auto e = with(curve.string());
  EXPECT_NEAR(e.max_torque_nm(units::rpm(2000.0)), 320.0, 1e-12);  // not scaled
  EXPECT_NEAR(e.max_torque_nm(units::rpm(1400.0)), 235.0, 1e-12);  // linear between the points
  EXPECT_NEAR(e.max_torque_nm(units::rpm(4250.0)), 125.0, 1e-12);  // governor: to 0 at 4500 rpm
  EXPECT_NEAR(e.peak_torque_nm, 320.0, 1e-12);
  const auto late = write("late.csv", "speed_rpm,max_torque_Nm\n1000,150\n2000,320\n");
  const auto msg = error_of([&] { with(late.string()); });
  EXPECT_NE(msg.find("late.csv:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("idle_speed_rpm"), std::string::npos) << msg;
  const auto falling = write("falling.csv", "speed_rpm,max_torque_Nm\n800,150\n700,320\n");
  EXPECT_NE(error_of([&] { with(falling.string()); }).find("falling.csv:3"), std::string::npos);
  // The torque_curves' validity key belongs to that curve: beside full_load_curve it is an error.
  const auto both = error_of([&] {
    components::load_engine(edited_component(
        "engine.toml", {{"full_load_valid_from_rpm = 1500.0",
                         "full_load_valid_from_rpm = 1500.0\nfull_load_curve = \"" + curve.string() + "\""}}));
  });
  EXPECT_NE(both.find("full_load_valid_from_rpm"), std::string::npos) << both;
}

}  // namespace
