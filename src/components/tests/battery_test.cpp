#include <gtest/gtest.h>

#include <cmath>

#include "components/battery.h"
#include "components/load.h"
#include "io/output.h"
#include "shipped.h"

using namespace hevsim;
namespace ht = hevsim::testing;
using components::Battery;
using components::BatteryLimit;
using ht::edited_component;
using ht::error_of;

namespace {
components::BatteryParams reference_params() {
  return components::load_battery(ht::data_path("vehicles/reference-hev/battery.toml"));
}
// A battery with its run state at a SOC, read as the tests read it.
struct PackAt {
  Battery battery;
  components::BatteryState state;
  components::BatteryOutput evaluate(double p) const { return battery.evaluate(state, p); }
  double allowed_power_w(double p) const { return battery.allowed_power_w(state, p); }
  double max_discharge_power_w() const { return battery.max_discharge_power_w(state); }
  double max_charge_power_w() const { return battery.max_charge_power_w(state); }
  double open_circuit_voltage_v() const { return state.voc_v; }
  double discharge_resistance_ohm() const { return state.r_discharge_ohm; }
  double charge_resistance_ohm() const { return state.r_charge_ohm; }
  double nominal_voltage_v() const { return battery.nominal_voltage_v(); }
  double capacity_ah() const { return battery.capacity_ah(); }
  double energy_nominal_j() const { return battery.energy_nominal_j(); }
  void advance(double dt_s, const components::BatteryOutput& out) { battery.advance(state, dt_s, out); }
  double soc() const { return state.soc; }
};
PackAt at_soc(const components::BatteryParams& p, double soc) {
  Battery b(p);
  const auto state = b.state_at(soc);
  return {std::move(b), state};
}
void expect_energy_identity(const components::BatteryOutput& o) {
  EXPECT_NEAR(o.terminal_power_w, -o.stored_power_w - o.resistive_loss_w - o.coulombic_loss_w, 1e-9);
}
}  // namespace

TEST(Battery, PackFiguresFromTheModules) {
  const PackAt b = at_soc(reference_params(), 0.5);
  EXPECT_NEAR(b.discharge_resistance_ohm(), 40.0 / 2.0 * 0.0268, 1e-12);  // 0.536 ohm
  EXPECT_NEAR(b.charge_resistance_ohm(), 40.0 / 2.0 * 0.0196, 1e-12);
  EXPECT_NEAR(b.open_circuit_voltage_v(), 40 * 7.6909, 1e-9);
  EXPECT_DOUBLE_EQ(b.nominal_voltage_v(), 288.0);
  EXPECT_DOUBLE_EQ(b.capacity_ah(), 12.0);
  EXPECT_NEAR(b.energy_nominal_j(), 288.0 * 12.0 * 3600.0, 1e-6);  // 3.456 kWh
}

TEST(Battery, ThirtyFiveKilowattsDrawAbout156Amperes) {
  const PackAt b = at_soc(reference_params(), 0.5);
  const auto o = b.evaluate(35000.0);
  const double voc = 40 * 7.6909, r = 0.536;
  const double by_hand = (voc - std::sqrt(voc * voc - 4 * r * 35000.0)) / (2 * r);  // smaller root
  EXPECT_NEAR(o.current_a, by_hand, 1e-9);
  EXPECT_NEAR(o.current_a, 156.4, 0.1);
  EXPECT_NEAR(o.terminal_voltage_v / o.open_circuit_voltage_v, 0.727, 0.002);
  EXPECT_NEAR(o.terminal_voltage_v * o.current_a, 35000.0, 1e-9);
  EXPECT_EQ(o.limit, BatteryLimit::none);
  expect_energy_identity(o);
}

TEST(Battery, FeasibleRequestsAreMetExactly) {
  const PackAt b = at_soc(reference_params(), 0.6);
  for (double p : {-35000.0, -12000.0, -1.0, 0.0, 1.0, 9000.0, 35000.0}) {
    const auto o = b.evaluate(p);
    EXPECT_NEAR(o.terminal_power_w, p, 1e-9);
    EXPECT_NEAR((o.open_circuit_voltage_v - o.terminal_voltage_v) * o.current_a, o.resistive_loss_w, 1e-9);
    EXPECT_NEAR(o.terminal_voltage_v * o.current_a, p, 1e-9);
    EXPECT_EQ(o.limit, BatteryLimit::none) << p;
    expect_energy_identity(o);
  }
  const auto charge = b.evaluate(-20000.0);
  EXPECT_LT(charge.current_a, 0.0);
  EXPECT_GT(charge.terminal_voltage_v, charge.open_circuit_voltage_v);
  EXPECT_NEAR(charge.coulombic_loss_w, -(1 - 0.905) * charge.open_circuit_voltage_v * charge.current_a, 1e-9);
  EXPECT_NEAR(charge.stored_power_w, -0.905 * charge.open_circuit_voltage_v * charge.current_a, 1e-9);
}

