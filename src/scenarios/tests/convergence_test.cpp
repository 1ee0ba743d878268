// Step-size convergence of the fuel figures: NEDC at the default step against a ten times
// smaller one. Fuel and the SOC change must agree within 0.2 % (of the fine run's fuel, and
// of its SOC change); the measured differences are printed for the record.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "scenarios/fuel.h"
#include "vehicle/vehicle.h"

namespace sc = hevsim::scenarios;

TEST(StepConvergence, NedcFuelAndSocChangeWithinPointTwoPercentOfATenTimesSmallerStep) {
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
  EXPECT_LT(std::abs(dsoc_rel), 0.002);
}
