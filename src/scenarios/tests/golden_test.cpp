// Golden results: the reference hybrid on four cycles at the default step, start SOC 0.6, 20 C.
// These hold the figures while the code around the model is restructured. A restructuring must
// leave them bit for bit (the build is ISO C++ without FP contraction, so Release and the
// sanitizer build agree to the last digit); the tolerances admit only last-digit noise
// (1e-10 relative on fuel, 1e-10 on SOC) and one step of a mode change. The smallest physics
// change seen so far (one fixed-point pass less in the torque split) moved the NEDC fuel by
// 4e-6 of it, so any change of the model fails here and must be explained where the values are
// updated.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <ostream>
#include <string>

#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "scenarios/scenario.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {
namespace {

struct Golden {
  const char* cycle;
  double fuel_g, soc_end;
  std::array<double, 5> mode_time_s;  // electric 1, electric 2, hybrid 1, hybrid 2, lock-up
  int engine_starts;
  double missed_s;
};

void PrintTo(const Golden& g, std::ostream* os) { *os << g.cycle; }

class GoldenCycle : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenCycle, FuelSocAndModeTimesHold) {
  const Golden& g = GetParam();
  static const auto spec = vehicle::load_vehicle(io::resolve_vehicle("reference-hev"));
  auto car = build_hybrid(spec);
  sim::RunOptions o;
  o.record = false;
  o.soc_start = 0.6;
  o.engine_temp_c = 20.0;
  const auto r = run_cycle(*car, cycle::load_cycle(io::resolve_cycle(g.cycle)), o);
  const auto& s = r.summary;
  EXPECT_NEAR(s.fuel_g, g.fuel_g, 1e-10 * g.fuel_g);
  EXPECT_NEAR(s.soc_end, g.soc_end, 1e-10);
  ASSERT_EQ(s.mode_time_s.size(), g.mode_time_s.size());
  for (std::size_t m = 0; m < g.mode_time_s.size(); ++m)
    EXPECT_NEAR(s.mode_time_s[m].second, g.mode_time_s[m], 0.011) << s.mode_time_s[m].first;  // one 0.01 s step
  EXPECT_EQ(s.engine_starts, g.engine_starts);
  EXPECT_NEAR(s.missed_s, g.missed_s, 0.011);
  EXPECT_LT(std::abs(s.audit.residual_relative()), 1e-6);
}