TEST(Battery, InfeasibleRequestsReturnTheNearestPowerAndTheBindingLimit) {
  const auto p = reference_params();
  const auto over = at_soc(p, 0.5).evaluate(50000.0);
  EXPECT_DOUBLE_EQ(over.terminal_power_w, 35000.0);
  EXPECT_EQ(over.limit, BatteryLimit::power);
  expect_energy_identity(over);
  const auto charge = at_soc(p, 0.5).evaluate(-50000.0);
  EXPECT_DOUBLE_EQ(charge.terminal_power_w, -35000.0);
  EXPECT_EQ(charge.limit, BatteryLimit::power);
  expect_energy_identity(charge);
  // At 25 % SOC 35 kW would pull the pack below 40 x 5.4 V = 216 V.
  const auto low = at_soc(p, 0.25).evaluate(35000.0);
  EXPECT_EQ(low.limit, BatteryLimit::voltage);
  EXPECT_NEAR(low.terminal_voltage_v, 216.0, 1e-9);
  EXPECT_LT(low.terminal_power_w, 35000.0);
  EXPECT_DOUBLE_EQ(low.terminal_power_w, at_soc(p, 0.25).max_discharge_power_w());
  // A current limit of 2 x 50 A.
  auto q = p;
  q.max_discharge_current_per_string_a = 50.0;
  const auto cur = at_soc(q, 0.5).evaluate(35000.0);
  EXPECT_EQ(cur.limit, BatteryLimit::current);
  EXPECT_NEAR(cur.current_a, 100.0, 1e-9);
  // At the ends of the SOC window.
  const auto empty = at_soc(p, 0.2).evaluate(1000.0);
  EXPECT_EQ(empty.limit, BatteryLimit::soc_window);
  EXPECT_EQ(empty.terminal_power_w, 0.0);
  EXPECT_EQ(at_soc(p, 0.9).evaluate(-1000.0).limit, BatteryLimit::soc_window);
  EXPECT_EQ(at_soc(p, 0.9).evaluate(1000.0).limit, BatteryLimit::none);
}

TEST(Battery, ASingleStringOfFiftyCannotDeliver35Kilowatts) {
  auto p = reference_params();
  p.modules_in_series = 50;
  p.parallel_strings = 1;
  const PackAt b = at_soc(p, 0.5);
  EXPECT_LT(b.max_discharge_power_w(), 35000.0);
  EXPECT_LT(b.evaluate(35000.0).terminal_power_w, 35000.0);
  // Without voltage and current limits the matched load (V = V_oc / 2) bounds it: V_oc^2 / 4R.
  p.module_min_voltage_v = 0.0;
  p.max_discharge_current_per_string_a = 1e6;
  const PackAt m = at_soc(p, 0.5);
  const double voc = 50 * 7.6909, r = 50 * 0.0268;
  EXPECT_NEAR(m.max_discharge_power_w(), voc * voc / (4 * r), 1e-6);
  EXPECT_NEAR(m.max_discharge_power_w(), 27600.0, 300.0);
  const auto o = m.evaluate(35000.0);
  EXPECT_EQ(o.limit, BatteryLimit::matched_load);
  EXPECT_NEAR(o.terminal_voltage_v, voc / 2, 1e-6);
  expect_energy_identity(o);
}

TEST(Battery, SocIntegratesTheCurrentWithCoulombicEfficiencyOnCharge) {
  const auto p = reference_params();
  PackAt b = at_soc(p, 0.5);
  const auto charge = b.evaluate(-10000.0);
  b.advance(100.0, charge);
  EXPECT_NEAR(b.soc(), 0.5 + 0.905 * -charge.current_a * 100.0 / (12.0 * 3600.0), 1e-12);
  PackAt d = at_soc(p, 0.5);
  const auto dis = d.evaluate(10000.0);
  d.advance(100.0, dis);
  EXPECT_NEAR(d.soc(), 0.5 - dis.current_a * 100.0 / (12.0 * 3600.0), 1e-12);
  // The stored chemical energy moves with V_oc dQ: the SOC change times the capacity.
  EXPECT_NEAR(dis.stored_power_w * 100.0, -dis.open_circuit_voltage_v * (0.5 - d.soc()) * 12.0 * 3600.0, 1e-6);
}

