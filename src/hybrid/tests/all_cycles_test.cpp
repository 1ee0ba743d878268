// Every shipped drive cycle on the reference hybrid from start SOCs 0.3 ... 0.8 (issue 18): no
// engine stall (a stop within the calibration's minimum run time of its start) and no traction
// reversal while the accelerator is pressed and the brake released, as the run loop's
// drivability meter counts them (src/sim/drivability.h). Low start SOCs keep the engine running
// and charging at low speed, where the split meets the battery's set point through a motor that
// barely turns, and make the SOCogram shift the car between modes 2 and 1 under the pedal; at
// SOC 0.6 and above the engine mostly stops near standstill and neither is exercised.
//
// A run takes 0.1 ... 0.4 s in a Release build (48 of them) and 10 ... 20 times longer under
// the sanitizers (scripts/test.sh's build-asan): there the matrix is cut to SOCs 0.3 and 0.5,
// at which every cycle that had the defects showed them (the sanitizers look for memory and
// undefined-behaviour errors, which two SOCs exercise as well as six).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "cycle/drive_cycle.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;

namespace {

const fs::path kData = HEVSIM_TEST_DATA_DIR;

const vehicle::VehicleSpec& spec() {
  static const auto s = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}

const std::vector<std::string> kCycles = {"ece15x4", "eudc", "ftp75", "hwfet", "nedc", "udds", "us06", "wltc3b"};

#if defined(__SANITIZE_ADDRESS__)
const std::vector<double> kSocs = {0.3, 0.5};
#else
const std::vector<double> kSocs = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
#endif

// The jerk bounds: |da/dt| of the steps' mean accelerations, its 99th percentile and its
// maximum. The near-standstill chatter this test guards against (the traction 6 kN apart from
// one step to the next) put the percentile at 17 ... 683 m/s3 on the cycles that had a few
// seconds of it and the maximum at 682 ... 686 m/s3 (one step of it). Without it the percentile
// is at most 10.4 m/s3 (US06, its steep ramps, at every start SOC) and the maximum 273 m/s3
// (US06's full-pedal take-offs, 267 ... 270 m/s3 at every start SOC before this test too).
constexpr double kJerkP99Max_m_s3 = 12.0;
constexpr double kJerkMax_m_s3 = 350.0;

using Case = std::tuple<std::string, double>;

class AllCycles : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(AllCycles, NoStallAndNoTractionReversalUnderPedal) {
  const auto& [name, soc] = GetParam();
  auto car = hybrid::HybridVehicle::build(spec());
  sim::RunOptions o;
  o.soc_start = soc;
  o.record = false;
  const auto r = run_cycle(*car, cycle::load_cycle(kData / "cycles" / (name + ".csv")), o);
  const auto& d = r.summary.drivability;
  ASSERT_TRUE(d.stalls.has_value());
  EXPECT_EQ(*d.stalls, 0) << "engine starts " << d.engine_starts;
  EXPECT_EQ(d.traction_reversals, 0);
  EXPECT_LE(d.jerk_p99_m_s3, kJerkP99Max_m_s3);
  EXPECT_LE(d.jerk_max_m_s3, kJerkMax_m_s3);
}

INSTANTIATE_TEST_SUITE_P(ShippedCycles, AllCycles, ::testing::Combine(::testing::ValuesIn(kCycles), ::testing::ValuesIn(kSocs)),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           const int soc = static_cast<int>(std::get<1>(p.param) * 100.0 + 0.5);
                           return std::get<0>(p.param) + "_soc" + std::to_string(soc);
                         });
