#include "scenarios/scenario.h"


namespace hevsim::scenarios {

std::unique_ptr<sim::HybridVehicle> build_hybrid(const vehicle::VehicleSpec& spec, std::optional<double> mass_kg) {
  sim::BuildOptions o;
  o.mass_kg = mass_kg;
  return sim::HybridVehicle::build(spec, o);
}

}  // namespace hevsim::scenarios
