#include <gtest/gtest.h>

#include <cmath>

#include "components/load.h"
#include "components/machine.h"
#include "numerics/units.h"
#include "shipped.h"

using namespace hevsim;
namespace ht = hevsim::testing;
using components::Machine;
using ht::edited_component;
using ht::error_of;

namespace {
Machine generator() { return Machine(components::load_machine(ht::data_path("vehicles/reference-hev/generator.toml"))); }
constexpr double rpm = units::rpm_to_rad_s;
constexpr double k_w = 12000.0 / 8500.0;
constexpr double k_t = 150.0 / 274.4;
}  // namespace

TEST(Machine, LossAtANodeIsTheScaledMapValue) {
  const Machine m = generator();
  // MC_PM49_elec_input_power_W.csv row 3000 rpm, column 98 Nm: 33359.6 W.
  const double map_loss = 33359.6 - 3000 * rpm * 98.0;
  const double w = 3000 * rpm * k_w, t = 98.0 * k_t;
  EXPECT_NEAR(m.loss_w(w, t), map_loss * k_w * k_t, 1e-6);
  EXPECT_NEAR(m.electric_power_w(w, t), w * t + map_loss * k_w * k_t, 1e-6);
  const auto out = m.evaluate(w, t);
  EXPECT_NEAR(out.mechanical_power_w, w * t, 1e-9);
  EXPECT_NEAR(out.electric_power_w, out.mechanical_power_w + out.loss_w, 1e-9);
  EXPECT_FALSE(out.limited);
  // Generating at the same node (column -98 Nm: -28509.3 W): less DC power comes out than goes in.
  const double gen_loss = -28509.3 + 3000 * rpm * 98.0;
  EXPECT_NEAR(m.loss_w(w, -t), gen_loss * k_w * k_t, 1e-6);
  EXPECT_GT(m.electric_power_w(w, -t), -w * t);
}

TEST(Machine, FourQuadrantsMirrorTheMap) {
  const Machine m = generator();
  const double w = 5000 * rpm, t = 60.0;
  EXPECT_DOUBLE_EQ(m.loss_w(-w, -t), m.loss_w(w, t));  // turning backwards, motoring
  EXPECT_DOUBLE_EQ(m.loss_w(-w, t), m.loss_w(w, -t));  // turning backwards, generating
  EXPECT_DOUBLE_EQ(m.electric_power_w(-w, -t), m.electric_power_w(w, t));
  EXPECT_LT(m.electric_power_w(-w, t), 0.0);
}

TEST(Machine, LimitsAreConstantTorqueThenConstantPower) {
  const Machine m = generator();
  const double base = 50000.0 / 150.0;  // rad/s, 3183 rpm
  EXPECT_DOUBLE_EQ(m.max_torque_nm(1000 * rpm), 150.0);
  EXPECT_DOUBLE_EQ(m.max_torque_nm(-1000 * rpm), 150.0);
  EXPECT_DOUBLE_EQ(m.max_torque_nm(base), 150.0);
  EXPECT_NEAR(m.max_torque_nm(6000 * rpm), 50000.0 / (6000 * rpm), 1e-9);
  EXPECT_NEAR(m.min_torque_nm(6000 * rpm), -50000.0 / (6000 * rpm), 1e-9);
  EXPECT_DOUBLE_EQ(m.max_continuous_torque_nm(1000 * rpm), 75.0);
  EXPECT_NEAR(m.max_continuous_torque_nm(6000 * rpm), 25000.0 / (6000 * rpm), 1e-9);
  EXPECT_NEAR(m.min_continuous_torque_nm(6000 * rpm), -25000.0 / (6000 * rpm), 1e-9);
  const auto out = m.evaluate(6000 * rpm, 120.0);
  EXPECT_TRUE(out.limited);
  EXPECT_NEAR(out.mechanical_power_w, 50000.0, 1e-9);
  EXPECT_NEAR(m.evaluate(1000 * rpm, -200.0).torque_nm, -150.0, 1e-12);
}

