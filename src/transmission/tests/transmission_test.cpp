// Physics of the general planetary solver applied to the shipped Pergear data.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <vector>

#include "numerics/units.h"
#include "transmission/figures.h"
#include "transmission/transmission.h"

using namespace hevsim::transmission;
using Eigen::Index;

// --- allocation counter: every heap allocation of the process goes through malloc -------
#if !defined(__SANITIZE_ADDRESS__)
extern "C" void* __libc_malloc(std::size_t);
namespace {
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting{false};
}  // namespace
extern "C" void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
#define HEVSIM_COUNT_MALLOC 1
#endif

namespace {

const std::string kPergear = std::string(HEVSIM_TEST_DATA_DIR) + "/vehicles/reference-hev/pergear.toml";
constexpr double kMass = 1700.0, kRadius = 0.316;

// The simulation's set-up: component inertias added per member.
Transmission make_pergear(bool drag = true) {
  Transmission t = Transmission::load(kPergear);
  t.add_external_inertia(t.role_index(Role::engine), 0.20);
  t.add_external_inertia(t.role_index(Role::generator), 0.035);
  t.add_external_inertia(t.role_index(Role::traction_motor), 0.035);
  t.add_external_inertia(t.role_index(Role::wheels), kMass * kRadius * kRadius + 3.6);
  t.set_drag_enabled(drag);
  return t;
}

MemberVector torques(const Transmission& t, std::mt19937& rng, double scale = 200.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MemberVector tau(static_cast<Index>(t.member_count()));
  for (Index i = 0; i < tau.size(); ++i) tau[i] = scale * u(rng);
  tau[static_cast<Index>(t.wheels())] *= 10.0;  // road load and traction are larger at the wheels
  return tau;
}

// Random speeds consistent with a mode: random free coordinates, engine >= 0.
TransmissionState random_state(const Transmission& t, std::size_t mode, bool held, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto& T = t.kinematic_map(mode, held);
  DofVector q(T.cols());
  for (Index k = 0; k < q.size(); ++k) q[k] = std::copysign(30.0 + 70.0 * std::abs(u(rng)), u(rng));
  const auto free = t.free_coordinates(mode, held);
  for (Index k = 0; k < q.size(); ++k)
    if (free[static_cast<std::size_t>(k)] == t.engine()) q[k] = 150.0 + 250.0 * (1.0 + u(rng));  // well above zero
  MemberVector w = T * q;
  if (w[static_cast<Index>(t.engine())] < 0.0) w = -w;  // a mode with the engine not free (mode 3)
  return t.make_state(mode, held, w);
}

}  // namespace

TEST(Pergear, KinematicMapsSatisfyEveryConstraint) {
  const auto t = make_pergear();
  for (std::size_t m = 0; m < t.mode_count(); ++m)
    for (bool held : {false, true}) {
      const auto& A = t.constraint_matrix(m, held);
      const auto& T = t.kinematic_map(m, held);
      EXPECT_EQ(static_cast<std::size_t>(A.rows()) + t.degrees_of_freedom(m, held), t.member_count());
      if (T.cols() > 0) {
        EXPECT_LT((A * T).cwiseAbs().maxCoeff(), 1e-12) << m;
      }
      const auto free = t.free_coordinates(m, held);
      for (std::size_t k = 0; k < free.size(); ++k) EXPECT_EQ(T(static_cast<Index>(free[k]), static_cast<Index>(k)), 1.0);
      EXPECT_EQ(t.constraint_labels(m, held).size(), static_cast<std::size_t>(A.rows()));
    }
  // The design note's degrees of freedom: 2, 2, 1; electric (engine held) 1, 1.
  EXPECT_EQ(t.degrees_of_freedom(t.mode_index("mode_1")), 2u);
  EXPECT_EQ(t.degrees_of_freedom(t.mode_index("mode_2")), 2u);
  EXPECT_EQ(t.degrees_of_freedom(t.mode_index("mode_3")), 1u);
  EXPECT_EQ(t.degrees_of_freedom(t.mode_index("mode_1"), true), 1u);
  EXPECT_EQ(t.degrees_of_freedom(t.mode_index("mode_2"), true), 1u);
  // Willis of set A by hand on a mode-1 state: Z1 w1 + Z6 w6 = (Z1 + Z6) w3.
  const auto w = t.speeds_at(t.mode_index("mode_1"), 40.0, 200.0);
  const auto i = [&](const char* n) { return w[static_cast<Index>(t.member_index(n))]; };
  EXPECT_NEAR(80 * i("ice") + 30 * i("pg"), 110 * i("m3"), 1e-9);
  EXPECT_NEAR(32 * i("m2") + 72 * i("m3"), 104 * i("ice"), 1e-9);
  EXPECT_NEAR(i("lay"), -43.0 / 47.0 * i("m3"), 1e-9);
  EXPECT_NEAR(i("wheels"), -18.0 / 55.0 * i("lay"), 1e-9);
  EXPECT_NEAR(i("z22"), 17.0 / 26.0 * i("tm"), 1e-9);
  EXPECT_DOUBLE_EQ(i("z71"), i("lay"));  // C71 engaged in mode 1
}