TEST(BatteryLoad, BadFilesGiveThePreciseMessage) {
  const auto f = edited_component("battery.toml", {{"soc_max = 0.9", "soc_max = 1.2"}});
  EXPECT_EQ(error_of([&] { components::load_battery(f); }),
            f.string() + ":" + std::to_string(ht::line_of(f, "soc_max =")) +
                ": soc_max: expected a number in (0.2, 1], found the number 1.2");
  const auto g = edited_component("battery.toml", {{"soc_min = 0.2", "soc_min = -0.1"}});
  EXPECT_EQ(error_of([&] { components::load_battery(g); }),
            g.string() + ":" + std::to_string(ht::line_of(g, "soc_min =")) +
                ": soc_min: expected a number in [0, 1], found the number -0.1");
  const auto module = ht::data_path("components/ESS_NIMH6_per_module.csv").string();
  const auto bad_head = ht::write("module.csv", "name,temp_C,soc=0,soc=1\nvoc_V,25,7,8\n");
  const auto h = edited_component("battery.toml", {{"\"" + module + "\"", "\"" + bad_head.string() + "\""}});
  EXPECT_EQ(error_of([&] { components::load_battery(h); }),
            bad_head.string() + ":1: expected the header \"quantity,temp_C,soc=0,...,soc=1\", found \"name,temp_C,soc=0,soc=1\"");
  ht::write("module.csv", "quantity,temp_C,soc=0,soc=1\nvoc_V,25,7,8\nr_discharge_ohm,25,0.03,0.03\n");
  EXPECT_EQ(error_of([&] { components::load_battery(h); }),
            bad_head.string() + ":1: r_charge_ohm: missing row (expected a row \"r_charge_ohm\" at temp_C = 25.000000)");
  ht::write("module.csv", "quantity,temp_C,soc=0,soc=1\nvoc_V,25,7,\n");
  EXPECT_EQ(error_of([&] { components::load_battery(h); }),
            bad_head.string() + ":2: column 4 (soc=1): expected a number, found an empty cell");
  ht::write("module.csv", "quantity,temp_C,soc=0,soc=0\nvoc_V,25,7,8\n");
  EXPECT_EQ(error_of([&] { components::load_battery(h); }),
            bad_head.string() + ":1: column 4: expected SOC values in [0, 1], strictly increasing, found soc=0");
  // Read as every CSV file: a byte-order mark is refused, a hex number is not a number.
  ht::write("module.csv", "\xEF\xBB\xBFquantity,temp_C,soc=0,soc=1\nvoc_V,25,7,8\n");
  EXPECT_NE(error_of([&] { components::load_battery(h); }).find("byte-order mark"), std::string::npos);
  ht::write("module.csv", "quantity,temp_C,soc=0,soc=1\nvoc_V,25,0x7,8\n");
  EXPECT_EQ(error_of([&] { components::load_battery(h); }),
            bad_head.string() + ":2: column 3 (soc=0): expected a finite number written as a plain decimal (like 12.5, -3 or "
                                "1.2e-3), found \"0x7\"");
}

TEST(BatteryLoad, TheModuleTableIsAnInputNoOutputMayOverwrite) {
  (void)reference_params();
  const auto module = ht::data_path("components/ESS_NIMH6_per_module.csv");
  EXPECT_NE(error_of([&] { io::check_output_file(module); }).find("is an input file of this run"), std::string::npos);
}

// The step's limit check: allowed_power_w() is the terminal power evaluate() delivers, for
// requests inside and beyond the bounds, in both directions, at the window's edges too.
TEST(Battery, AllowedPowerIsWhatEvaluateDelivers) {
  const auto p = reference_params();
  for (double soc : {p.soc_min, 0.3, 0.6, 0.75, p.soc_max}) {
    const PackAt b = at_soc(p, soc);
    for (double w = -80e3; w <= 80e3; w += 1234.5) {
      const auto out = b.evaluate(w);
      ASSERT_EQ(b.allowed_power_w(w), out.terminal_power_w) << soc << " " << w;
      ASSERT_EQ(out.limit == BatteryLimit::none, out.terminal_power_w == w) << soc << " " << w;
    }
  }
}

// The module tables on their common SOC axis are read with one search; a module file whose
// tables had different axes would take the per-table path. Both give the tables' values.
TEST(Battery, SocFiguresAreTheModuleTablesOnOrOffACommonAxis) {
  auto p = reference_params();
  const auto check = [](const components::BatteryParams& q) {
    for (double soc = 0.0; soc <= 1.0; soc += 0.0137) {
      const PackAt b = at_soc(q, soc);
      ASSERT_EQ(b.open_circuit_voltage_v(), q.modules_in_series * q.module_ocv_v(soc)) << soc;
      ASSERT_EQ(b.discharge_resistance_ohm(), q.module_r_discharge_ohm(soc) * q.modules_in_series / q.parallel_strings);
      ASSERT_EQ(b.charge_resistance_ohm(), q.module_r_charge_ohm(soc) * q.modules_in_series / q.parallel_strings);
    }
  };
  ASSERT_TRUE(p.module_ocv_v.same_axis(p.module_r_charge_ohm));
  check(p);
  p.module_r_charge_ohm = numerics::Table1D({0.0, 0.4, 1.0}, {0.03, 0.02, 0.025});
  ASSERT_FALSE(p.module_ocv_v.same_axis(p.module_r_charge_ohm));
  check(p);
}
