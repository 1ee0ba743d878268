#include <cmath>

#include "components/load.h"
#include "io/csv.h"
#include "io/error.h"
#include "numerics/units.h"

namespace hevsim::components {

MachineParams load_machine(const std::filesystem::path& file) {
  auto toml = io::TomlReader::open(file);
  return load_machine(toml);
}

MachineParams load_machine(io::TomlReader& t) {
  MachineParams p;
  p.name = t.string("name");
  const auto map_file = t.file_path("electric_power_map");
  // Plausibility ranges: any traction machine of a road vehicle (1 N m ... 10 kN m, 100 ...
  // 50 000 rpm, up to 2 MW); below them the loss map scaled to the machine is meaningless.
  const io::Range torque = io::between(1, 1e4), speed = io::between(100, 5e4);
  const double map_peak_torque_nm = t.number("map_peak_torque_nm", torque);
  const double map_max_speed_rpm = t.number("map_max_speed_rpm", speed);
  p.peak_torque_nm = t.number("peak_torque_nm", torque);
  const double max_speed_rpm = t.number("max_speed_rpm", speed);
  p.peak_power_w = t.number("peak_power_kw", io::between(0.1, 2000)) * 1e3;
  p.continuous_power_w = t.number("continuous_power_kw", io::Range{0, p.peak_power_w / 1e3, true, false}) * 1e3;
  p.inertia_kg_m2 = t.number("inertia_kg_m2", io::between(1e-5, 10));
  p.limits_lifted = t.boolean("limits_lifted");
  t.finish();

  p.max_speed_rad_s = units::rpm(max_speed_rpm);
  p.speed_scale = max_speed_rpm / map_max_speed_rpm;
  p.torque_scale = p.peak_torque_nm / map_peak_torque_nm;

  // Loss map L = P_dc - w T on the map's own axes (speeds >= 0, four-quadrant use by symmetry).
  const io::CsvGrid g = io::read_grid_csv(map_file, "speed_rpm/torque_Nm");
  if (g.row_axis.front() < 0)
    io::fail(map_file, g.lines.front(), "speed_rpm", "expected speeds >= 0 (the map is mirrored for reverse rotation), found " +
                                           std::to_string(g.row_axis.front()));
  std::vector<double> w = g.row_axis, loss = g.values;
  const std::size_t nt = g.column_axis.size();
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = units::rpm(w[i]);
    for (std::size_t j = 0; j < nt; ++j) {
      double& l = loss[i * nt + j];
      l -= w[i] * g.column_axis[j];
      if (l < 0)
        io::fail(map_file, g.lines[i], "column " + std::to_string(j + 2),
                 "expected electric input power >= mechanical power (loss >= 0), found a loss of " + std::to_string(l) +
                     " W at " + std::to_string(g.row_axis[i]) + " rpm, " + std::to_string(g.column_axis[j]) + " N m");
    }
  }
  p.map_loss_w = numerics::Table2D(w, g.column_axis, loss, numerics::Extrapolation::linear,
                                   map_file.filename().string() + " (loss)");
  return p;
}

}  // namespace hevsim::components
