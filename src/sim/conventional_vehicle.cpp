#include "sim/conventional_vehicle.h"

#include <cmath>

#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"

namespace hevsim::sim {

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
  c.clutch_capacity_nm = cl.number("capacity_nm", io::positive);
  c.shift_open_time_s = cl.number("shift_open_time_s", io::between(0.0, 5.0));
  c.declutch_below_rad_s = units::rpm(cl.number("declutch_below_rpm", io::positive));
  c.reengage_torque_fraction = cl.number("reengage_torque_fraction", io::Range{0.0, 1.0, true, false});
  cl.finish();

  auto la = t.table("launch");
  c.launch_speed_rad_s = units::rpm(la.number("engine_speed_rpm", io::positive));
  c.launch_full_pedal_speed_rad_s =
      units::rpm(la.number("full_pedal_engine_speed_rpm", io::Range{c.launch_speed_rad_s * units::rad_s_to_rpm, 1e5}));
  c.speed_gain_per_s = la.number("speed_gain_per_s", io::positive);
  c.engage_pedal = la.number("engage_pedal", io::Range{0.0, 1.0, false, true});
  la.finish();

  auto id = t.table("idle");
  c.idle_gain_nm_per_rad_s = id.number("governor_gain_nm_per_rad_s", io::positive);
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
  const auto up = sh.numbers("upshift_rpm", io::positive);
  const auto down = sh.numbers("downshift_rpm", io::positive);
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
  c.min_time_in_gear_s = sh.number("min_time_in_gear_s", io::non_negative);
  c.upshift_margin = sh.number("upshift_margin", io::between(1.0, 3.0));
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

ConventionalVehicle::ConventionalVehicle(vehicle::VehicleSpec spec, const BuildOptions& options)
    : engine(*spec.engine),
      transmission(transmission::Transmission::load(spec.transmission_file)),
      driver_params(driver::load_driver(options.driver_file.empty() ? io::data_dir() / "drivers" / "default.toml"
                                                                    : options.driver_file)),
      spec_(std::move(spec)) {
  using transmission::Role;
  const auto& tf = spec_.transmission_file;
  mass_kg_ = options.mass_kg.value_or(spec_.body.test_mass_kg);
  if (!(mass_kg_ > 0.0)) throw io::DataError("--mass-kg: expected a positive mass, found " + std::to_string(mass_kg_));
  m_engine = transmission.role_index(Role::engine);
  m_wheels = transmission.role_index(Role::wheels);
  m_input = transmission.member_index("input");
  for (int k = 1; k <= kMaxGears; ++k) {
    const std::string closed = "gear_" + std::to_string(k);
    bool has = false;
    for (const auto& m : transmission.description().modes) has = has || m.name == closed;
    if (!has) break;
    gear_count = k;
    closed_mode[static_cast<std::size_t>(k)] = transmission.mode_index(closed);
    open_mode[static_cast<std::size_t>(k)] = transmission.mode_index(closed + "_open");
    const double r = transmission.member_ratio(closed_mode[static_cast<std::size_t>(k)], m_engine, m_wheels);
    if (!(std::isfinite(r) && r > 0.0))
      throw io::DataError(tf.string() + ": mode " + closed + ": expected a fixed forward ratio engine/wheels");
    overall_ratio[static_cast<std::size_t>(k)] = r;
  }
  if (gear_count == 0) throw io::DataError(tf.string() + ": modes: expected modes gear_1, gear_1_open, ...");
  for (int k = 2; k <= gear_count; ++k)
    if (!(overall_ratio[static_cast<std::size_t>(k)] < overall_ratio[static_cast<std::size_t>(k - 1)]))
      throw io::DataError(tf.string() + ": modes: expected gear ratios falling from gear 1 up");
  calibration = load_conventional_calibration(spec_.control_file, gear_count);

  transmission.add_external_inertia(m_engine, engine.params().inertia_kg_m2);
  const double r = spec_.body.wheel_radius_m;
  transmission.add_external_inertia(m_wheels, mass_kg_ * r * r + spec_.body.wheel_inertia_kg_m2);
}

std::unique_ptr<ConventionalVehicle> ConventionalVehicle::build(const vehicle::VehicleSpec& spec,
                                                                const BuildOptions& options) {
  if (spec.architecture != vehicle::Architecture::conventional)
    throw io::DataError(spec.file.string() + ": architecture: expected \"conventional\" for the conventional simulation, found \"" +
                        vehicle::to_string(spec.architecture) + "\"");
  if (!spec.engine) throw io::DataError(spec.file.string() + ": engine: a conventional car needs an engine");
  return std::unique_ptr<ConventionalVehicle>(new ConventionalVehicle(spec, options));
}

driver::DriverVehicleFeel ConventionalVehicle::driver_feel() const {
  const auto& b = spec_.body;
  return driver::feel_for(mass_kg_, b.wheel_radius_m, b.wheel_inertia_kg_m2, b.rolling_resistance_coefficient,
                          b.gravity_m_s2, b.air_density_kg_m3, b.drag_coefficient * b.frontal_area_m2,
                          b.friction_brake_max_torque_nm);
}

int ConventionalVehicle::gear_of(std::size_t mode) const {
  for (int k = 1; k <= gear_count; ++k)
    if (closed_mode[static_cast<std::size_t>(k)] == mode || open_mode[static_cast<std::size_t>(k)] == mode) return k;
  return 0;
}

bool ConventionalVehicle::clutch_engaged_in(std::size_t mode) const {
  for (int k = 1; k <= gear_count; ++k)
    if (closed_mode[static_cast<std::size_t>(k)] == mode) return true;
  return false;
}

double ConventionalVehicle::kmh_per_1000_rpm(int gear) const {
  return units::rpm(1000.0) / overall_ratio[static_cast<std::size_t>(gear)] * spec_.body.wheel_radius_m * units::m_s_to_kmh;
}

}  // namespace hevsim::sim