TEST(Pergear, DerivedFiguresMatchTheDesignNote) {
  const auto t = make_pergear();
  const auto f = derived_figures(t, {kRadius, 4000.0, 100.0});
  EXPECT_NEAR(figure(f, "itot_shift_1_2"), 0.21776, 1e-4);
  EXPECT_NEAR(figure(f, "itot_shift_1_2"), 0.21776, 5e-6);  // printed digits
  EXPECT_NEAR(figure(f, "itot_lockup"), 0.43250, 5e-6);
  EXPECT_NEAR(figure(f, "itot_sync_2_3"), 0.43250, 5e-6);
  EXPECT_NEAR(figure(f, "itot_sync_1_2"), 0.21776, 1e-4);  // within the tooth-count slip of C22
  EXPECT_NEAR(figure(f, "g"), 0.29942, 5e-6);
  EXPECT_NEAR(figure(f, "tm_to_wheel_ratio_mode_1"), 11.32, 5e-3);
  EXPECT_NEAR(100.0 * figure(f, "c22_slip_at_pg_standstill"), -0.09, 5e-3);
  EXPECT_NEAR(figure(f, "tm_over_member2_mode_2"), 1.529, 5e-4);
  EXPECT_NEAR(figure(f, "pg_over_ice_at_standstill"), -2.667, 5e-4);
  EXPECT_NEAR(figure(f, "pg_over_ice_mode_3"), 2.630, 5e-4);
  EXPECT_NEAR(figure(f, "vehicle_speed_at_shift_1_2_kmh"), 104.0, 0.5);
  EXPECT_NEAR(figure(f, "engine_speed_mode_3_rpm"), 1941.0, 0.5);
}

TEST(Pergear, SpeedRatioDiagramHasTheAsymptotesOfFig33) {
  const auto t = make_pergear();
  const auto d = speed_ratio_diagram(t);
  ASSERT_EQ(d.size(), 4u);  // and mode_1_2, the 1-2 shift's overlap: one point, its fixed ratio
  EXPECT_NEAR(d[0].asymptote_itot, 0.21776, 5e-6);  // mode 1: Ivar -> inf at w6 = 0
  EXPECT_GT(d[0].points.size(), 100u);
  EXPECT_TRUE(std::isfinite(d[0].electric_ivar));
  ASSERT_EQ(d[2].points.size(), 1u);  // mode 3: one point, TM at rest
  EXPECT_NEAR(d[2].points[0].itot, 0.43250, 5e-6);
  EXPECT_DOUBLE_EQ(d[2].points[0].ivar, 0.0);
  ASSERT_EQ(d[3].points.size(), 1u);
  EXPECT_NEAR(d[3].points[0].itot, t.synchronous_itot(0, 1), 1e-12);
  for (const auto& s : d)
    for (const auto& p : s.points) {
      // Each point is a consistent state: recompute Ivar from the solver.
      if (t.degrees_of_freedom(t.mode_index(s.mode)) == 1) continue;  // fixed ratios: their one point
      const auto w = t.speeds_at(t.mode_index(s.mode), p.itot, 1.0);
      EXPECT_NEAR(p.ivar, w[static_cast<Index>(t.role_index(Role::traction_motor))] /
                              w[static_cast<Index>(t.role_index(Role::generator))], 1e-9);
    }
}

