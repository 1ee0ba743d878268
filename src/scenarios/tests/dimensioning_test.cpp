// Dimensioning runs: the definition file, the lifted vehicle (overrides of its own data), the
// duty figures on known data, and the physics: with the limits lifted the 0-100 km/h run asks
// the traction motor for more than its real peak torque (the real run never gets it) and the
// car is at least as quick; on a cycle the lifted car follows the trace at least as well.
#include "scenarios/dimensioning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "components/machine.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "numerics/units.h"
#include "testing/test_files.h"

namespace hevsim::scenarios {
namespace {

const vehicle::VehicleSpec& reference() {
  static const auto spec = vehicle::load_vehicle(io::resolve_vehicle("reference-hev"));
  return spec;
}
const DimensioningDefinition& definition() {
  static const auto d = load_dimensioning(default_dimensioning_file());
  return d;
}
const vehicle::VehicleSpec& lifted() {
  static const auto spec = load_lifted_vehicle(definition(), io::resolve_vehicle("reference-hev"));
  return spec;
}
const PerformanceDefinition& performance() {
  static const auto def = load_performance_definition(default_performance_file());
  return def;
}

const ComponentDuty& find(const std::vector<ComponentDuty>& v, const std::string& name) {
  for (const auto& d : v)
    if (d.component == name) return d;
  throw std::logic_error("no duty for " + name);
}

double max_abs(const sim::TimeSeries& ts, std::string_view f) {
  double m = 0;
  for (double x : ts.column(f)) m = std::max(m, std::abs(x));
  return m;
}

// ---- definition and lifted vehicle ----------------------------------------------------------

double factor(const std::string& path) {
  for (const auto& o : definition().overrides)
    if (o.path == path && o.scale) return o.value;
  throw std::logic_error("no factor for " + path);
}

TEST(Dimensioning, ShippedDefinitionScalesTheMachinesAndTheBatteryLimits) {
  const auto& d = definition();
  ASSERT_EQ(d.cycles.size(), 3u);
  EXPECT_EQ(d.cycles[0], io::resolve_cycle("nedc"));
  EXPECT_EQ(d.accelerations, (std::vector<std::string>{"standing", "rolling"}));
  const auto& v = lifted();
  const auto& ref = reference();
  ASSERT_TRUE(v.generator && v.traction_motor && v.battery);
  for (const auto& [m, r, role] : {std::tuple{*v.generator, *ref.generator, std::string("generator")},
                                   std::tuple{*v.traction_motor, *ref.traction_motor, std::string("traction_motor")}}) {
    EXPECT_GT(factor(role + ".peak_torque_nm"), 1.0);
    EXPECT_DOUBLE_EQ(m.peak_torque_nm, factor(role + ".peak_torque_nm") * r.peak_torque_nm) << role;
    EXPECT_DOUBLE_EQ(m.peak_power_w, factor(role + ".peak_power_kw") * r.peak_power_w) << role;
    // The loss map's torque scale stays the machine's own (map peak scaled with the peak),
    // and so do the continuous rating (the variogram is built on it) and the losses.
    EXPECT_NEAR(m.torque_scale, r.torque_scale, 1e-12) << role;
    EXPECT_EQ(m.continuous_power_w, r.continuous_power_w) << role;
    components::Machine lm(m), rm(r);
    EXPECT_NEAR(lm.loss_w(300.0, 100.0), rm.loss_w(300.0, 100.0), 1e-9) << role;
  }
  EXPECT_DOUBLE_EQ(v.battery->max_discharge_power_w, factor("battery.max_discharge_power_kw") * ref.battery->max_discharge_power_w);
  EXPECT_EQ(v.battery->module_min_voltage_v, 0.0);
  // What is not listed is the vehicle's own: SOC window, cells, body.
  EXPECT_EQ(v.battery->soc_min, ref.battery->soc_min);
  EXPECT_EQ(v.battery->modules_in_series, ref.battery->modules_in_series);
  EXPECT_EQ(v.body.test_mass_kg, ref.body.test_mass_kg);
  // The real vehicle is untouched by the override scope.
  EXPECT_EQ(vehicle::load_vehicle(io::resolve_vehicle("reference-hev")).traction_motor->peak_torque_nm,
            ref.traction_motor->peak_torque_nm);
}

DimensioningDefinition definition_with(const std::string& scale, const std::string& overrides = "") {
  return load_dimensioning(testing::write("dimensioning.toml", "[scale]\n" + scale + "[overrides]\n" + overrides +
                                                                   "[runs]\ncycles = []\naccelerations = []\n"));
}

TEST(Dimensioning, AnUnknownPathIsRefusedAtTheDefinitionsLine) {
  const auto vehicle = io::resolve_vehicle("reference-hev");
  for (const std::string bad : {"\"battery.no_such_key\" = 1.0", "\"gearbox.ratio\" = 1.0", "\"battery.name\" = 2.0"}) {
    const auto d = definition_with("\"battery.max_charge_power_kw\" = 2.0\n" + bad + "\n");
    const auto msg = testing::error_of([&] { load_lifted_vehicle(d, vehicle); });
    EXPECT_NE(msg.find("dimensioning.toml:3: scale.\"" + bad.substr(1, bad.find('"', 1) - 1) + "\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("unknown path"), std::string::npos) << msg;
  }
  // [overrides]: a number for a boolean key, and true/false for a number, are refused too.
  for (const std::string bad : {"\"generator.limits_lifted\" = 1.0", "\"battery.soc_min\" = true"}) {
    const auto d = definition_with("\"battery.max_charge_power_kw\" = 2.0\n", bad + "\n");
    const auto msg = testing::error_of([&] { load_lifted_vehicle(d, vehicle); });
    EXPECT_NE(msg.find("dimensioning.toml:4: overrides.\"" + bad.substr(1, bad.find('"', 1) - 1) + "\""), std::string::npos)
        << msg;
  }
}

TEST(Dimensioning, OverridesSetValuesAndBooleans) {
  const auto d = definition_with("\"battery.max_charge_power_kw\" = 2.0\n",
                                 "\"battery.soc_min\" = 0.1\n\"generator.limits_lifted\" = true\n");
  const auto v = load_lifted_vehicle(d, io::resolve_vehicle("reference-hev"));
  EXPECT_DOUBLE_EQ(v.battery->max_charge_power_w, 2.0 * reference().battery->max_charge_power_w);
  EXPECT_DOUBLE_EQ(v.battery->soc_min, 0.1);
  EXPECT_TRUE(v.generator->limits_lifted);
  EXPECT_FALSE(v.traction_motor->limits_lifted);
}

TEST(Dimensioning, AValueTheLoaderRefusesNamesTheDefinitionAndTheKey) {
  // A factor that makes the continuous rating exceed the peak: the machine loader's range check.
  const auto d = definition_with("\"traction_motor.peak_power_kw\" = 0.1\n");
  const auto msg = testing::error_of([&] { load_lifted_vehicle(d, io::resolve_vehicle("reference-hev")); });
  EXPECT_NE(msg.find("dimensioning.toml: the vehicle's data refuse the lifted values"), std::string::npos) << msg;
  EXPECT_NE(msg.find("continuous_power_kw"), std::string::npos) << msg;
}

TEST(Dimensioning, StrictDefinitionFile) {
  const auto f = testing::write("bad_runs.toml", "[scale]\n\"battery.max_charge_power_kw\" = 2.0\n[runs]\ncycles = []\n"
                                                  "accelerations = [\"sideways\"]\n");
  const auto msg = testing::error_of([&] { load_dimensioning(f); });
  EXPECT_NE(msg.find("bad_runs.toml:5: runs.accelerations: expected \"standing\" or \"rolling\""), std::string::npos) << msg;
  const auto g = testing::write("nothing.toml", "[scale]\n[runs]\ncycles = []\naccelerations = []\n");
  EXPECT_NE(testing::error_of([&] { load_dimensioning(g); }).find("at least one factor or override"), std::string::npos);
  const auto h = testing::write("typo.toml", "[scale]\n\"battery.max_charge_power_kw\" = 2.0\n[runs]\ncycles = []\n"
                                             "accelerations = []\ncycle = 2\n");
  EXPECT_NE(testing::error_of([&] { load_dimensioning(h); }).find("typo.toml:6: runs.cycle"), std::string::npos)
      << testing::error_of([&] { load_dimensioning(h); });
  const auto u = testing::write("no_cycle.toml", "[scale]\n\"battery.max_charge_power_kw\" = 2.0\n[runs]\n"
                                                 "cycles = [\"nedc\", \"no-such-cycle\"]\naccelerations = []\n");
  EXPECT_NE(testing::error_of([&] { load_dimensioning(u); }).find("no_cycle.toml:4: runs.cycles: no-such-cycle: no such drive cycle"),
            std::string::npos)
      << testing::error_of([&] { load_dimensioning(u); });
  const auto n = testing::write("negative.toml", "[scale]\n\"battery.max_charge_power_kw\" = -2.0\n[runs]\ncycles = []\n"
                                                 "accelerations = []\n");
  EXPECT_NE(testing::error_of([&] { load_dimensioning(n); }).find("negative.toml:2: scale.battery.max_charge_power_kw"),
            std::string::npos)
      << testing::error_of([&] { load_dimensioning(n); });
}

// ---- duty on known data ---------------------------------------------------------------------

TEST(Dimensioning, DutyFiguresOnAKnownSeries) {
  // Generator at 1000 rpm (T_max = min(150 N m, 50 kW / w) = 150 N m): 100 N m for 1 s,
  // 200 N m for 1 s, then -100 N m for 2 s; the last sample weighs nothing.
  auto limits = DutyLimits::of(reference());
  sim::TimeSeries ts;
  const double torques[] = {100, 200, -100, -100, 0};
  for (int i = 0; i < 5; ++i) {
    hybrid::Sample s{};
    s.time_s = i;
    s.generator_speed_rpm = 1000;
    s.generator_torque_nm = torques[i];
    s.generator_electric_power_w = torques[i] * 1000 * units::rpm_to_rad_s;  // lossless, for the arithmetic
    s.battery_power_w = i == 1 ? 40e3 : 10e3;  // 40 kW > the 35 kW limit for 1 s of 4
    s.battery_current_a = s.battery_power_w / 250.0;
    s.battery_voltage_v = 250.0;
    ts.append(s);
  }
  const auto d = duty_of(ts, limits);
  const auto& g = find(d, "generator");
  EXPECT_DOUBLE_EQ(g.time_s, 4.0);
  EXPECT_DOUBLE_EQ(g.peak_torque_nm, 200.0);
  EXPECT_NEAR(g.rms_torque_nm, std::sqrt((100.0 * 100 + 200 * 200 + 2 * 100 * 100) / 4.0), 1e-9);
  EXPECT_DOUBLE_EQ(g.time_above_share, 0.25);  // 200 > 150
  const double w = 1000 * units::rpm_to_rad_s;
  EXPECT_NEAR(g.energy_above_share, 200.0 / (100 + 200 + 100 + 100), 1e-12);
  EXPECT_NEAR(g.peak_motoring_kw, 200 * w / 1000, 1e-9);
  EXPECT_NEAR(g.peak_generating_kw, 100 * w / 1000, 1e-9);
  // Continuous: 25 kW, 75 N m at 1000 rpm: every sample but the last (0 N m) is above.
  EXPECT_DOUBLE_EQ(g.time_above_continuous_share, 1.0);
  const auto& b = find(d, "battery");
  EXPECT_DOUBLE_EQ(b.time_above_share, 0.25);
  EXPECT_NEAR(b.energy_above_share, 40.0 / 70.0, 1e-12);
  EXPECT_DOUBLE_EQ(b.peak_motoring_kw, 40.0);
  EXPECT_DOUBLE_EQ(find(d, "traction_motor").time_above_share, 0.0);
}

// ---- physics --------------------------------------------------------------------------------

TEST(Dimensioning, LiftedZeroToHundredAsksTheMotorForMoreThanItsPeakTorque) {
  const auto c = default_conditions(reference(), performance());
  const auto limits = DutyLimits::of(reference());
  const double tm_peak = reference().traction_motor->peak_torque_nm;
  const auto real = run_acceleration(reference(), performance(), c, 0.0, 100.0);
  const auto lift = run_acceleration(lifted(), performance(), c, 0.0, 100.0);
  ASSERT_TRUE(real.reached && lift.reached);
  // The real run never exceeds the motor's envelope; the lifted one asks for more.
  EXPECT_LE(max_abs(real.series, "traction_motor_torque_nm"), tm_peak + 1e-6);
  EXPECT_EQ(find(duty_of(real.series, limits), "traction_motor").time_above_share, 0.0);
  const auto lifted_tm = find(duty_of(lift.series, limits), "traction_motor");
  EXPECT_GT(lifted_tm.peak_torque_nm, 1.05 * tm_peak);
  EXPECT_GT(lifted_tm.time_above_share, 0.0);
  EXPECT_GT(lifted_tm.energy_above_share, 0.0);
  // With more torque available the car is at least as quick.
  EXPECT_LE(lift.time_s, real.time_s + 0.05);
  std::cout << "0-100: real " << real.time_s << " s, peak TM " << max_abs(real.series, "traction_motor_torque_nm")
            << " N m; lifted " << lift.time_s << " s, peak TM " << lifted_tm.peak_torque_nm << " N m, above "
            << lifted_tm.time_above_share << " of the time, peak gen "
            << find(duty_of(lift.series, limits), "generator").peak_torque_nm << " N m, battery peak "
            << find(duty_of(lift.series, limits), "battery").peak_motoring_kw << " kW\n";
}

TEST(Dimensioning, LiftedCarFollowsTheTraceAtLeastAsWell) {
  // US06, the demanding cycle: the real car leaves the trace where the components saturate;
  // the lifted car must not do worse.
  auto c = default_conditions(reference(), performance());
  DimensioningDefinition d = definition();
  d.cycles = {io::resolve_cycle("us06")};
  d.accelerations.clear();
  const auto r = run_dimensioning(d, reference(), lifted(), performance(), c, sim::RunOptions{});
  ASSERT_EQ(r.runs.size(), 1u);
  const auto& run = r.runs[0];
  auto outcome = [&](const std::string& f) {
    for (const auto& x : run.outcome)
      if (x.figure == f) return x;
    throw std::logic_error("no outcome " + f);
  };
  const auto rms = outcome("trace error rms, km/h"), missed = outcome("time outside +-2 km/h, s");
  EXPECT_LE(rms.lifted, rms.real + 1e-3);
  // The same control on bigger components does not make the same mode choices: at the
  // full-pedal take-off at 137 s the real car shifts down to hybrid mode 1 and its traction
  // rises to 8.5 kN, while the lifted car's larger battery holds mode 2 at 4.8 kN, 0.5 s more
  // outside +-2 km/h (its rms error is smaller). One second bounds that.
  EXPECT_LE(missed.lifted, missed.real + 1.0);
  for (const auto& x : run.outcome) std::cout << x.figure << ": real " << x.real << ", lifted " << x.lifted << "\n";
  for (const auto& x : run.lifted_duty)
    std::cout << x.component << " lifted: peak T " << x.peak_torque_nm << " peak P " << x.peak_motoring_kw << "/" << x.peak_generating_kw
              << " above " << x.time_above_share << " / " << x.energy_above_share << "\n";
  for (const auto& x : run.real_duty) EXPECT_EQ(x.component == "battery" ? 0.0 : x.time_above_share, 0.0) << x.component;
}

}  // namespace
}  // namespace hevsim::scenarios