TEST(Machine, LiftedLimitsPassTheRequestAndExtrapolateTheLosses) {
  Machine m = generator();
  m.set_limits_lifted(true);
  const auto out = m.evaluate(6000 * rpm, 300.0);
  EXPECT_DOUBLE_EQ(out.torque_nm, 300.0);
  EXPECT_FALSE(out.limited);
  EXPECT_TRUE(std::isinf(m.max_torque_nm(6000 * rpm)));
  // Beyond the map's top column (274.4 Nm x k_T = 150 Nm) the loss continues the edge slope.
  const double l1 = m.loss_w(6000 * rpm, 150.0), l0 = m.loss_w(6000 * rpm, 235.2 * k_t);
  EXPECT_NEAR(out.loss_w, l1 + (l1 - l0) * (300.0 - 150.0) / (150.0 - 235.2 * k_t), 1e-6);
  // The data switch.
  const auto f = edited_component("generator.toml", {{"limits_lifted = false", "limits_lifted = true"}});
  EXPECT_TRUE(Machine(components::load_machine(f)).limits_lifted());
}

TEST(Machine, TorqueForElectricPowerInvertsThePowerMap) {
  const Machine m = generator();
  for (double w : {3000 * rpm, 9000 * rpm, -4000 * rpm}) {
    for (double p : {20000.0, -20000.0, 1000.0}) {
      const double t = m.torque_for_electric_power_nm(w, p);
      EXPECT_NEAR(m.electric_power_w(w, t), p, 1e-6) << w << " " << p;
    }
  }
  EXPECT_DOUBLE_EQ(m.torque_for_electric_power_nm(6000 * rpm, 1e6), m.max_torque_nm(6000 * rpm));
  EXPECT_DOUBLE_EQ(m.torque_for_electric_power_nm(6000 * rpm, -1e6), m.min_torque_nm(6000 * rpm));
  EXPECT_EQ(m.torque_for_electric_power_nm(0.0, 5000.0), 0.0);
}

// The exact inverse of the piecewise-linear power map: a dense sweep of speeds (down to a few
// rpm, both signs) and powers; where a root is in reach, P_e(T) meets the power to rounding.
TEST(Machine, TorqueForElectricPowerIsExactOnTheMap) {
  const Machine m = generator();
  int roots = 0;
  for (double rpm_v = -11000; rpm_v <= 11000; rpm_v += 173) {
    const double w = rpm_v * rpm;
    for (double p = -60000; p <= 60000; p += 1370) {
      const double t = m.torque_for_electric_power_nm(w, p);
      ASSERT_LE(std::abs(t), m.max_torque_nm(w) * (1 + 1e-15));
      const double t_max = m.max_torque_nm(w);
      const double p_lo = std::min(m.electric_power_w(w, -t_max), m.electric_power_w(w, t_max));
      const double p_hi = std::max(m.electric_power_w(w, -t_max), m.electric_power_w(w, t_max));
      if (p > p_lo && p < p_hi && std::abs(rpm_v) > 1000) {
        ++roots;
        ASSERT_NEAR(m.electric_power_w(w, t), p, 1e-8 * (1 + std::abs(p))) << rpm_v << " rpm, " << p << " W";
      }
    }
  }
  EXPECT_GT(roots, 1000);
}

TEST(MachineLoad, BadValuesAreErrors) {
  const auto f = edited_component("traction_motor.toml", {{"continuous_power_kw = 25.0", "continuous_power_kw = 60.0"}});
  EXPECT_EQ(error_of([&] { components::load_machine(f); }),
            f.string() + ":" + std::to_string(ht::line_of(f, "continuous_power_kw")) +
                ": continuous_power_kw: expected a number in (0, 50], found the number 60");
  const auto g = edited_component("traction_motor.toml", {{"limits_lifted = false", "limits_lifted = \"no\""}});
  EXPECT_EQ(error_of([&] { components::load_machine(g); }),
            g.string() + ":" + std::to_string(ht::line_of(g, "limits_lifted")) +
                ": limits_lifted: expected true or false, found a string \"no\"");
  const auto bad_map = ht::write("map.csv", "speed_rpm/torque_Nm,0,10\n0,100,200\n0,150,250\n");
  const auto h = edited_component("traction_motor.toml",
                                  {{"\"" + ht::data_path("components/MC_PM49_elec_input_power_W.csv").string() + "\"",
                                    "\"" + bad_map.string() + "\""}});
  EXPECT_EQ(error_of([&] { components::load_machine(h); }),
            bad_map.string() + ":3: column 1: expected the row axis (speed_rpm) strictly increasing, found 0 after "
                               "0.000000 (duplicated value)");
}
