// The DP fuel bound (src/optimal/dp.h): its grid file, its checks against the physics (a floor,
// a constant-speed cruise reasoned by hand, the rule-based strategy above it), its SOC
// constraint, its thread-count identity, its pruning and its grid convergence. Coarse grids
// and short cycles keep each test within seconds (also under the sanitizers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "components/body.h"
#include "cycle/drive_cycle.h"
#include "io/error.h"
#include "optimal/compare.h"
#include "optimal/dp.h"
#include "scenarios/scenario.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace hevsim::optimal {
namespace {

namespace fs = std::filesystem;
const fs::path kData = HEVSIM_TEST_DATA_DIR;

const vehicle::VehicleSpec& spec() {
  static const auto s = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}
const hybrid::HybridVehicle& car() {
  static const auto c = scenarios::build_hybrid(spec());
  return *c;
}

// A coarse grid: enough for the checks, quick under the sanitizers (the command-line tests' too).
GridSettings coarse() {
  static const GridSettings g = load_grid(HEVSIM_COARSE_GRID);
  return g;
}

// A cycle from arrays (km/h at 1 s).
cycle::DriveCycle from_kmh(const std::string& name, const std::vector<double>& kmh) {
  cycle::DriveCycle c;
  c.name = name;
  for (std::size_t i = 0; i < kmh.size(); ++i) {
    c.time_s.push_back(static_cast<double>(i));
    c.speed_m_s.push_back(kmh[i] / 3.6);
  }
  return c;
}

// Accelerate to 50 km/h in 10 s, cruise 30 s, brake to rest in 8 s, stand 5 s.
cycle::DriveCycle accelerate_cruise_stop() {
  std::vector<double> v;
  for (int i = 0; i <= 10; ++i) v.push_back(5.0 * i);
  for (int i = 0; i < 30; ++i) v.push_back(50.0);
  for (int i = 1; i <= 8; ++i) v.push_back(50.0 - 50.0 * i / 8);
  for (int i = 0; i < 5; ++i) v.push_back(0.0);
  return from_kmh("accelerate-cruise-stop", v);
}

// The first ECE-15 (195 s) of the shipped EC city cycle.
cycle::DriveCycle ece15() {
  auto c = cycle::load_cycle(kData / "cycles" / "ece15x4.csv");
  const auto n = static_cast<std::ptrdiff_t>(std::find_if(c.time_s.begin(), c.time_s.end(), [](double t) { return t > 195.0; }) -
                                             c.time_s.begin());
  c.time_s.resize(static_cast<std::size_t>(n));
  c.speed_m_s.resize(static_cast<std::size_t>(n));
  if (!c.grade.empty()) c.grade.resize(static_cast<std::size_t>(n));
  c.name = "ece15";
  return c;
}

TEST(OptimalGrid, TheShippedDefaultLoadsAndBadKeysAreRefusedWithTheirPlace) {
  const auto g = load_grid(default_grid_file());
  EXPECT_GT(g.soc_max, g.soc_min);
  EXPECT_GT(g.soc_step, 0.0);
  const std::string good =
      "[soc]\nmin = 0.4\nmax = 0.8\nstep = 0.01\n[engine]\nspeed_points = 10\ntorque_points = 10\n"
      "[machines]\nsplit_points = 5\n[brake]\nfraction_points = 2\n[cost]\nengine_start_g = 0.5\nengine_speed_bins = 0\ninertia_efficiency = 0.9\n";
  EXPECT_NO_THROW(parse_grid(good, "grid.toml"));
  auto bad = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return testing::error_of([&] { parse_grid(t, "grid.toml"); });
  };
  EXPECT_NE(bad("step = 0.01", "step = 0").find("grid.toml:4: soc.step"), std::string::npos);
  EXPECT_NE(bad("max = 0.8", "max = 0.3").find("soc.max"), std::string::npos);
  EXPECT_NE(bad("split_points = 5", "split_points = 5\nsplit_pionts = 5").find("split_pionts"), std::string::npos);
  EXPECT_NE(bad("speed_points = 10", "speed_points = 1").find("engine.speed_points"), std::string::npos);
  // The grid must lie within the battery's SOC window, the start SOC within the grid.
  GridSettings wide = coarse();
  wide.soc_min = 0.1;
  EXPECT_THROW(solve(car(), accelerate_cruise_stop(), 0.6, wide), io::DataError);
  EXPECT_THROW(solve(car(), accelerate_cruise_stop(), 0.8, coarse()), io::DataError);
}

