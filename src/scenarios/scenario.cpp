#include "scenarios/scenario.h"

#include "io/toml_reader.h"

namespace hevsim::scenarios {

std::unique_ptr<sim::HybridVehicle> build_hybrid(const vehicle::VehicleSpec& spec, std::optional<double> mass_kg) {
  sim::BuildOptions o;
  o.mass_kg = mass_kg;
  return sim::HybridVehicle::build(spec, o);
}

std::filesystem::path role_file(const std::filesystem::path& vehicle_toml, const std::string& role) {
  if (role == "vehicle") return vehicle_toml;
  for (const char* k : {"engine", "generator", "traction_motor", "battery", "transmission", "control"}) {
    if (role != k) continue;
    auto vr = io::TomlReader::open(vehicle_toml);
    return vr.has(k) ? vehicle_toml.parent_path() / vr.string(k) : std::filesystem::path{};
  }
  return {};
}

}  // namespace hevsim::scenarios