// Power in = d(kinetic energy)/dt + drag losses, every mode and engine state.
void check_energy(bool drag) {
  const auto t = make_pergear(drag);
  std::mt19937 rng(drag ? 7 : 11);
  int held_steps = 0, free_steps = 0;
  for (std::size_t m = 0; m < t.mode_count(); ++m)
    for (bool held : {false, true}) {
      if (held && t.degrees_of_freedom(m, true) == 0) continue;  // mode 3 with the engine held: all at rest
      for (int k = 0; k < 300; ++k) {
        auto s = random_state(t, m, held, rng);
        auto tau = torques(t, rng);
        if (held) tau[static_cast<Index>(t.engine())] = -2500.0;  // keeps the one-way clutch loaded (mostly)
        const auto s0 = s;
        const double dt = 1e-3;
        const auto r = t.advance(s, tau, dt);
        ASSERT_EQ(r.substeps, 1);
        ASSERT_EQ(r.engine_released, held && !s.engine_held);
        (s.engine_held ? held_steps : free_steps)++;
        // Instantaneous balance at the start of the step, from the accelerations.
        const auto& J = t.inertia_kgm2();
        const auto& w0 = s0.speed_rad_s;
        const double p_kin = w0.dot(J.cwiseProduct(r.acceleration_rad_s2));
        const double p_in = tau.dot(w0), p_drag = r.drag_nm.dot(w0);
        const double scale = std::abs(p_in) + std::abs(p_drag) + std::abs(p_kin);
        EXPECT_LT(std::abs(p_in + p_drag - p_kin) / scale, 1e-9) << "mode " << m << " held " << held;
        // Newton per member with the reported constraint torques; constraints do no work.
        const MemberVector residual = J.cwiseProduct(r.acceleration_rad_s2) - tau - r.drag_nm - r.constraint_nm;
        EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9 * (1.0 + tau.cwiseAbs().maxCoeff()));
        EXPECT_LT(std::abs(r.constraint_nm.dot(w0)) / scale, 1e-9);
        // Over the step: dKE = (P_in - P_drag) dt.
        const double dke = t.kinetic_energy_j(s) - t.kinetic_energy_j(s0);
        EXPECT_NEAR(dke, r.kinetic_energy_change_j, 1e-9 * std::abs(dke) + 1e-12);
        const double e_terms = (std::abs(r.power_in_w) + std::abs(r.drag_loss_w)) * dt;
        EXPECT_LT(std::abs(dke - (r.power_in_w - r.drag_loss_w) * dt) / e_terms, 1e-9);
        if (drag) {
          // The drag loss reported is exactly the drag torques' power at mid-step speeds.
          const MemberVector wmid = 0.5 * (s0.speed_rad_s + s.speed_rad_s);
          EXPECT_NEAR(r.drag_loss_w, -r.drag_nm.dot(wmid), 1e-12 * (1.0 + std::abs(r.drag_loss_w)));
          EXPECT_GE(r.drag_loss_w, 0.0);
        } else {
          EXPECT_EQ(r.drag_loss_w, 0.0);
        }
        if (s.engine_held) {
          EXPECT_GE(r.reaction_nm[static_cast<Index>(t.element_index("F1"))], 0.0);
        }
      }
    }
  EXPECT_GT(held_steps, 500);
  EXPECT_GT(free_steps, 800);
}
TEST(Pergear, EnergyBalanceWithoutDrag) { check_energy(false); }
TEST(Pergear, EnergyBalanceWithDrag) { check_energy(true); }

