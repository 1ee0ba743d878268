#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <filesystem>

#include "cycle/drive_cycle.h"
#include "testing/test_files.h"

using namespace hevsim;
namespace ht = hevsim::testing;
using ht::error_of;
using ht::write;

namespace {
std::filesystem::path shipped(const std::string& name) {
  return std::filesystem::path(HEVSIM_TEST_DATA_DIR) / "cycles" / (name + ".csv");
}
}  // namespace

TEST(DriveCycle, ShippedDistancesMatchTheCheckedFigures) {
  // data/cycles/README.md, "Checked figures" (trapezoidal, km) and durations (s).
  struct Case { const char* name; double km; double duration_s; };
  for (const Case c : {Case{"nedc", 11.0132, 1180}, Case{"ece15x4", 4.0583, 780}, Case{"eudc", 6.9549, 400},
                       Case{"ftp75", 17.7694, 1874}, Case{"udds", 11.9902, 1369}, Case{"hwfet", 16.5065, 765},
                       Case{"us06", 12.8876, 600}, Case{"wltc3b", 23.2663, 1800}}) {
    const auto cyc = cycle::load_cycle(shipped(c.name));
    EXPECT_NEAR(cyc.distance_m() / 1000.0, c.km, 0.001) << c.name;
    EXPECT_DOUBLE_EQ(cyc.duration_s(), c.duration_s) << c.name;
    EXPECT_EQ(cyc.name, c.name);
  }
  EXPECT_NEAR(cycle::load_cycle(shipped("nedc")).max_speed_m_s() * 3.6, 120.0, 1e-9);
}

TEST(DriveCycle, InterpolatesSpeedAndAcceleration) {
  // ECE-15 start: (11 s, 0) to (15 s, 15 km/h).
  const auto c = cycle::load_cycle(shipped("nedc"));
  EXPECT_DOUBLE_EQ(c.speed_at(13.0), 7.5 / 3.6);
  EXPECT_NEAR(c.speed_at(12.5), 5.625 / 3.6, 1e-12);
  EXPECT_NEAR(c.accel_at(12.5), 15.0 / 3.6 / 4.0, 1e-12);
  EXPECT_NEAR(c.accel_at(11.0), 15.0 / 3.6 / 4.0, 1e-12);  // a node belongs to the segment after it
  EXPECT_EQ(c.accel_at(5.0), 0.0);
  EXPECT_EQ(c.accel_at(2000.0), 0.0);
  EXPECT_EQ(c.speed_at(-1.0), 0.0);
  EXPECT_EQ(c.grade_at(100.0), 0.0);
}

TEST(DriveCycle, ResampleKeepsTheTrace) {
  const auto c = cycle::load_cycle(shipped("ece15x4"));
  const auto half = c.resample(0.5);
  EXPECT_EQ(half.time_s.size(), 1561u);
  EXPECT_NEAR(half.distance_m(), c.distance_m(), 1e-6);  // all nodes kept: same trapezoids
  EXPECT_DOUBLE_EQ(half.speed_at(12.5), c.speed_at(12.5));
  const auto odd = c.resample(0.7);
  EXPECT_DOUBLE_EQ(odd.time_s.back(), 780.0);
  EXPECT_NEAR(odd.time_s[odd.time_s.size() - 2], 1114 * 0.7, 1e-9);
  EXPECT_NE(error_of([&] { c.resample(0.0); }), "");
}

TEST(DriveCycle, GradeColumnIsReadAsAFraction) {
  const auto f = write("hill.csv", "time_s,speed_kmh,grade_percent\n0,0,0\n10,36,5\n20,36,5\n");
  const auto c = cycle::load_cycle(f);
  EXPECT_DOUBLE_EQ(c.grade_at(15.0), 0.05);
  EXPECT_DOUBLE_EQ(c.grade_at(5.0), 0.025);
  EXPECT_DOUBLE_EQ(c.distance_m(), 50.0 + 100.0);
}

