#include "conventional/calibration.h"

#include <cmath>

#include "io/csv.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"

namespace hevsim::conventional {

namespace {

// One part of a regulated gear table: from_s,to_s,gear, contiguous from 0.
std::vector<GearInterval> read_gear_table(const std::filesystem::path& file, int gear_count) {
  const io::CsvTable csv = io::read_csv(file);
  const auto from = csv.column("from_s"), to = csv.column("to_s"), gear = csv.column("gear");
  std::vector<GearInterval> out;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double expected_from = i == 0 ? 0.0 : to[i - 1];
    if (from[i] != expected_from)
      io::fail(file, csv.lines[i], "from_s", "expected " + std::to_string(expected_from) +
                                                 " (intervals contiguous from 0), found " + std::to_string(from[i]));
    if (!(to[i] > from[i])) io::fail(file, csv.lines[i], "to_s", "expected a value above from_s, found " + std::to_string(to[i]));
    if (gear[i] != std::round(gear[i]) || gear[i] < 0 || gear[i] > gear_count)
      io::fail(file, csv.lines[i], "gear",
               "expected a whole gear 0 .. " + std::to_string(gear_count) + ", found " + std::to_string(gear[i]));
    out.push_back({from[i], to[i], static_cast<int>(gear[i])});
  }
  if (out.empty()) io::fail(file, 0, "", "expected at least one interval");
  return out;
}

}  // namespace

ConventionalCalibration load_conventional_calibration(const std::filesystem::path& file, int gear_count) {
  auto t = io::TomlReader::open(file);
  ConventionalCalibration c;
  auto cl = t.table("clutch");
  c.clutch_capacity_nm = cl.number("capacity_nm", io::Range{0.0, 1e5, true, false});
  c.shift_open_time_s = cl.number("shift_open_time_s", io::between(0.0, 5.0));
  c.declutch_below_rad_s = units::rpm(cl.number("declutch_below_rpm", io::Range{0.0, 20000.0, true, false}));
  c.reengage_torque_fraction = cl.number("reengage_torque_fraction", io::Range{0.0, 1.0, true, false});
  cl.finish();

  auto la = t.table("launch");
  c.launch_speed_rad_s = units::rpm(la.number("engine_speed_rpm", io::Range{0.0, 20000.0, true, false}));
  c.launch_full_pedal_speed_rad_s =
      units::rpm(la.number("full_pedal_engine_speed_rpm", io::Range{c.launch_speed_rad_s * units::rad_s_to_rpm, 20000.0}));
  c.speed_gain_per_s = la.number("speed_gain_per_s", io::Range{0.0, 1000.0, true, false});
  c.engage_pedal = la.number("engage_pedal", io::Range{0.0, 1.0, false, true});
  la.finish();

  auto id = t.table("idle");
  c.idle_gain_nm_per_rad_s = id.number("governor_gain_nm_per_rad_s", io::Range{0.0, 1000.0, true, false});
  id.finish();

  auto al = t.table("alternator");
  c.alternator_efficiency = al.number("efficiency", io::Range{0.0, 1.0, true, false});
  al.finish();

  auto sh = t.table("shift_schedule");
  const auto pedal = sh.numbers("pedal", io::fraction);
  auto to_rad_s = [](std::vector<double> rpm) {
    for (double& v : rpm) v = units::rpm(v);
    return rpm;
  };
  const auto up = sh.numbers("upshift_rpm", io::Range{0.0, 20000.0, true, false});
  const auto down = sh.numbers("downshift_rpm", io::Range{0.0, 20000.0, true, false});
  for (std::size_t i = 1; i < pedal.size(); ++i)
    if (!(pedal[i] > pedal[i - 1])) sh.fail("pedal", "expected strictly increasing pedals");
  if (up.size() != pedal.size()) sh.fail("upshift_rpm", "expected one value per pedal, found " + std::to_string(up.size()));
  if (down.size() != pedal.size())
    sh.fail("downshift_rpm", "expected one value per pedal, found " + std::to_string(down.size()));
  for (std::size_t i = 0; i < pedal.size(); ++i)
    if (!(down[i] < up[i])) sh.fail("downshift_rpm", "expected each downshift speed below its upshift speed");
  c.upshift_rad_s = numerics::Table1D(pedal, to_rad_s(up), numerics::Extrapolation::clamp, "upshift speed");
  c.downshift_rad_s = numerics::Table1D(pedal, to_rad_s(down), numerics::Extrapolation::clamp, "downshift speed");
  c.full_load_pedal = sh.number("full_load_pedal", io::Range{0.0, 1.0, true, false});
  c.min_time_in_gear_s = sh.number("min_time_in_gear_s", io::between(0.0, 60.0));
  c.upshift_margin = sh.number("upshift_margin", io::between(1.0, 3.0));
  c.kickdown_release_pedal = sh.number("kickdown_release_pedal", io::Range{0.0, c.full_load_pedal, true, false});
  sh.finish();

  for (auto& r : t.tables("regulated_gears")) {
    RegulatedGears g;
    g.cycle = r.string("cycle");
    const auto parts = r.strings("parts");
    if (parts.empty()) r.fail("parts", "expected at least one gear table");
    const auto dir = file.parent_path();
    for (const auto& p : parts) {
      const auto path = dir / p;
      if (!std::filesystem::exists(path)) r.fail("parts", "expected an existing file, found \"" + path.string() + "\"");
      for (auto iv : read_gear_table(path, gear_count)) {
        iv.from_s += g.duration_s;
        iv.to_s += g.duration_s;
        g.intervals.push_back(iv);
      }
      g.duration_s = g.intervals.back().to_s;
    }
    r.finish();
    c.regulated.push_back(std::move(g));
  }
  t.finish();
  return c;
}

int gear_count(const transmission::TransmissionDescription& gearbox) {
  int n = 0;
  for (int k = 1; k <= kMaxGears; ++k) {
    const std::string name = "gear_" + std::to_string(k);
    bool has = false;
    for (const auto& m : gearbox.modes) has = has || m.name == name;
    if (!has) break;
    n = k;
  }
  return n;
}

}  // namespace hevsim::conventional