TEST(Pergear, StepForTheSimulationIsTheFullStepBitForBit) {
  // The step loop asks for the powers only (no reactions, no kinetic-energy or input-power
  // check): the motion and the losses must be exactly those of the full step, in every mode,
  // engine free or held, braked or not.
  const Transmission t = make_pergear(true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0;
  for (std::size_t m = 0; m < t.mode_count(); ++m)
    for (int held = 0; held < 2; ++held) {
      if (held && t.degrees_of_freedom(m, true) == t.degrees_of_freedom(m, false)) continue;
      for (int k = 0; k < 200; ++k) {
        TransmissionState full = random_state(t, m, held == 1, rng), lean = full;
        MemberVector tau = torques(t, rng);
        if (held) tau[static_cast<Index>(t.engine())] = -2500.0 * u(rng);
        const double brake = k % 3 == 0 ? 3000.0 * u(rng) : 0.0;
        for (int step = 0; step < 5; ++step) {
          StepResult a, b;
          t.advance(full, tau, 0.01, brake, a, StepDetail::reactions);
          t.advance(lean, tau, 0.01, brake, b, StepDetail::powers);
          ASSERT_EQ(full.engine_held, lean.engine_held);
          for (Index i = 0; i < full.speed_rad_s.size(); ++i) {
            ASSERT_EQ(full.speed_rad_s[i], lean.speed_rad_s[i]) << "mode " << m << " member " << i;
            ASSERT_EQ(a.acceleration_rad_s2[i], b.acceleration_rad_s2[i]);
            ASSERT_EQ(a.drag_nm[i], b.drag_nm[i]);
          }
          EXPECT_EQ(b.power_in_w, 0.0);
          ASSERT_EQ(a.drag_loss_w, b.drag_loss_w);
          ASSERT_EQ(a.brake_loss_w, b.brake_loss_w);
          ASSERT_EQ(a.wheel_brake_nm, b.wheel_brake_nm);
          ASSERT_EQ(a.substeps, b.substeps);
          EXPECT_EQ(b.reaction_nm.size(), 0);
          EXPECT_EQ(b.kinetic_energy_change_j, 0.0);
          ++compared;
        }
      }
    }
  EXPECT_GE(compared, 4000);
}

TEST(Pergear, DragOpposesMotionAndIsSmoothAtRest) {
  const auto t = make_pergear(true);
  const auto mode = t.mode_index("mode_1");
  auto s = t.state_at(mode, 80.0, 200.0);
  const auto r = t.advance(s, MemberVector::Zero(static_cast<Index>(t.member_count())), 1e-3);
  const auto lay = static_cast<Index>(t.member_index("lay"));
  const double w = t.speeds_at(mode, 80.0, 200.0)[lay];
  EXPECT_NEAR(r.drag_nm[lay], -std::copysign(1.5 + 0.002 * std::abs(w), w) * std::tanh(std::abs(w) / 2.0), 1e-12);
  auto rest = t.state_at(mode, 0.0, 0.0);
  const auto r0 = t.advance(rest, MemberVector::Zero(static_cast<Index>(t.member_count())), 1e-3);
  EXPECT_EQ(r0.drag_nm.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(rest.speed_rad_s.cwiseAbs().maxCoeff(), 0.0);  // no creep at rest
}

// Reaction torques by hand (design note): mode 1, M1 = M6 * Z1/Z6, member 2 carries none;
// mode 2, the TM torque reaches the ICE shaft with (Z22/Z8) * (Z2+Z3)/Z2 (so the engine
// torque that balances it is minus that), member 2 and Z22 turn the same way.
TEST(Pergear, SteadyStateTorqueRelationsByHand) {
  const auto t = make_pergear(false);
  const auto n = static_cast<Index>(t.member_count());
  const auto ice = static_cast<Index>(t.engine()), pg = static_cast<Index>(t.role_index(Role::generator));
  const auto tm = static_cast<Index>(t.role_index(Role::traction_motor)), out = static_cast<Index>(t.wheels());
  auto balance = [&](std::size_t mode, Index given, double value, Index u1, Index u2) {
    // Torques on u1 and u2 such that the generalized forces vanish: T' tau = 0.
    const auto& T = t.kinematic_map(mode);
    Eigen::Matrix2d S;
    S.col(0) = T.row(u1).transpose();
    S.col(1) = T.row(u2).transpose();
    const Eigen::Vector2d x = S.partialPivLu().solve(-T.row(given).transpose() * value);
    MemberVector tau = MemberVector::Zero(n);
    tau[given] = value;
    tau[u1] = x[0];
    tau[u2] = x[1];
    return tau;
  };
  {
    const auto m1 = t.mode_index("mode_1");
    const MemberVector tau = balance(m1, ice, 150.0, pg, out);
    EXPECT_NEAR(tau[ice], tau[pg] * 80.0 / 30.0, 1e-9);  // M1 = M6 Z1/Z6
    auto s = t.state_at(m1, 30.0, 150.0);
    const auto r = t.advance(s, tau, 1e-3);
    EXPECT_LT(r.acceleration_rad_s2.cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(r.reaction_nm[static_cast<Index>(t.element_index("set_b"))], 0.0, 1e-9);  // F1 = F2 = 0
    EXPECT_NEAR(r.reaction_nm[static_cast<Index>(t.element_index("set_a"))], -tau[pg], 1e-9);  // on the sun
    EXPECT_NEAR(r.reaction_nm[static_cast<Index>(t.element_index("C22"))], 0.0, 0.0);         // not engaged
  }
  {
    const auto m2 = t.mode_index("mode_2");
    const MemberVector tau = balance(m2, tm, 50.0, ice, out);
    EXPECT_NEAR(tau[pg], 0.0, 0.0);
    EXPECT_NEAR(tau[ice], -50.0 * (26.0 / 17.0) * (104.0 / 32.0), 1e-9);
    auto s = t.state_at(m2, 60.0, 150.0);
    const auto r = t.advance(s, tau, 1e-3);
    EXPECT_LT(r.acceleration_rad_s2.cwiseAbs().maxCoeff(), 1e-9);
    // C22 passes the TM torque times Z22/Z8 (through the idler Z71) into member 2.
    EXPECT_NEAR(r.reaction_nm[static_cast<Index>(t.element_index("C22"))], 50.0 * 26.0 / 17.0, 1e-9);
    EXPECT_NEAR(r.reaction_nm[static_cast<Index>(t.element_index("set_a"))], 0.0, 1e-9);
  }
}

TEST(Pergear, ShiftsAtTheSynchronousPointsKeepEverySpeed) {
  const auto t = make_pergear();
  const auto m1 = t.mode_index("mode_1"), m2 = t.mode_index("mode_2"), m3 = t.mode_index("mode_3");
  const double we = 300.0;
  auto s = t.state_at(m1, t.synchronous_itot(m1, m2) * we, we);
  const auto w_before = s.speed_rad_s;
  const auto probe = t.synchronous_slip(s, m2);
  ASSERT_EQ(probe.count, 1u);
  EXPECT_EQ(t.clutches()[probe.engaged[0].clutch].name, "C22");
  EXPECT_LT(std::abs(probe.engaged[0].slip_rad_s), 1e-9);
  const auto r12 = t.shift(s, m2);
  ASSERT_TRUE(r12.ok);
  EXPECT_EQ(s.mode, m2);
  for (Index i = 0; i < w_before.size(); ++i)
    EXPECT_LE(std::abs(s.speed_rad_s[i] - w_before[i]), 1e-9 * std::abs(w_before[i]) + 1e-12) << i;
  // Drive on in mode 2 to the 2->3 synchronous point, then lock up.
  auto s2 = t.state_at(m2, t.synchronous_itot(m2, m3) * we, we);
  EXPECT_NEAR(s2.speed_rad_s[static_cast<Index>(t.role_index(Role::traction_motor))], 0.0, 1e-9);
  const auto w2 = s2.speed_rad_s;
  const auto r23 = t.shift(s2, m3);
  ASSERT_TRUE(r23.ok);
  for (Index i = 0; i < w2.size(); ++i) EXPECT_LE(std::abs(s2.speed_rad_s[i] - w2[i]), 1e-9 * std::abs(w2[i]) + 1e-12) << i;
  // The nominal 1->2 point (PG at rest) is within the tolerance: C22 slips -0.09 %.
  auto s3 = t.state_at(m1, t.itot_at_rest(m1, t.role_index(Role::generator)) * we, we);
  const auto r = t.shift(s3, m2);
  EXPECT_TRUE(r.ok);
  EXPECT_NEAR(100.0 * r.engaged[0].relative, -0.09, 5e-3);
  EXPECT_GE(r.kinetic_energy_loss_j, 0.0);
  // Far from synchronous: refused, state unchanged.
  auto s4 = t.state_at(m1, 0.10 * we, we);
  const auto w4 = s4.speed_rad_s;
  EXPECT_FALSE(t.shift(s4, m2).ok);
  EXPECT_EQ(s4.mode, m1);
  EXPECT_EQ(s4.speed_rad_s, w4);
  // Leaving lock-up engages nothing: always allowed, speeds unchanged.
  auto s5 = t.state_at(m3, t.member_ratio(m3, t.wheels(), t.engine()) * we, we);
  const auto w5 = s5.speed_rad_s;
  EXPECT_TRUE(t.shift(s5, m2).ok);
  EXPECT_LT((s5.speed_rad_s - w5).cwiseAbs().maxCoeff(), 1e-12 * we);
}

TEST(Pergear, OneWayClutchNeverLetsTheEngineTurnBackwards) {
  const auto t = make_pergear();
  const auto n = static_cast<Index>(t.member_count());
  const auto ice = static_cast<Index>(t.engine()), pg = static_cast<Index>(t.role_index(Role::generator));
  const auto out = static_cast<Index>(t.wheels());
  const auto f1 = static_cast<Index>(t.element_index("F1"));
  for (const char* mode : {"mode_1", "mode_2"}) {
    const auto m = t.mode_index(mode);
    auto s = t.state_at(m, 20.0, 60.0);
    // Engine friction and a motoring PG on the sun turn the ring (the ICE) backwards.
    MemberVector tau = MemberVector::Zero(n);
    tau[ice] = -30.0;
    tau[pg] = 80.0;
    bool caught = false;
    double wheels_prev = s.speed_rad_s[out];
    for (int k = 0; k < 5000; ++k) {
      const auto r = t.advance(s, tau, 1e-3);
      ASSERT_GE(s.speed_rad_s[ice], 0.0) << mode << " step " << k;
      // The mean speeds carry the step's input power, also on a step split at the catch.
      EXPECT_NEAR(tau.dot(r.mean_speed_rad_s), r.power_in_w, 1e-9 * std::max(1.0, std::abs(r.power_in_w)));
      if (r.engine_caught) {
        caught = true;
        // The catch happens at w_engine = 0: no jump in the other speeds.
        EXPECT_LT(r.impact_loss_j, 1e-9);
        EXPECT_LT(std::abs(s.speed_rad_s[out] - wheels_prev), 1.0);
      }
      if (s.engine_held) {
        EXPECT_EQ(s.speed_rad_s[ice], 0.0);
        EXPECT_GE(r.reaction_nm[f1], 0.0);
      }
      wheels_prev = s.speed_rad_s[out];
    }
    EXPECT_TRUE(caught) << mode;
    EXPECT_TRUE(s.engine_held) << mode;
    // Torques that turn the engine forwards release it.
    tau[pg] = 0.0;
    tau[ice] = 100.0;
    const auto r = t.advance(s, tau, 1e-3);
    EXPECT_TRUE(r.engine_released);
    EXPECT_FALSE(s.engine_held);
    for (int k = 0; k < 100; ++k) t.advance(s, tau, 1e-3);
    EXPECT_GT(s.speed_rad_s[ice], 1.0) << mode;
  }
}

TEST(Pergear, FrictionBrakeStopsAndHoldsTheCarAndReleases) {
  const auto t = make_pergear();
  const auto n = static_cast<Index>(t.member_count());
  const auto out = static_cast<Index>(t.wheels());
  const auto m1 = t.mode_index("mode_1");
  auto s = t.state_at(m1, 3.0, 0.0);  // electric mode 1, about 3.4 km/h
  ASSERT_TRUE(s.engine_held);
  MemberVector tau = MemberVector::Zero(n);
  int steps_to_stop = -1;
  for (int k = 0; k < 3000; ++k) {
    const auto r = t.advance(s, tau, 1e-3, 2500.0);
    ASSERT_GE(s.speed_rad_s[out], 0.0) << k;  // the brake never reverses the car
    EXPECT_GE(r.brake_loss_w, 0.0);
    if (steps_to_stop < 0 && s.speed_rad_s[out] == 0.0) steps_to_stop = k;
  }
  ASSERT_GE(steps_to_stop, 0);
  EXPECT_EQ(s.speed_rad_s.cwiseAbs().maxCoeff(), 0.0);  // at exactly zero, all members
  // A backward pull (grade) within the brake's capacity: held, the brake reacts it.
  tau[out] = -1200.0;
  for (int k = 0; k < 1000; ++k) {
    const auto r = t.advance(s, tau, 1e-3, 2500.0);
    ASSERT_EQ(s.speed_rad_s[out], 0.0);
    ASSERT_TRUE(r.wheels_held);
    EXPECT_NEAR(r.wheel_brake_nm, 1200.0, 1e-6);
  }
  // Beyond the capacity the brake slips (the car rolls back because of the grade), with
  // the brake torque opposing the motion.
  const auto r_slip = t.advance(s, tau, 1e-3, 800.0);
  EXPECT_LT(s.speed_rad_s[out], 0.0);
  EXPECT_DOUBLE_EQ(r_slip.wheel_brake_nm, 800.0);
  // Release: no brake, forward traction from the TM.
  s = t.state_at(m1, 0.0, 0.0);
  tau.setZero();
  tau[static_cast<Index>(t.role_index(Role::traction_motor))] = 100.0;
  t.advance(s, tau, 1e-3, 0.0);
  EXPECT_GT(s.speed_rad_s[out], 0.0);
  // Brake request larger than the drive: held at zero; smaller: moves forward.
  s = t.state_at(m1, 0.0, 0.0);
  for (int k = 0; k < 100; ++k) t.advance(s, tau, 1e-3, 2000.0);
  EXPECT_EQ(s.speed_rad_s[out], 0.0);
  for (int k = 0; k < 100; ++k) t.advance(s, tau, 1e-3, 200.0);
  EXPECT_GT(s.speed_rad_s[out], 0.0);
}

#ifdef HEVSIM_COUNT_MALLOC
TEST(Pergear, AdvanceAndSlipQueriesDoNotAllocate) {
  const auto t = make_pergear();
  std::mt19937 rng(3);
  auto s = random_state(t, t.mode_index("mode_2"), false, rng);
  const auto tau = torques(t, rng);
  g_mallocs = 0;
  g_counting = true;
  auto* probe = new std::vector<double>(100);  // the counter works: this allocates
  g_counting = false;
  EXPECT_GT(g_mallocs.load(), 0);
  delete probe;
  g_mallocs = 0;
  g_counting = true;
  for (int k = 0; k < 100; ++k) {
    const auto r = t.advance(s, tau, 1e-3, 10.0);
    const auto slip = t.synchronous_slip(s, t.mode_index("mode_3"));
    (void)r;
    (void)slip;
  }
  g_counting = false;
  EXPECT_EQ(g_mallocs.load(), 0);
}
#endif
