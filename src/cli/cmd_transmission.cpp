// hevsim transmission VEHICLE: the transmission's modes and the derived figures of its
// kinematics (and, with --diagram, the speed-ratio diagram of the thesis' fig. 3.3).
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <limits>

#include "cli/command.h"
#include "cli/options.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "numerics/units.h"
#include "transmission/description.h"
#include "transmission/figures.h"
#include "transmission/transmission.h"

namespace hevsim::cli {
namespace {

struct Options {
  std::string vehicle;
  bool json = false;
  bool diagram = false;
  double wheel_radius_m = std::numeric_limits<double>::quiet_NaN();
  double engine_rpm = 4000.0;
  double vehicle_kmh = 100.0;
};

void run(const Options& o) {
  using namespace hevsim::transmission;
  const auto ref = read_vehicle_transmission(io::resolve_vehicle(o.vehicle));
  const Transmission t = Transmission::load(ref.transmission_file);
  FigureInputs in;
  in.wheel_radius_m = std::isfinite(o.wheel_radius_m) ? o.wheel_radius_m : ref.wheel_radius_m.value_or(in.wheel_radius_m);
  in.shift_engine_speed_rpm = o.engine_rpm;
  in.lockup_vehicle_speed_kmh = o.vehicle_kmh;
  const auto figures = derived_figures(t, in);
  nlohmann::json j = transmission_json(t, in, o.diagram);
  if (o.json) {
    j["vehicle"] = ref.vehicle_file.string();
    j["transmission_file"] = ref.transmission_file.string();
    print_json(j);
    return;
  }

  std::cout << fmt::format("{} ({})\n\nmodes:\n", t.description().name, ref.transmission_file.string());
  for (std::size_t m = 0; m < t.mode_count(); ++m) {
    const auto& md = t.description().modes[m];
    std::string engaged, free;
    for (auto c : t.engaged_clutches(m)) engaged += (engaged.empty() ? "" : ", ") + t.clutches()[c].name;
    for (const auto& f : md.free) free += (free.empty() ? "" : ", ") + f;
    std::cout << fmt::format("  {:<8} engaged [{}]  free [{}]  dof {} (engine held: {})\n    {}\n", md.name, engaged, free,
                             t.degrees_of_freedom(m), t.has_one_way_clutch() ? t.degrees_of_freedom(m, true) : 0,
                             md.description);
  }
  std::cout << "\nderived figures (from the tooth counts by the solver):\n";
  for (const auto& f : figures) {
    const bool percent = f.unit == "1 (relative)";
    const std::string value = percent ? fmt::format("{:+.4f} %", 100.0 * f.value) : fmt::format("{:.5f} {}", f.value, f.unit);
    std::cout << fmt::format("  {:<32} {:>16}  {}\n", f.key, value, f.description);
  }
  if (j.contains("fixed_ratio_modes")) {
    std::cout << "\nfixed-ratio modes (w_engine / w_wheels; vehicle speed per 1000 engine rpm):\n";
    for (const auto& f : j["fixed_ratio_modes"])
      std::cout << fmt::format("  {:<14} {:>9.4f}  {}\n", f["mode"].get<std::string>(), f["engine_over_wheels"].get<double>(),
                               f.contains("kmh_per_1000_rpm") ? fmt::format("{:.2f} km/h", f["kmh_per_1000_rpm"].get<double>()) : "");
  }
  if (o.diagram) {
    std::cout << "\nspeed-ratio diagram (fig. 3.3): Itot = w_wheels/w_engine against Ivar = w_TM/w_PG\n";
    for (const auto& s : speed_ratio_diagram(t, 20)) {
      std::cout << fmt::format("  {}: horizontal asymptote Itot = {:.5f}, vertical (electric) Ivar = {:.4f}\n", s.mode,
                               s.asymptote_itot, s.electric_ivar);
      for (const auto& p : s.points) std::cout << fmt::format("    Ivar {:>9.4f}  Itot {:.5f}\n", p.ivar, p.itot);
    }
  }
}

const CommandRegistration transmission_command(40, "transmission", [](CLI::App& app) {
  auto* cmd = app.add_subcommand("transmission", "Show a vehicle's transmission: modes, ratios and derived figures");
  auto o = std::make_shared<Options>();
  cmd->add_option("vehicle", o->vehicle, "Vehicle: a vehicle.toml, a folder holding one, or a shipped name")->required();
  cmd->add_flag("--json", o->json, "Print as JSON");
  cmd->add_flag("--diagram", o->diagram, "Include the speed-ratio diagram (Itot against Ivar, fig. 3.3)");
  cmd->add_option("--wheel-radius-m", o->wheel_radius_m, "Wheel radius when vehicle.toml has no [body] wheel_radius_m")
      ->check(number_in(0.1, 2.0, "m"));
  cmd->add_option("--engine-rpm", o->engine_rpm, "Engine speed for the vehicle speed at the 1->2 shift")
      ->capture_default_str()
      ->check(number_in(1.0, 20000.0, "rpm"));
  cmd->add_option("--vehicle-kmh", o->vehicle_kmh, "Vehicle speed for the engine speed in mode 3")
      ->capture_default_str()
      ->check(number_in(1.0, 500.0, "km/h"));
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace hevsim::cli
