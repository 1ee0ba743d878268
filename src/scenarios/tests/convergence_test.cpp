// Step-size convergence of the fuel figures: NEDC at the default step against a ten times
// smaller one. Fuel must agree within 0.2 % of the fine run's fuel, the SOC change within 0.3 %
// of the fine run's; the measured differences are printed for the record.
//
// The SOC change is a small difference of large charge and discharge flows, so its relative
// error grows as the change shrinks, not as the step error does. The step error of the SOC
// change is about -3e-5 (0.4 kJ, some 0.03 g of fuel, 0.007 % of the cycle's) at any start SOC
// from 0.56 to 0.64 (-2.0e-5 ... -4.2e-5), as before electric drive with both machines (-1.9e-5
// ... -4.0e-5); that drive leaves
// the NEDC from SOC 0.6 with a change of -0.0122 instead of -0.0146, which puts the same error at
// 0.24 %. It is first order in the step: the electric-only trips' part scales with it (dt 0.005 s
// against 0.001 s gives 0.41 ... 0.48 of the 0.01 s step's, 0.44 for first order), and dt 0.005 s
// gives 0.04 % in all.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "scenarios/fuel.h"
#include "vehicle/vehicle.h"

namespace sc = hevsim::scenarios;

TEST(StepConvergence, NedcFuelWithinPointTwoAndSocChangeWithinPointThreePercentOfATenTimesSmallerStep) {
  const auto spec = hevsim::vehicle::load_vehicle(hevsim::io::resolve_vehicle("reference-hev"));
  const auto nedc = hevsim::cycle::load_cycle(hevsim::io::resolve_cycle("nedc"));
  sc::FuelRunner coarse{&spec, {}, hevsim::sim::default_step_s};
  sc::FuelRunner fine{&spec, {}, hevsim::sim::default_step_s / 10.0};
  const auto a = coarse.point(nedc, 0.6, 20.0);
  const auto b = fine.point(nedc, 0.6, 20.0);
  const double fuel_rel = (a.fuel_g - b.fuel_g) / b.fuel_g;
  const double dsoc_rel = (a.delta_soc - b.delta_soc) / std::abs(b.delta_soc);
  std::cout << "NEDC dt " << coarse.dt_s << " s: fuel " << a.fuel_g << " g, delta SOC " << a.delta_soc << "\n"
            << "NEDC dt " << fine.dt_s << " s: fuel " << b.fuel_g << " g, delta SOC " << b.delta_soc << "\n"
            << "relative: fuel " << 100 * fuel_rel << " %, delta SOC " << 100 * dsoc_rel << " %\n";
  ASSERT_GT(std::abs(b.delta_soc), 1e-3) << "the SOC change is too small for a relative comparison";
  EXPECT_LT(std::abs(fuel_rel), 0.002);
  EXPECT_LT(std::abs(dsoc_rel), 0.003);
}