// Every control the DP generates is a quasi-static solution of the vehicle's own transmission:
// applying its engine, machine, road-load and brake torques to the transmission's dynamics
// (Transmission::advance over a tiny step) accelerates the wheels with the car and leaves the
// engine's speed where it is (held by the one-way clutch in the electric modes).
TEST(OptimalControls, AreQuasiStaticSolutionsOfTheTransmissionsDynamics) {
  const auto& v = car();
  const auto& t = v.transmission;
  ControlSet set(v, coarse());
  const double r = v.body().wheel_radius_m;
  struct Case {
    double kmh, accel;
    bool at_rest;
  };
  int checked[control::operating_mode_count] = {};
  for (const Case cs : {Case{30.0, 1.0, false}, Case{50.0, -1.4, false}, Case{100.0, 0.0, false}, Case{115.0, 0.3, false},
                        Case{0.0, 0.0, true}}) {
    Stage s;
    s.dt_s = 1.0;
    s.speed_m_s = cs.kmh / 3.6;
    s.accel_m_s2 = cs.accel;
    s.at_rest = cs.at_rest;
    std::vector<Control> controls;
    set.controls(s, controls);
    ASSERT_FALSE(controls.empty());
    const double road_nm = components::road_load_force_n(v.body(), s.speed_m_s, 0.0, v.mass_kg()) * r;
    for (std::size_t i = 0; i < controls.size(); ++i) {
      const Control& c = controls[i];
      const int m = static_cast<int>(c.mode);
      const bool electric = c.mode == control::OperatingMode::electric_1 || c.mode == control::OperatingMode::electric_2;
      if (!electric && i % 7 != 0) continue;
      const std::size_t mode = v.mode_index[c.mode == control::OperatingMode::lockup ? 2 : m % 2];
      auto state = t.state_at(mode, s.speed_m_s / r, c.engine_speed_rad_s);
      ASSERT_EQ(state.engine_held, electric);
      transmission::MemberVector applied = transmission::MemberVector::Zero(static_cast<Eigen::Index>(t.member_count()));
      applied[static_cast<Eigen::Index>(v.m_engine)] = c.engine_torque_nm;
      applied[static_cast<Eigen::Index>(v.m_generator)] = c.generator_torque_nm;
      applied[static_cast<Eigen::Index>(v.m_traction_motor)] = c.traction_motor_torque_nm;
      applied[static_cast<Eigen::Index>(v.m_wheels)] = -road_nm;
      const double brake = s.at_rest ? v.body().friction_brake_max_torque_nm : c.brake_nm;
      const auto res = t.advance(state, applied, 1e-7, brake);
      const auto acc = res.acceleration_rad_s2;
      EXPECT_NEAR(acc[static_cast<Eigen::Index>(v.m_wheels)], s.accel_m_s2 / r, 1e-6) << control::name(c.mode) << " " << cs.kmh;
      // In lock-up the engine turns with the wheels (its speed over theirs fixed).
      const double engine_accel = c.mode == control::OperatingMode::lockup ? c.engine_speed_rad_s / (s.speed_m_s / r) * s.accel_m_s2 / r : 0.0;
      EXPECT_NEAR(acc[static_cast<Eigen::Index>(v.m_engine)], engine_accel, 1e-6) << control::name(c.mode) << " " << cs.kmh;
      EXPECT_EQ(state.engine_held, electric) << control::name(c.mode) << " " << cs.kmh;
      // The bus: the battery gives the machines' DC power and the auxiliaries'.
      EXPECT_NEAR(c.battery_power_w,
                  v.generator.electric_power_w(c.generator_speed_rad_s, c.generator_torque_nm) +
                      v.traction_motor.electric_power_w(c.traction_motor_speed_rad_s, c.traction_motor_torque_nm) +
                      v.body().auxiliary_load_w,
                  1e-6);
      ++checked[m];
    }
  }
  for (int m = 0; m < control::operating_mode_count; ++m)
    EXPECT_GT(checked[m], 0) << control::name(static_cast<control::OperatingMode>(m));
}

