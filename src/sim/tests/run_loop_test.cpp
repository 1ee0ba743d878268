// The run loop (sim/run_loop.h) on a stand-in simulation: the step plan, what the target and
// the observer see, and the observer's stop.
#include "sim/run_loop.h"

#include <gtest/gtest.h>

#include <vector>

namespace {

using namespace hevsim;

// Integrates v' = pedal - brake and records every step it is given.
struct PointMass {
  double v = 0.0;
  std::vector<double> steps, grades;
  void step(const driver::DriverCommand& c, double grade, double h) {
    v += (c.pedal - c.brake) * h;
    steps.push_back(h);
    grades.push_back(grade);
  }
  double speed_m_s() const { return v; }
};

TEST(RunLoop, CoveringPlanTakesFullStepsAndExactPlanCutsTheLastAtTheDuration) {
  auto full = [](const PointMass&, const sim::StepTime&) { return sim::RoadInput{{1.0, 0.0, 0.0}, 0.0}; };
  auto on = [](const PointMass&, const sim::StepTime&) { return sim::LoopControl::proceed; };
  PointMass a, b;
  EXPECT_EQ(sim::run_loop(a, full, on, sim::StepPlan::covering(1.005, 0.01)), 101);
  ASSERT_EQ(a.steps.size(), 101u);
  EXPECT_EQ(a.steps.back(), 0.01);
  EXPECT_EQ(sim::run_loop(b, full, on, sim::StepPlan::exactly(1.005, 0.01)), 101);
  ASSERT_EQ(b.steps.size(), 101u);
  EXPECT_NEAR(b.steps.back(), 0.005, 1e-12);
  EXPECT_NEAR(b.v, 1.005, 1e-12);
  // A whole number of steps: no extra, no short step.
  PointMass c;
  EXPECT_EQ(sim::run_loop(c, full, on, sim::StepPlan::exactly(1.0, 0.01)), 100);
  EXPECT_NEAR(c.steps.back(), 0.01, 1e-12);
}

TEST(RunLoop, TargetSeesTheStateBeforeTheStepAndObserverAfterItAndCanStop) {
  std::vector<double> before, after;
  std::vector<long> ks;
  auto target = [&](const PointMass& s, const sim::StepTime& st) {
    before.push_back(s.speed_m_s());
    EXPECT_DOUBLE_EQ(st.t_s, static_cast<double>(st.k) * 0.1);  // the start time is k dt
    return sim::RoadInput{{1.0, 0.0, 0.0}, 0.05};
  };
  auto observer = [&](const PointMass& s, const sim::StepTime& st) {
    after.push_back(s.speed_m_s());
    ks.push_back(st.k);
    return s.speed_m_s() >= 0.5 - 1e-12 ? sim::LoopControl::stop : sim::LoopControl::proceed;
  };
  PointMass m;
  const long n = sim::run_loop(m, target, observer, sim::StepPlan::covering(10.0, 0.1));
  EXPECT_EQ(n, 5);  // 0.1 per step, stopped at 0.5
  EXPECT_EQ(m.steps.size(), 5u);
  EXPECT_EQ(ks, (std::vector<long>{0, 1, 2, 3, 4}));
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_NEAR(after[i] - before[i], 0.1, 1e-12);
  for (double g : m.grades) EXPECT_EQ(g, 0.05);
  // An empty plan takes no step.
  PointMass idle;
  EXPECT_EQ(sim::run_loop(idle, target, observer, sim::StepPlan{}), 0);
  EXPECT_TRUE(idle.steps.empty());
}

}  // namespace
