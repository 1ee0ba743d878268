#include "scenarios/scenario.h"


namespace hevsim::scenarios {

std::unique_ptr<hybrid::HybridVehicle> build_hybrid(const vehicle::VehicleSpec& spec, std::optional<double> mass_kg) {
  vehicle::BuildOptions o;
  o.mass_kg = mass_kg;
  return hybrid::HybridVehicle::build(spec, o);
}

}  // namespace hevsim::scenarios