TEST(OptimalDp, EndsWhereItStartedAboveTheFloorWithAConsistentTrajectory) {
  const auto c = accelerate_cruise_stop();
  const auto r = solve(car(), c, 0.6, coarse());
  ASSERT_EQ(r.trajectory.size(), c.time_s.size() - 1);
  // SOC_N >= SOC_0, and no more above it than one stage's smallest step of charge.
  EXPECT_GE(r.soc_end, 0.6 - 1e-9);
  EXPECT_LT(r.soc_end - 0.6, 2e-4);
  EXPECT_GT(r.fuel_g, r.floor_g);
  EXPECT_GT(r.floor_g, 0.0);
  // The backward pass's cost-to-go and the forward trajectory's fuel agree to the grid's error
  // (large on this coarse grid, where a stage moves the SOC by a fraction of a node).
  EXPECT_NEAR(r.fuel_g, r.cost_to_go_g, 0.05 * r.fuel_g);
  double fuel = 0;
  const auto& bat = car().battery;
  for (const auto& p : r.trajectory) {
    fuel += p.control.fuel_g_s * p.stage.dt_s;
    auto b = bat.state_at(p.soc_start);
    // Within the pack's limits at its SOC, and the SOC advanced as the forward model does.
    EXPECT_LE(p.control.battery_power_w, bat.max_discharge_power_w(b));
    EXPECT_LE(-p.control.battery_power_w, bat.max_charge_power_w(b));
    bat.advance(b, p.stage.dt_s, bat.solve(b, p.control.battery_power_w));
    EXPECT_DOUBLE_EQ(b.soc, p.soc_end);
    EXPECT_GE(p.soc_start, 0.45 - 1e-12);
    EXPECT_LE(p.soc_start, 0.75 + 1e-12);
    // Machines within their torque limits.
    EXPECT_LE(std::abs(p.control.generator_torque_nm), car().generator.max_torque_nm(p.control.generator_speed_rad_s) + 1e-9);
    EXPECT_LE(std::abs(p.control.traction_motor_torque_nm),
              car().traction_motor.max_torque_nm(p.control.traction_motor_speed_rad_s) + 1e-9);
    if (p.control.fuel_on) {
      EXPECT_GE(p.control.engine_speed_rad_s, car().engine.params().idle_speed_rad_s - 1e-9);
      EXPECT_LE(p.control.engine_torque_nm, car().engine.max_torque_nm(p.control.engine_speed_rad_s) + 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(fuel, r.fuel_g);
}

TEST(OptimalDp, OneAndTwoThreadsGiveTheSameResultBitForBit) {
  const auto c = accelerate_cruise_stop();
  SolveOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = solve(car(), c, 0.6, coarse(), one), b = solve(car(), c, 0.6, coarse(), two);
  EXPECT_EQ(a.threads, 1u);
  EXPECT_EQ(b.threads, 2u);
  EXPECT_EQ(a.fuel_g, b.fuel_g);
  EXPECT_EQ(a.soc_end, b.soc_end);
  EXPECT_EQ(a.cost_to_go_g, b.cost_to_go_g);
  ASSERT_EQ(a.cost_to_go_start.size(), b.cost_to_go_start.size());
  for (std::size_t i = 0; i < a.cost_to_go_start.size(); ++i) EXPECT_EQ(a.cost_to_go_start[i], b.cost_to_go_start[i]) << i;
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].soc_end, b.trajectory[k].soc_end) << k;
    EXPECT_EQ(a.trajectory[k].control.battery_power_w, b.trajectory[k].control.battery_power_w) << k;
  }
}

TEST(OptimalDp, PruningDominatedControlsChangesNothing) {
  const auto c = accelerate_cruise_stop();
  SolveOptions all;
  all.prune = false;
  const auto pruned = solve(car(), c, 0.6, coarse()), full = solve(car(), c, 0.6, coarse(), all);
  EXPECT_LT(pruned.mean_kept, 0.5 * full.mean_kept);
  EXPECT_NEAR(pruned.cost_to_go_g, full.cost_to_go_g, 1e-9 * full.cost_to_go_g);
  EXPECT_NEAR(pruned.fuel_g, full.fuel_g, 1e-9 * full.fuel_g);
}