TEST(DriveCycle, BadFilesGiveThePreciseMessage) {
  const auto dir = ht::temp_dir();
  EXPECT_EQ(error_of([&] { cycle::load_cycle(dir / "none.csv"); }),
            (dir / "none.csv").string() + ": cannot open the file (expected an existing, readable CSV file)");
  auto f = write("c.csv", "time_s,speed_mph\n0,0\n1,2\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }),
            f.string() + ":1: speed_kmh: missing column (expected a column named \"speed_kmh\", found time_s, speed_mph)");
  write("c.csv", "time_s,speed_kmh\n0,0\n2,5\n2,6\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }),
            f.string() + ":4: time_s: expected strictly increasing times, found 2.000000 after 2.000000");
  write("c.csv", "time_s,speed_kmh\n0,0\n1,nan\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }), f.string() + ":3: column 2 (speed_kmh): expected a finite number written as a plain decimal (like 12.5, -3 or 1.2e-3), found \"nan\"");
  write("c.csv", "time_s,speed_kmh\n0,0\n1,\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }), f.string() + ":3: column 2 (speed_kmh): expected a number, found an empty cell");
  write("c.csv", "time_s,speed_kmh\n0,0\n1,-3\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }), f.string() + ":3: speed_kmh: expected a speed >= 0, found -3.000000");
  write("c.csv", "time_s,speed_kmh\n1,0\n2,3\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }), f.string() + ":2: time_s: expected the cycle to start at 0 s, found 1.000000");
  write("c.csv", "time_s,speed_kmh\n0,0\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }), f.string() + ":2: expected at least 2 rows, found 1");
  write("c.csv", "time_s,speed_kmh,slope\n0,0,0\n1,1,0\n");
  EXPECT_EQ(error_of([&] { cycle::load_cycle(f); }),
            f.string() + ":1: slope: unknown column (expected time_s, speed_kmh and optionally grade_percent)");
}

// The step loop's lookups give the cycle's own values bit for bit: at the samples, between
// them, before the start and past the end, on a cycle with a grade trace and on a level one.
TEST(TraceLookup, SameValuesAsTheCycle) {
  const auto level = cycle::load_cycle(shipped("ftp75"));
  cycle::DriveCycle graded = level;
  graded.grade.resize(graded.time_s.size());
  for (std::size_t i = 0; i < graded.grade.size(); ++i) graded.grade[i] = 0.01 * std::sin(0.01 * static_cast<double>(i));
  for (const cycle::DriveCycle* c : std::initializer_list<const cycle::DriveCycle*>{&level, &graded}) {
    cycle::TraceLookup lookup(*c);
    for (double t = -3.0; t <= c->duration_s() + 3.0; t += 0.0173) {
      ASSERT_EQ(lookup.speed_at(t), c->speed_at(t)) << t;
      ASSERT_EQ(lookup.accel_at(t), c->accel_at(t)) << t;
      ASSERT_EQ(lookup.grade_at(t), c->grade_at(t)) << t;
      const auto p = lookup.point_at(t);  // the three at once
      ASSERT_EQ(p.speed_m_s, c->speed_at(t)) << t;
      ASSERT_EQ(p.accel_m_s2, c->accel_at(t)) << t;
      ASSERT_EQ(p.grade, c->grade_at(t)) << t;
    }
    for (double t : c->time_s) {
      ASSERT_EQ(lookup.speed_at(t), c->speed_at(t)) << t;
      ASSERT_EQ(lookup.accel_at(t), c->accel_at(t)) << t;
      const auto p = lookup.point_at(t);
      ASSERT_EQ(p.speed_m_s, c->speed_at(t)) << t;
      ASSERT_EQ(p.accel_m_s2, c->accel_at(t)) << t;
      ASSERT_EQ(p.grade, c->grade_at(t)) << t;
    }
  }
  EXPECT_NE(cycle::TraceLookup(graded).grade_at(500.5), 0.0);
}