// Recorded with `hevsim cycle reference-hev CYCLE --json`. History of the values:
// - 812eb4b: NEDC 387.9013570619186 g, FTP-75 647.4777300080863, US06 628.3343903113202,
//   WLTC 3b 914.3602181556253.
// - The fuel map below its first torque row follows the map's Willans line instead of the first
//   row's clamped value (issue 21; the engine at low load and idle): fuel -1.20 %, -2.38 %,
//   -0.66 %, -1.67 %; SOC, mode times and starts unchanged (the fuel map feeds no control decision).
// - The audit's and the machines' powers at the step's mean speeds (a step split at a one-way-
//   clutch or brake catch weights its parts) instead of the whole step's mid speeds (issue 22):
//   NEDC 383.2647400713419 -> 383.26475054690576 g (+2.7e-8), SOC 0.5710268390318392 ->
//   0.5710268146680957; FTP-75 632.0393478632283 -> 632.0393693013436 g (+3.4e-8), SOC
//   0.5148712422467001 -> 0.5148712062719898; WLTC 3b 899.1083283476892 -> 899.1083361754106 g
//   (+8.7e-9), SOC 0.589629220655385 -> 0.5896292076569699; US06, mode times and starts unchanged.
// - Issue 18 item 1, start/stall loops: a minimum run time (5 s) and off time (3 s) of the
//   engine, restarts of a stopping engine with their own minimum run time, and an engine that
//   fired does not charge the battery until it first reaches idle: NEDC 383.26475054690576 ->
//   383.0781787307906 g (-0.05 %), SOC 0.5710268146680957 -> 0.570937951756519; FTP-75
//   632.0393693013436 -> 631.6467222005125 g (-0.06 %), SOC 0.5148712062719898 ->
//   0.5148280429626203, modes {32.26, 892.07, 126.50, 767.86, 55.31} -> {31.98, 891.26, 126.72,
//   768.74, 55.30}; WLTC 3b 899.1083361754106 -> 895.5922259916621 g (-0.39 %), SOC
//   0.5896292076569699 -> 0.5839999547905078, modes {0, 808.74, 22.87, 856.69, 111.70} -> {0,
//   811.16, 21.59, 855.62, 111.63}; US06 unchanged.
// - A mode shift whose clutch slips pass through zero within a step engages at the step's end
//   (before, it waited for a step that landed within the synchronous tolerance, and a fast
//   crossing of the 1-2 point passed by: the shift came up to a second late, the engine
//   overshooting): NEDC unchanged (no 1-2 shift); FTP-75 631.6467222005125 -> 631.6542405979644 g
//   (+1.2e-5), SOC 0.5148280429626203 -> 0.5148285346545217, modes {31.98, 891.26, 126.72,
//   768.74, 55.30} -> {32.01, 891.26, 126.90, 768.53, 55.30}; US06 624.1644669782276 ->
//   624.1491007567673 g (-2.5e-5), SOC 0.6360054312527106 -> 0.6359687957457377, modes {2.62,
//   98.23, 24.89, 460.15, 14.11} -> {2.62, 98.23, 23.83, 461.21, 14.11}; WLTC 3b
//   895.5922259916621 -> 895.6035772626327 g (+1.3e-5), SOC 0.5839999547905078 ->
//   0.5840030689993013, modes {0, 811.16, 21.59, 855.62, 111.63} -> {0, 811.16, 21.89, 855.32,
//   111.63}. (Lock-up by table 4.1's gradients, the same change, acts on grades only: the four
//   cycles are level.)
// - Issue 18 item 2, start and stop transients: crank and let-down torques compensated through
//   the traction motor with the driveline's coupled inertia, regenerative braking while the
//   engine is let down, and after firing the engine run up to its set point by the speed loop's
//   proportional action with the electric drive's traction held (the mode-2 wheel-torque floor
//   solved for both machines at once): NEDC 383.0781787307906 -> 375.3678525260505 g (-2.01 %),
//   SOC 0.570937951756519 -> 0.5681125354722588, modes {0, 693.82, 0, 361.21, 124.97} -> {0,
//   695.23, 0, 359.80, 124.97}; FTP-75 631.6467222005125 -> 612.3284919644626 g (-3.06 %), SOC
//   0.5148280429626203 -> 0.5119771113417406, modes {31.98, 891.26, 126.72, 768.74, 55.30} ->
//   {60.77, 850.15, 131.67, 777.23, 54.18}; US06 624.1644669782276 -> 622.6242210254774 g
//   (-0.25 %), SOC 0.6360054312527106 -> 0.6449548919903567, modes {2.62, 98.23, 24.89, 460.15,
//   14.11} -> {2.62, 96.80, 24.98, 461.84, 13.76}, starts 10 -> 8 (its two stalls gone), missed
//   11.66 -> 8.17 s; WLTC 3b 895.5922259916621 -> 880.845154034712 g (-1.65 %), SOC
//   0.5839999547905078 -> 0.5911323504303501, modes {0, 811.16, 21.59, 855.62, 111.63} -> {0,
//   809.07, 0, 879.75, 111.18}.
// - Both of the last two together (merged): NEDC, FTP-75 and WLTC 3b as with item 2 alone (their
//   late 1-2 crossings were in the transients item 2 removed); US06 622.6242210254774 ->
//   622.6237255508304 g, SOC 0.6449548919903567 -> 0.6449538323927152, modes {2.62, 96.80, 24.98,
//   461.84, 13.76} -> {2.62, 96.80, 24.95, 461.87, 13.76}.
// - Issue 18 item 3, electric to hybrid step: the electric torque matched, against pedal and SOC,
//   to the hybrid traction at each pedal's changeover speed with the SOCogram's battery power,
//   the auxiliaries and the machines' losses (it was matched at 20 km/h for every pedal, without
//   the battery's assist); a running engine stops only 5 km/h below the pedal's electric speed;
//   the take-off mode is engaged only with the engine held at rest: NEDC 383.0781787307906 ->
//   385.2208816150128 g (+0.56 %), SOC 0.570937951756519 -> 0.5747392582233521, modes {0, 693.82,
//   0, 361.21, 124.97} -> {0, 689.34, 1.31, 364.38, 124.97}; FTP-75 631.6467222005125 ->
//   635.4720884767031 g (+0.61 %), SOC 0.5148280429626203 -> 0.515723908800159, modes {31.98,
//   891.26, 126.72, 768.74, 55.30} -> {0.41, 930.73, 110.93, 776.64, 55.29}; US06 624.1644669782276 -> 613.6475930189239 g
//   (-1.68 %), SOC 0.6360054312527106 -> 0.6225177572140154, modes {2.62, 98.23, 24.89, 460.15,
//   14.11} -> {5.67, 102.08, 21.70, 456.27, 14.28}, starts 10 -> 8, missed 11.66 -> 6.47 s; WLTC 3b
//   895.5922259916621 -> 891.5388828763296 g (-0.45 %), SOC 0.5839999547905078 ->
//   0.5788705915713935, modes {0, 811.16, 21.59, 855.62, 111.63} -> {0, 822.56, 15.46, 850.38,
//   111.60}, starts 18 -> 17. (Measured on main 79e9df1, before the two changes above.)
// - Item 3 merged onto items 2 and 5 (all three together, against the values of the last two):
//   NEDC 375.3678525260505 -> 378.8079814181928 g (+0.92 %), SOC 0.5681125354722588 ->
//   0.5729252368929632, modes {0, 695.23, 0, 359.80, 124.97} -> {0, 690.71, 0, 364.32, 124.97};
//   FTP-75 612.3284919644626 -> 610.4006889409709 g (-0.31 %), SOC 0.5119771113417406 ->
//   0.5172654251800416, modes {60.77, 850.15, 131.67, 777.23, 54.18} -> {3.13, 931.81, 108.50,
//   776.39, 54.17}; US06 622.6237255508304 -> 609.1180854963992 g (-2.17 %), SOC
//   0.6449538323927152 -> 0.624479448229131, modes {2.62, 96.80, 24.95, 461.87, 13.76} -> {5.67,
//   102.09, 17.17, 460.78, 14.29}, missed 8.17 -> 4.76 s; WLTC 3b 880.845154034712 ->
//   877.0744055740699 g (-0.43 %), SOC 0.5911323504303501 -> 0.5848983748987607, modes {0,
//   809.07, 0, 879.75, 111.18} -> {0, 819.91, 0, 868.98, 111.11}, starts 18 -> 17.
// - Issue 18 item 6a, a SOCogram of its own for hybrid mode 2 (it was mode 1's copy): its
//   charging cells are mode 1's x 1.429, the engine's available power in mode 2 over mode 1's:
//   NEDC 378.8079814181928 -> 390.02295975133643 g (+2.96 %), SOC 0.5729252368929632 ->
//   0.5838080040752192, modes {0, 690.71, 0, 364.32, 124.97} -> {0, 690.75, 0, 364.28, 124.97};
//   FTP-75 610.4006889409709 -> 616.4001567826529 g (+0.98 %), SOC 0.5172654251800416 ->
//   0.5237105862761622, modes {3.13, 931.81, 108.50, 776.39, 54.17} -> {25.20, 945.84, 69.63,
//   779.16, 54.17}, starts 22 -> 23; US06 609.1180854963992 -> 611.0962693493291 g (+0.32 %), SOC
//   0.624479448229131 -> 0.6267910984701749, modes {5.67, 102.09, 17.17, 460.78, 14.29} -> {5.67,
//   102.10, 17.16, 460.73, 14.34}; WLTC 3b 877.0744055740699 -> 892.2251274350608 g (+1.73 %), SOC
//   0.5848983748987607 -> 0.600320446511919, modes {0, 819.91, 0, 868.98, 111.11} -> {0, 820.02, 0,
//   868.76, 111.22}.
// - Issue 18 item 6b, the fuel map below idle: down to the firing speed at idle's fuel per
//   revolution (it held idle's fuel per second): NEDC 390.02295975133643 -> 389.91047905564983 g
//   (-0.029 %), FTP-75 616.4001567826529 -> 615.7744455638726 g (-0.102 %), US06
//   611.0962693493291 -> 610.9217156986247 g (-0.029 %), WLTC 3b 892.2251274350608 ->
//   891.7147335500732 g (-0.057 %); SOC, mode times and starts unchanged.
// - Issue 18, every shipped cycle at start SOC 0.3 ... 0.8 without a traction reversal under the
//   pedal (all_cycles_test.cpp): the hybrid split's wheel-torque ceiling near standstill
//   (ceiling_speed_kmh; rolling and braking below the regenerative speed, the machines' wheel
//   torque held between none and it), its floor held for the traction felt (the engine's
//   inertial reaction),
//   the let-down under the pedal within the machines' and the battery's limits, and a shift
//   engaged at a step's start split in the engaged mode: NEDC 378.8079814181928 ->
//   378.7922993930534 g (-0.004 %), SOC 0.5729252368929632 -> 0.5728619681226683, modes
//   unchanged; FTP-75 610.4006889409709 -> 609.2372768093448 g (-0.19 %), SOC 0.5172654251800416
//   -> 0.5146575913427083, modes {3.13, 931.81, 108.50, 776.39, 54.17} -> {0.24, 935.65, 97.01,
//   786.89, 54.21}, starts 22 -> 23; US06 609.1180854963992 -> 609.0526363224974 g (-0.011 %), SOC
//   0.624479448229131 -> 0.6244309641277933, modes {5.67, 102.09, 17.17, 460.78, 14.29} -> {5.69,
//   102.06, 17.85, 460.06, 14.34}, missed 4.76 -> 4.68 s; WLTC 3b 877.0744055740699 ->
//   876.625725542258 g (-0.051 %), SOC 0.5848983748987607 -> 0.5845280145830258, modes {0,
//   819.91, 0, 868.98, 111.11} -> {0, 819.92, 0, 869.09, 110.99}.
// - Both together (merged): NEDC 389.91047905564983 -> 389.89030929322547 g, SOC
//   0.5838080040752192 -> 0.5837441948391369, modes as with the SOCogram; FTP-75
//   615.7744455638726 -> 615.1398001199963 g, SOC 0.5235272781830536, modes {25.26, 945.92, 69.31,
//   779.30, 54.21}; US06 610.9217156986247 -> 610.8339553622027 g, SOC 0.6267209524240163, modes
//   {5.69, 102.07, 17.85, 460.67, 13.72}, missed 4.76 -> 4.68 s; WLTC 3b 891.7147335500732 ->
//   891.2106961299793 g, SOC 0.5999453532773125, modes {0, 820.02, 0, 868.91, 111.07}.
// - Issue 18 item 4, the take-off's demand (branch takeoff-demand on main e0d4f20): the driver
//   feels the car's electric take-off progression below 5 km/h (blended into the linear feel by
//   15 km/h) unless the engine runs, the supervisor reads the take-off's electric mode at rest
//   once the pedal rises slower than choice_pedal_rate_per_s, and the control unit reads the
//   machines' limits at the speed they reach by the step's end: NEDC 389.89030929322547 ->
//   389.3579039670196 g (-0.137 %), SOC 0.5837441948391369 -> 0.5854145554805029, modes {0,
//   690.75, 0, 364.28, 124.97} -> {151.72, 538.53, 0, 364.78, 124.97}; FTP-75 615.1398001199963 ->
//   609.9972543692222 g (-0.836 %), SOC 0.5235272781830536 -> 0.519432031500371, modes {25.26,
//   945.92, 69.31, 779.30, 54.21} -> {123.17, 853.69, 78.44, 764.50, 54.20}; US06
//   610.8339553622027 -> 612.0914037912436 g (+0.206 %), SOC 0.6267209524240163 ->
//   0.6264371740753161, modes {5.69, 102.07, 17.85, 460.67, 13.72} -> {2.00, 105.67, 15.60, 462.97,
//   13.76}, missed 4.68 -> 5.76 s; WLTC 3b 891.2106961299793 -> 891.0680648356036 g (-0.016 %), SOC
//   0.5999453532773125 -> 0.6000137439833476, modes {0, 820.02, 0, 868.91, 111.07} -> {0, 820.07,
//   0, 868.85, 111.08}.
// - Issue 18 item 6c, electric drive with both machines (fig. 4.7): the generator drives beside
//   the traction motor with the engine held on the one-way clutch, the electric propulsion
//   torque a wheel torque shared at the least electric power, capped by both machines' caps
//   (the hybrid take-off and run-up floors keep the motor's cap):
//   NEDC 378.8079814181928 -> 377.5314197631889 g (-0.34 %), SOC 0.5729252368929632 ->
//   0.5755703998403306, modes {0, 690.71, 0, 364.32, 124.97} -> {0, 690.74, 0, 364.29, 124.97};
//   FTP-75 610.4006889409709 -> 603.3945622445791 g (-1.15 %), SOC 0.5172654251800416 ->
//   0.5177663288180346, modes {3.13, 931.81, 108.50, 776.39, 54.17} -> {6.67, 935.58, 104.20,
//   773.38, 54.17}; US06 609.1180854963992 -> 605.9699104566728 g (-0.52 %), SOC
//   0.624479448229131 -> 0.6220078810966657, modes {5.67, 102.09, 17.17, 460.78, 14.29} -> {6.60,
//   103.12, 18.10, 458.41, 13.77}, missed 4.76 -> 2.69 s; WLTC 3b 877.0744055740699 ->
//   874.1250571264344 g (-0.34 %), SOC 0.5848983748987607 -> 0.5876095563842476, modes {0,
//   819.91, 0, 868.98, 111.11} -> {0, 819.97, 0, 868.92, 111.11}; starts unchanged.
// - The hybrid split's take-off and run-up floors within the battery's discharge bound (the
//   plant cut the motor beyond it, and in mode 2 the engine-speed control with it): US06
//   605.9699104566728 -> 606.6458870102971 g (+0.11 %), SOC 0.6220078810966657 ->
//   0.6235955475670956, modes {6.60, 103.12, 18.10, 458.41, 13.77} -> {6.60, 103.12, 19.84,
//   456.67, 13.77}, missed 2.69 s unchanged; NEDC, FTP-75 and WLTC 3b bit for bit.
// - The mode-2 SOCogram, the fuel below idle, the all-cycles fixes and electric drive with both
//   machines together (merged): NEDC 389.89030929322547 -> 388.3788356846805 g, SOC
//   0.5837441948391369 -> 0.5861287729261182, modes {0, 690.76, 0, 364.27, 124.97}; FTP-75
//   615.1398001199963 -> 610.5388395077969 g, SOC 0.5276339309562476, modes {50.63, 931.68, 57.31,
//   780.19, 54.19}, starts 23 -> 22; US06 610.8339553622027 -> 608.5399238875397 g, SOC
//   0.6260816667138595, modes {6.62, 103.11, 19.06, 456.87, 14.34}, missed 4.68 -> 2.65 s; WLTC 3b
//   891.2106961299793 -> 887.665201251707 g, SOC 0.6021179396051384, modes {0, 820.08, 0, 868.83,
//   111.09}.
// - Electric drive with both machines, the least-power share at the maps' knots (the power is
//   piecewise linear in the share: every knot and end compared, where the golden-section search
//   stopped within its bracket or at a local minimum) and the battery's bound solved on its linear
//   piece (instead of bisections): NEDC 388.3788356846805 -> 388.3788332003721 g, SOC
//   0.5861287729261182 -> 0.5861287769004017; FTP-75 610.5388395077969 -> 610.5388339077772 g, SOC
//   0.5276339309562476 -> 0.5276339374113702; US06 608.5399238875397 -> 608.5399234624351 g, SOC
//   0.6260816667138595 -> 0.626081669948165; WLTC 3b 887.665201251707 -> 887.6651901044895 g, SOC
//   0.6021179396051384 -> 0.6021179494040453; mode times, starts and missed seconds unchanged.
// - Items 4 (the take-off's demand) and 6c (electric drive with both machines) merged, the
//   driver's take-off feel read on the electric wheel-torque table of both machines: NEDC
//   387.8322911919728 g, SOC 0.5878059714679564, modes {151.72, 538.55, 0, 364.76, 124.97};
//   FTP-75 603.2411957948848 g, SOC 0.5227737852096962, modes {148.15, 844.98, 66.78, 759.89,
//   54.20}, starts 23; US06 606.6059073642059 g, SOC 0.623765009855216, modes {3.09, 109.03,
//   18.36, 455.19, 14.33}, missed 2.01 s; WLTC 3b 887.5506545523704 g, SOC 0.6021928108365023,
//   modes {0, 820.11, 0, 868.79, 111.10}.
// - Issue 18 item 6a, the 1-2 shift takes the transmission's shift_time_s (0.3 s) with both its
//   clutches closed (mode_1_2, the synchronous fixed ratio) before the offgoing one opens; it was
//   instant. Measured on 6db45a2: NEDC and WLTC 3b unchanged (no hybrid 1-2 shift); FTP-75
//   610.4006889409709 -> 614.0266158708853 g, US06 609.1180854963992 -> 608.9474124800547 g,
//   missed 4.76 -> 6.00 s. Merged onto main e0d4f20 (the goldens above before it): NEDC, WLTC 3b
//   bit for bit; FTP-75 615.1398001199963 -> 615.6447714216561 g (+0.082 %), SOC
//   0.5235272781830536 -> 0.5238708694399871, modes {25.26, 945.92, 69.31, 779.30, 54.21} ->
//   {25.02, 944.54, 71.46, 778.77, 54.21}, starts 23, mode shifts 148 -> 59; US06
//   610.8339553622027 -> 610.6462342451031 g (-0.031 %), SOC 0.6267209524240163 ->
//   0.6261842113416456, modes {5.69, 102.07, 17.85, 460.67, 13.72} -> {5.69, 102.07, 19.32,
//   459.23, 13.69}, missed 4.68 -> 6.00 s.
// - Issue 18 item 6a, the control unit told of the overlap (ControlInputs::overlap_oncoming_mode):
//   its one degree of freedom's split (TorqueSplit::overlap), the standing generator unloaded,
//   where the mode-2 split ran on: NEDC, WLTC 3b bit for bit; FTP-75 615.6447714216561 ->
//   615.1220225093757 g (-0.085 %), SOC 0.5238708694399871 -> 0.5234642024609027, modes {25.02,
//   944.54, 71.46, 778.77, 54.21} -> {25.45, 946.31, 69.89, 778.14, 54.21}, mode shifts 59 -> 57;
//   US06 610.6462342451031 -> 610.0930214684468 g (-0.091 %), SOC 0.6261842113416456 ->
//   0.6261350203852862, modes {5.69, 102.07, 19.32, 459.23, 13.69} -> {5.69, 102.07, 19.25,
//   459.30, 13.69}, missed 6.00 -> 5.72 s.
// - Item 6a merged onto items 4, 6c and the DP's engine-speed state: NEDC and WLTC 3b bit for
//   bit (no hybrid 1-2 shift); FTP-75 603.2411957948848 -> 602.8744130277134 g, SOC
//   0.5227737852096962 -> 0.5224731788019013, modes {148.15, 844.98, 66.78, 759.89, 54.20} ->
//   {147.20, 847.41, 70.95, 754.24, 54.20}; US06 606.6059073642059 -> 605.6396782257757 g, SOC
//   0.623765009855216 -> 0.622809783005838, modes {3.09, 109.03, 18.36, 455.19, 14.33} -> {3.09,
//   109.04, 18.75, 454.80, 14.32}, missed 2.01 -> 3.10 s (the full-pedal kick-downs' 0.3 s overlaps).
// - The overlap's torque phase (the engine's torque and the traction felt ramped from the mode
//   left's split to the oncoming mode's; an engine let down in an overlap opens the oncoming
//   clutch again): NEDC and WLTC 3b bit for bit (no hybrid 1-2 shift); FTP-75 602.8744130277134
//   -> 602.9477291722689 g (+0.012 %), SOC 0.5224731788019013 -> 0.5226511371632946, modes
//   {147.20, 847.41, 70.95, 754.24, 54.20} -> {146.41, 847.42, 72.92, 753.05, 54.20}; US06
//   605.6396782257757 -> 606.8064342281018 g (+0.19 %), SOC 0.622809783005838 ->
//   0.6238467763458004, modes {3.09, 109.04, 18.75, 454.80, 14.32} -> {3.09, 109.02, 20.14,
//   453.43, 14.32}, missed 3.10 -> 3.02 s.
// - Electric drive with both machines holding the engine against the wheels' acceleration
//   reacting through the coupled inertia (the share no longer jumps between its ends step by
//   step), merged with the overlap's torque phase: NEDC 387.8322911919728 -> 387.83229240602776 g,
//   SOC 0.5878059714679564 -> 0.5878059696276995; FTP-75 602.9477291722689 -> 602.9477308567085 g,
//   SOC 0.5226511371632946 -> 0.5226511357078572; US06 and WLTC 3b bit for bit; mode times,
//   starts and missed seconds unchanged.
INSTANTIATE_TEST_SUITE_P(
    ReferenceHybrid, GoldenCycle,
    ::testing::Values(
        Golden{"nedc", 387.83229240602776, 0.5878059696276995, {151.72, 538.55, 0.00, 364.76, 124.97}, 5, 0.00},
        Golden{"ftp75", 602.9477308567085, 0.5226511357078572, {146.41, 847.42, 72.92, 753.05, 54.20}, 23, 0.00},
        Golden{"us06", 606.8064342281018, 0.6238467763458004, {3.09, 109.02, 20.14, 453.43, 14.32}, 8, 3.02},
        Golden{"wltc3b", 887.5506545523704, 0.6021928108365023, {0.00, 820.11, 0.00, 868.79, 111.10}, 17, 0.00}),
    [](const auto& param_info) { return std::string(param_info.param.cycle); });

}  // namespace
}  // namespace hevsim::scenarios