// A fuel cost per engine start (the engine's state joins the SOC): fewer starts, more fuel, and
// still bit for bit on 1 and 2 threads, and exact under pruning.
TEST(OptimalDp, AStartCostMeansFewerStartsAndIsStillExactAndThreadIndependent) {
  const auto c = ece15();
  const auto free = solve(car(), c, 0.6, coarse());
  EXPECT_EQ(free.start_cost_g, 0.0);
  auto g = coarse();
  g.engine_start_g = 1.0;
  SolveOptions one, two, all;
  one.threads = 1;
  two.threads = 2;
  all.prune = false;
  const auto a = solve(car(), c, 0.6, g, one), b = solve(car(), c, 0.6, g, two);
  EXPECT_GT(free.engine_starts, 0);
  EXPECT_LE(a.engine_starts, free.engine_starts);
  EXPECT_GT(a.fuel_g, free.fuel_g);
  EXPECT_DOUBLE_EQ(a.start_cost_g, 1.0 * a.engine_starts);
  EXPECT_LT(a.fuel_g, free.fuel_g + 1.0 * free.engine_starts + 1e-9);  // the free optimum's starts, charged, bound it
  EXPECT_EQ(a.fuel_g, b.fuel_g);
  EXPECT_EQ(a.cost_to_go_start, b.cost_to_go_start);
  EXPECT_GE(a.soc_end, 0.6 - 1e-9);
  // Pruning within each engine state stays exact (a short cycle: the full sets are slow).
  const auto short_cycle = accelerate_cruise_stop();
  const auto p = solve(car(), short_cycle, 0.6, g), f = solve(car(), short_cycle, 0.6, g, all);
  EXPECT_NEAR(p.cost_to_go_g, f.cost_to_go_g, 1e-9 * f.cost_to_go_g);
  EXPECT_NEAR(p.fuel_g, f.fuel_g, 1e-9 * f.fuel_g);
}

// The engine's speed of the stage before in the DP's state (cost.engine_speed_bins): changing it
// between stages, a start and a stop cost the driveline's kinetic energy through the machines.
// On a cruise the free DP time-shares (engine on and off, or two speeds, stage by stage); with
// the changes charged it changes the engine's speed far less often, burns more (from rest to
// rest the driveline's kinetic energy nets to zero, so the losses remain), counts the charge in
// its figure, and stays exact under pruning and bit for bit on 1 and 2 threads.
TEST(OptimalDp, ChargingTheEnginesSpeedChangesStopsTheTimeSharingAndStaysExact) {
  std::vector<double> v;  // to 60 km/h in 12 s, 120 s there, to rest in 10 s, 3 s at rest
  for (int i = 0; i <= 12; ++i) v.push_back(5.0 * i);
  for (int i = 0; i < 120; ++i) v.push_back(60.0);
  for (int i = 1; i <= 10; ++i) v.push_back(60.0 - 6.0 * i);
  for (int i = 0; i < 3; ++i) v.push_back(0.0);
  const auto c = from_kmh("cruise", v);
  const auto free = solve(car(), c, 0.6, coarse());
  EXPECT_EQ(free.inertia_cost_g, 0.0);
  auto g = coarse();
  g.engine_speed_bins = 6;
  g.inertia_efficiency = 0.85;
  SolveOptions one, two, all;
  one.threads = 1;
  two.threads = 2;
  all.prune = false;
  const auto a = solve(car(), c, 0.6, g, one), b = solve(car(), c, 0.6, g, two);
  // Stages whose engine speed differs from the stage before's by more than 300 rpm (a start or a
  // stop included).
  auto changes = [](const Result& r) {
    int n = 0;
    for (std::size_t k = 1; k < r.trajectory.size(); ++k)
      if (std::abs(r.trajectory[k].control.engine_speed_rad_s - r.trajectory[k - 1].control.engine_speed_rad_s) > 300.0 / 9.549)
        ++n;
    return n;
  };
  EXPECT_GT(changes(free), 20);
  EXPECT_LT(changes(a), changes(free) / 4) << changes(a) << " against " << changes(free);
  EXPECT_GT(a.inertia_cost_g, 0.0);
  EXPECT_GT(a.fuel_g, free.fuel_g);
  double fuel = 0;
  for (const auto& p : a.trajectory) fuel += p.control.fuel_g_s * p.stage.dt_s;
  EXPECT_NEAR(a.fuel_g, fuel + a.inertia_cost_g, 1e-9 * a.fuel_g);
  EXPECT_GE(a.soc_end, 0.6 - 1e-9);
  EXPECT_EQ(a.fuel_g, b.fuel_g);
  EXPECT_EQ(a.cost_to_go_start, b.cost_to_go_start);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) EXPECT_EQ(a.trajectory[k].soc_end, b.trajectory[k].soc_end) << k;
  const auto short_cycle = accelerate_cruise_stop();
  const auto p = solve(car(), short_cycle, 0.6, g), f = solve(car(), short_cycle, 0.6, g, all);
  EXPECT_NEAR(p.cost_to_go_g, f.cost_to_go_g, 1e-9 * f.cost_to_go_g);
  EXPECT_NEAR(p.fuel_g, f.fuel_g, 1e-9 * f.fuel_g);
}

// At a constant speed every stage offers the same controls, each a fuel rate f_i and an SOC
// change per stage ds_i. Keeping the SOC over the cruise, the least mean fuel is the lower
// convex hull of (ds, f) at ds = 0: the best pair of controls, one charging and one not,
// mixed in the proportion that nets zero (the engine at an efficient point part of the time,
// electric drive the rest). The DP can only approach it (whole stages, the grid), and never
// beat it; and the hull itself lies above the road load at the engine's best efficiency.
TEST(OptimalDp, ConstantSpeedCruiseMeetsTheConvexHullOfItsControls) {
  const double kmh = 60.0;
  const int seconds = 120;
  const auto c = from_kmh("cruise", std::vector<double>(seconds + 1, kmh));
  const double soc0 = 0.6;
  const auto r = solve(car(), c, soc0, coarse());

  const auto g = coarse();
  ControlSet set(car(), g);
  Stage s;
  s.dt_s = 1.0;
  s.speed_m_s = kmh / 3.6;
  std::vector<Control> controls;
  set.controls(s, controls);
  const auto& bat = car().battery;
  const auto b = bat.state_at(soc0);
  struct P {
    double ds, f;
  };
  std::vector<P> pts;
  for (const auto& u : controls) {
    if (u.battery_power_w > bat.max_discharge_power_w(b) || -u.battery_power_w > bat.max_charge_power_w(b)) continue;
    auto n = b;
    bat.advance(n, 1.0, bat.solve(n, u.battery_power_w));
    pts.push_back({n.soc - soc0, u.fuel_g_s});
  }
  double hull = std::numeric_limits<double>::infinity();
  for (const auto& p : pts) {
    if (p.ds == 0.0) hull = std::min(hull, p.f);
    if (p.ds >= 0.0) continue;
    for (const auto& q : pts)
      if (q.ds > 0.0) hull = std::min(hull, p.f + (q.f - p.f) * (0.0 - p.ds) / (q.ds - p.ds));
  }
  const double per_s = r.fuel_g / seconds;
  EXPECT_GE(per_s, hull * (1.0 - 1e-3));
  EXPECT_LE(per_s, hull * 1.03);
  // The hull above the physical floor: road load and auxiliaries at the best efficiency.
  const auto best = engine_best_point(car().engine);
  const double road_w = components::road_load_power_w(car().body(), kmh / 3.6, 0.0, car().mass_kg());
  const double floor = (road_w + car().body().auxiliary_load_w) / (best.efficiency * car().engine.params().fuel_lhv_j_per_g);
  EXPECT_GT(hull, floor);
  EXPECT_NEAR(r.floor_g / seconds, floor, 1e-9 * floor);
  // Mixing: the optimum alternates the engine on and off, or runs it steadily; either way it ends
  // where it started.
  EXPECT_GE(r.soc_end, soc0 - 1e-9);
  EXPECT_LT(r.soc_end - soc0, 2e-4);
}

// Halving the SOC step moves the bound less and less (ECE-15, coarse engine grid: 29.37 g at
// 0.002, 28.92 g at 0.001, 28.75 g at 0.0005).
TEST(OptimalDp, TheBoundConvergesAsTheSocGridIsRefined) {
  const auto c = ece15();
  std::vector<double> fuel;
  for (double step : {0.002, 0.001, 0.0005}) {
    auto g = coarse();
    g.soc_step = step;
    fuel.push_back(solve(car(), c, 0.6, g).fuel_g);
  }
  EXPECT_LT(std::abs(fuel[2] - fuel[1]), std::abs(fuel[1] - fuel[0]));
  EXPECT_LT(std::abs(fuel[2] - fuel[1]), 0.01 * fuel[2]);
  EXPECT_LT(std::abs(fuel[1] - fuel[0]), 0.03 * fuel[2]);
}

// The rule-based strategy, corrected to zero battery balance, is a feasible strategy of the
// same car: the bound lies below it.
TEST(OptimalDp, TheBoundLiesBelowTheRuleBasedBatteryCorrectedFigure) {
  const auto c = ece15();
  const auto r = solve(car(), c, 0.6, coarse());
  const auto rb = rule_based(spec(), c);
  EXPECT_EQ(rb.engine_temp_c, spec().engine->thermal.thermostat_temp_c);
  EXPECT_LT(r.fuel_l_per_100km, rb.corrected_l_per_100km);
  EXPECT_GT(r.fuel_g, r.floor_g);
  EXPECT_GT(gap_percent(rb.corrected_l_per_100km, r.fuel_l_per_100km), 0.0);
}

}  // namespace
}  // namespace hevsim::optimal
