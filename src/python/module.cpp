// hevsim._core: the C++ side of the Python module `hevsim` (python/hevsim/ is the package; its
// __init__.py is the public face and documents the API, __init__.pyi types it).
//
// It binds at the level the command-line tool works at: vehicle::load_vehicle() into an
// immutable VehicleSpec, and the scenario functions the commands call (run_cycle on a
// freshly built vehicle, scenarios::run_fuel / combine, the performance tests, the
// transmission's figures, the sweep's spec, runs and table). Every summary goes through the
// same nlohmann::json the CLI prints with --json and is converted to Python objects from it, so
// the module's figures are the CLI's to the last digit. The GIL is released while a run steps.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <variant>
#include <vector>

#include "cycle/drive_cycle.h"
#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/output.h"
#include "io/toml_reader.h"
#include "numerics/units.h"
#include "scenarios/dimensioning.h"
#include "scenarios/fuel.h"
#include "scenarios/performance.h"
#include "scenarios/sweep.h"
#include "conventional/simulation.h"
#include "conventional/vehicle.h"
#include "hybrid/vehicle.h"
#include "hybrid/simulation.h"
#include "transmission/description.h"
#include "transmission/figures.h"
#include "transmission/transmission.h"
#include "vehicle/vehicle.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using nlohmann::json;

namespace hevsim::python {
namespace {

// ------------------------------------------------------------------ errors

// hevsim.DataError (python/hevsim/_errors.py: a ValueError with file, line and key). The C++
// DataError holds only its message, "file:line: key: what" (io::where); the place is read back
// from its front: a data file (.toml, .csv, or "<arrays>" for a cycle given as arrays), an
// optional line, then an optional key (a word without blanks or colons).
py::handle data_error_class;

struct Location {
  std::optional<std::string> file, key;
  std::optional<int> line;
};

Location locate(const std::string& message) {
  static const std::regex front(R"(^(.*?(?:\.toml|\.csv|<arrays>))(?::(\d+))?: (?:([^\s:]+): )?)");
  Location l;
  std::smatch m;
  if (std::regex_search(message, m, front)) {
    l.file = m[1].str();
    if (m[2].matched) l.line = std::stoi(m[2].str());
    if (m[3].matched) l.key = m[3].str();
  }
  return l;
}

[[noreturn]] void raise_data_error(const std::string& message, const Location& l) {
  py::object e = data_error_class(message, l.file, l.line, l.key);
  PyErr_SetObject(data_error_class.ptr(), e.ptr());
  throw py::error_already_set();
}

// An argument of a Python call refused (out of its range, an unknown override path): a
// DataError whose key is the argument's name (or the override's path), with no file.
struct ArgumentError : io::DataError {
  ArgumentError(const std::string& name, const std::string& what)
      : io::DataError(fmt::format("{}: {}", name, what)), key(name) {}
  std::string key;
};
[[noreturn]] void bad_argument(const std::string& name, const std::string& what) { throw ArgumentError(name, what); }

void check_range(const std::string& name, double x, double lo, double hi, const char* unit = "") {
  if (!(x >= lo && x <= hi))  // NaN fails too
    bad_argument(name, fmt::format("expected a number in {} .. {}{}{}, found {}", lo, hi, *unit ? " " : "", unit, x));
}
void check_range(const std::string& name, const std::optional<double>& x, double lo, double hi, const char* unit = "") {
  if (x) check_range(name, *x, lo, hi, unit);
}

// ------------------------------------------------------------------ json -> Python

// As json::dump() prints it: a non-finite number is null there, so None here.
py::object to_py(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list l;
      for (const auto& x : j) l.append(to_py(x));
      return l;
    }
    case json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_py(v);
      return d;
    }
    default: throw std::runtime_error("hevsim: unexpected JSON value (binary or discarded)");
  }
}

// ------------------------------------------------------------------ the vehicle

using OverrideValue = std::variant<bool, double>;  // bool first: a Python bool is also a number

// An immutable vehicle: the spec as loaded (shared, never changed: runs build their own
// simulated vehicle from it) and what it was loaded from, to show and to pickle it.
struct Vehicle {
  std::shared_ptr<const vehicle::VehicleSpec> spec;
  fs::path vehicle_toml;
  std::vector<std::pair<std::string, OverrideValue>> given;  // the overrides as given
  std::vector<io::TomlOverride> overrides;                   // resolved to their files
  std::optional<fs::path> dimensioning;                      // lifted limits: the definition used
};

// "ROLE.KEY" -> the override of KEY in ROLE's file, as a sweep spec's path (scenarios/sweep.cpp).
io::TomlOverride resolve_override(const fs::path& vehicle_toml, const std::string& path, const OverrideValue& value) {
  const auto dot = path.find('.');
  const fs::path target = dot == std::string::npos ? fs::path{} : vehicle::role_file(vehicle_toml, path.substr(0, dot));
  if (target.empty())
    bad_argument(path, fmt::format("unknown override path: expected ROLE.KEY with ROLE one of {}", vehicle::role_list));
  const std::string inner = path.substr(dot + 1);
  const bool boolean = std::holds_alternative<bool>(value);
  if (const auto why = io::override_problem(target, inner, boolean); !why.empty())
    bad_argument(path, "unknown override path: " + why);
  if (boolean) return {target, inner, 0.0, std::get<bool>(value)};
  return {target, inner, std::get<double>(value), std::nullopt};
}

// With lift_limits, the vehicle of a dimensioning run (`--lift-limits [--dimensioning FILE]` of
// the CLI): loaded with the definition's overrides (scenarios::load_lifted_vehicle), so not
// with overrides of the caller's as well.
Vehicle load_vehicle(const std::string& name_or_path, const std::vector<std::pair<std::string, OverrideValue>>& given,
                     bool lift_limits = false, const std::optional<std::string>& dimensioning = std::nullopt) {
  if (dimensioning && !lift_limits) bad_argument("dimensioning", "needs lift_limits=True");
  if (lift_limits && !given.empty())
    bad_argument("lift_limits", "not with overrides (the dimensioning definition's overrides make the lifted vehicle)");
  Vehicle v;
  v.vehicle_toml = io::resolve_vehicle(name_or_path);
  v.given = given;
  for (const auto& [path, value] : given) v.overrides.push_back(resolve_override(v.vehicle_toml, path, value));
  py::gil_scoped_release release;  // reading and checking every file of a vehicle
  if (lift_limits) {
    v.dimensioning = dimensioning ? fs::path(*dimensioning) : scenarios::default_dimensioning_file();
    auto lifted = scenarios::load_lifted_vehicle(scenarios::load_dimensioning(*v.dimensioning), v.vehicle_toml);
    if (lifted.architecture != vehicle::Architecture::power_split)
      throw io::DataError(fmt::format("lift_limits: {} is not a hybrid (no machines or battery to lift)", lifted.name));
    v.spec = std::make_shared<const vehicle::VehicleSpec>(std::move(lifted));
  } else {
    v.spec = std::make_shared<const vehicle::VehicleSpec>(vehicle::load_vehicle(v.vehicle_toml, v.overrides));
  }
  return v;
}

// ------------------------------------------------------------------ cycles

cycle::DriveCycle load_cycle_arg(const std::string& name_or_path, const std::optional<std::string>& csv_text) {
  if (!csv_text) return cycle::load_cycle(io::resolve_cycle(name_or_path));
  // Arrays, written as a cycle CSV by the package: the file's rules hold (line 2 = sample 0).
  auto c = cycle::parse_cycle(*csv_text, "<arrays>");
  c.name = name_or_path;
  return c;
}

py::dict series_to_numpy(const sim::TimeSeries& ts) {
  py::dict d;
  const auto n = static_cast<py::ssize_t>(ts.size());
  for (const auto& name : ts.names()) {
    const auto values = ts.column(name);
    if (ts.integer(name)) {  // modes, states, gears and flags
      py::array_t<std::int64_t> a(n);
      auto w = a.mutable_unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i) w(i) = static_cast<std::int64_t>(values[static_cast<std::size_t>(i)]);
      d[py::str(name)] = std::move(a);
    } else {
      py::array_t<double> a(n);
      auto w = a.mutable_unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i) w(i) = values[static_cast<std::size_t>(i)];
      d[py::str(name)] = std::move(a);
    }
  }
  return d;
}

// hevsim cycle VEHICLE CYCLE (src/cli/cmd_cycle.cpp): a freshly built vehicle of the
// vehicle's architecture, one run; the summary as the CLI's JSON, the series as arrays.
py::tuple run_cycle(const Vehicle& v, const std::string& cycle_name, const std::optional<std::string>& csv_text,
                    double soc_start, double engine_temp_c, double dt_s, int repeat, std::optional<double> mass_kg,
                    bool record) {
  check_range("soc_start", soc_start, 0.0, 1.0);
  check_range("engine_temp_c", engine_temp_c, -40.0, 130.0, "C");
  check_range("dt_s", dt_s, sim::min_step_s, sim::max_step_s, "s");
  check_range("mass_kg", mass_kg, components::min_mass_kg, components::max_mass_kg, "kg");
  if (repeat < 1 || repeat > 1000) bad_argument("repeat", fmt::format("expected a whole number in 1 .. 1000, found {}", repeat));
  sim::RunResult result;
  {
    py::gil_scoped_release release;
    const auto trace = load_cycle_arg(cycle_name, csv_text);
    vehicle::BuildOptions build;
    if (mass_kg) build.mass_kg = *mass_kg;
    sim::RunOptions run;
    run.soc_start = soc_start;
    run.engine_temp_c = engine_temp_c;
    run.repeat = repeat;
    run.dt_s = dt_s;
    run.record = record;
    if (v.spec->architecture == vehicle::Architecture::conventional) {
      auto car = conventional::ConventionalVehicle::build(*v.spec, build);
      result = run_cycle(*car, trace, run);
    } else {
      auto car = hybrid::HybridVehicle::build(*v.spec, build);
      result = run_cycle(*car, trace, run);
    }
  }
  return py::make_tuple(to_py(result.summary.to_json()), series_to_numpy(result.series));
}

// ------------------------------------------------------------------ fuel (src/cli/cmd_fuel.cpp)

namespace sc = scenarios;

struct FuelArgs {
  std::vector<std::string> methods;
  std::vector<double> soc;
  std::optional<double> engine_temp_c, soc_tolerance, multicycle_soc, balanced_tolerance;
  std::optional<int> max_repeats;
};

py::object fuel(const Vehicle& v, const std::optional<std::string>& cycle_arg, bool matrix_all, FuelArgs a,
                double dt_s, std::optional<double> mass_kg, const std::optional<std::string>& matrix_file) {
  if (matrix_all == cycle_arg.has_value()) bad_argument("fuel", "give either a cycle or matrix=True");
  for (double s : a.soc) check_range("soc", s, 0.01, 0.99);
  check_range("engine_temp_c", a.engine_temp_c, -40.0, 130.0, "C");
  check_range("soc_tolerance", a.soc_tolerance, 1e-6, 0.1);
  check_range("multicycle_soc", a.multicycle_soc, 0.01, 0.99);
  check_range("balanced_tolerance", a.balanced_tolerance, 1e-6, 0.1);
  if (a.max_repeats && (*a.max_repeats < 2 || *a.max_repeats > 100))
    bad_argument("max_repeats", fmt::format("expected a whole number in 2 .. 100, found {}", *a.max_repeats));
  check_range("dt_s", dt_s, sim::min_step_s, sim::max_step_s, "s");
  check_range("mass_kg", mass_kg, components::min_mass_kg, components::max_mass_kg, "kg");
  if (a.soc.size() == 1) bad_argument("soc", "expected at least 2 start SOCs for a regression");
  for (const auto& m : a.methods)
    if (m != "all" && m != "regression" && m != "multicycle" && m != "balanced")
      bad_argument("method", fmt::format("expected regression, multicycle, balanced or all, found \"{}\"", m));
  sc::FuelOverrides o;
  o.soc_list = a.soc;
  o.methods = sc::parse_fuel_methods(a.methods);
  o.engine_temp_c = a.engine_temp_c;
  o.soc_tolerance = a.soc_tolerance;
  o.multicycle_soc = a.multicycle_soc;
  o.max_repeats = a.max_repeats;
  o.balanced_tolerance = a.balanced_tolerance;
  json out;
  {
    py::gil_scoped_release release;
    const auto matrix = sc::load_fuel_matrix(matrix_file ? fs::path(*matrix_file) : sc::default_fuel_matrix_file());
    sc::FuelRunner runner;
    runner.spec = v.spec.get();
    runner.mass_kg = mass_kg;
    runner.dt_s = dt_s;
    out = sc::run_fuel_request(runner, matrix, matrix_all ? std::string() : *cycle_arg, o).json;
  }
  return to_py(out);
}

// ------------------------------------------------------------------ perf (src/cli/cmd_perf.cpp)

struct PerfArgs {
  std::optional<double> from_kmh, to_kmh, speed_kmh, mass_kg, soc_start, engine_temp_c, dt_s;
  std::optional<std::string> tests;
};

py::object perf(const Vehicle& v, const std::string& test, const PerfArgs& a) {
  static const std::vector<std::string> tests = {"accel", "top-speed", "grade", "takeoff", "traction", "summary"};
  if (std::find(tests.begin(), tests.end(), test) == tests.end())
    bad_argument("test", fmt::format("expected accel, top-speed, grade, takeoff, traction or summary, found \"{}\"", test));
  if ((a.from_kmh || a.to_kmh) && test != "accel") bad_argument("from_kmh", "from_kmh and to_kmh are for test=\"accel\"");
  if (a.speed_kmh && test != "grade") bad_argument("speed_kmh", "speed_kmh is for test=\"grade\"");
  check_range("from_kmh", a.from_kmh, 0.0, 300.0, "km/h");
  check_range("to_kmh", a.to_kmh, 1.0, 400.0, "km/h");
  check_range("speed_kmh", a.speed_kmh, 1.0, 300.0, "km/h");
  check_range("mass_kg", a.mass_kg, components::min_mass_kg, components::max_mass_kg, "kg");
  check_range("soc_start", a.soc_start, 0.0, 1.0);
  check_range("engine_temp_c", a.engine_temp_c, -40.0, 130.0, "C");
  check_range("dt_s", a.dt_s, sim::min_step_s, sim::max_step_s, "s");
  json j;
  {
    py::gil_scoped_release release;
    const auto& spec = *v.spec;
    const auto def =
        sc::load_performance_definition(a.tests ? fs::path(*a.tests) : sc::default_performance_file());
    sc::PerformanceConditions c = sc::default_conditions(spec, def);
    if (a.mass_kg) c.mass_kg = *a.mass_kg;
    if (a.soc_start) c.soc_start = *a.soc_start;
    if (a.engine_temp_c) c.engine_temp_c = *a.engine_temp_c;
    if (a.dt_s) {
      c.dt_s = *a.dt_s;
      c.record_interval_s = std::max(c.record_interval_s, c.dt_s);
    }
    if (test == "accel") {
      const double from = a.from_kmh.value_or(def.acceleration.standing_from_kmh);
      const double to = a.to_kmh.value_or(def.acceleration.standing_to_kmh);
      if (!(to > from)) throw io::DataError(fmt::format("--to ({} km/h) must be greater than --from ({} km/h)", to, from));
      j = sc::run_acceleration(spec, def, c, from, to).to_json();
    } else if (test == "top-speed") {
      j = sc::run_top_speed(spec, def, c).to_json();
    } else if (test == "grade") {
      j = sc::run_grade_at_speed(spec, def, c, a.speed_kmh.value_or(def.grade.speed_kmh)).to_json();
    } else if (test == "takeoff") {
      j = sc::run_takeoff(spec, def, c).to_json();
    } else if (test == "traction") {
      j = sc::run_traction(spec, def, c).to_json();
    } else {
      j = json::array();
      for (const auto& r : sc::run_summary(spec, def, c)) j.push_back(r.to_json());
    }
  }
  return to_py(j);
}

// ------------------------------------------------------------------ transmission (src/cli/cmd_transmission.cpp)

py::object transmission_figures(const Vehicle& v, bool diagram, std::optional<double> wheel_radius_m,
                                double engine_rpm, double vehicle_kmh) {
  using namespace hevsim::transmission;
  check_range("wheel_radius_m", wheel_radius_m, 0.1, 2.0, "m");
  check_range("engine_rpm", engine_rpm, 1.0, 20000.0, "rpm");
  check_range("vehicle_kmh", vehicle_kmh, 1.0, 500.0, "km/h");
  json j;
  {
    py::gil_scoped_release release;
    // The transmission as the vehicle was loaded (its overrides included).
    const Transmission t(v.spec->transmission);
    FigureInputs in;
    in.wheel_radius_m = wheel_radius_m.value_or(v.spec->body.wheel_radius_m);
    in.shift_engine_speed_rpm = engine_rpm;
    in.lockup_vehicle_speed_kmh = vehicle_kmh;
    j = transmission_json(t, in, diagram);
    j["vehicle"] = v.spec->file.string();
    j["transmission_file"] = v.spec->transmission_file.string();
  }
  return to_py(j);
}

// ------------------------------------------------------------------ sweeps

struct Sweep {
  std::shared_ptr<const sc::SweepSpec> spec;
};

// One run of a sweep (job = variant x cycles + cycle, the row's index in the table). It is
// scenarios::run_sweep on a spec of that one variant and cycle with one thread, so that the row
// comes from the very code `hevsim sweep` runs (a refused variant is a row with its error).
sc::SweepRow sweep_job(const Sweep& s, std::size_t job) {
  const auto& spec = *s.spec;
  const std::size_t runs = spec.variants.size() * spec.cycles.size();
  if (job >= runs) throw py::index_error(fmt::format("sweep job {}: the sweep has {} runs", job, runs));
  const std::size_t variant = job / spec.cycles.size();
  sc::SweepSpec one;  // field by field, not a copy of every variant per run (a new field of SweepSpec goes here too)
  one.file = spec.file;
  one.vehicle_toml = spec.vehicle_toml;
  one.soc_start = spec.soc_start;
  one.parameters = spec.parameters;
  one.cycles = {spec.cycles[job % spec.cycles.size()]};
  one.variants = {spec.variants[variant]};
  one.variant_values = {spec.variant_values[variant]};
  py::gil_scoped_release release;
  auto rows = sc::run_sweep(one, 1);
  rows.at(0).variant = variant;
  return rows.at(0);
}

std::vector<sc::SweepRow> rows_in_order(const Sweep& s, const std::vector<sc::SweepRow>& rows) {
  const std::size_t runs = s.spec->variants.size() * s.spec->cycles.size();
  if (rows.size() != runs) throw py::value_error(fmt::format("sweep table: expected {} rows, found {}", runs, rows.size()));
  return rows;
}

// The row's fields, in one tuple (pickling: rows cross from Dask workers to the client; a
// Python float pickles as its 8 bytes, so the table is the same byte for byte).
py::tuple row_state(const sc::SweepRow& r) {
  return py::make_tuple(r.variant, r.cycle, r.values, r.ok, r.error, r.fuel_g, r.fuel_l_per_100km, r.co2_g_per_km,
                        r.soc_end, r.delta_soc, r.trace_error_max_kmh, r.missed_s, r.engine_starts);
}

sc::SweepRow row_from_state(const py::tuple& t) {
  if (t.size() != 13) throw std::runtime_error("SweepRow: expected a state of 13 fields");
  sc::SweepRow r;
  r.variant = t[0].cast<std::size_t>();
  r.cycle = t[1].cast<std::string>();
  r.values = t[2].cast<std::vector<double>>();
  r.ok = t[3].cast<bool>();
  r.error = t[4].cast<std::string>();
  r.fuel_g = t[5].cast<double>();
  r.fuel_l_per_100km = t[6].cast<double>();
  r.co2_g_per_km = t[7].cast<double>();
  r.soc_end = t[8].cast<double>();
  r.delta_soc = t[9].cast<double>();
  r.trace_error_max_kmh = t[10].cast<double>();
  r.missed_s = t[11].cast<double>();
  r.engine_starts = t[12].cast<int>();
  return r;
}

std::string path_text(const py::object& p) { return py::str(py::module_::import("os").attr("fspath")(p)); }

}  // namespace
}  // namespace hevsim::python

PYBIND11_MODULE(_core, m) {
  using namespace hevsim::python;
  namespace sc = hevsim::scenarios;
  m.doc() = "hevsim's C++ core (the package hevsim is its public face: import hevsim).";

  // Kept for the life of the process (never released: the translator may run at exit).
  data_error_class = py::object(py::module_::import("hevsim._errors").attr("DataError")).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ArgumentError& e) {
      raise_data_error(e.what(), Location{std::nullopt, e.key, std::nullopt});
    } catch (const hevsim::io::DataError& e) {
      raise_data_error(e.what(), locate(e.what()));
    }
  });

  m.def("locate", [](const std::string& message) {
    const auto l = locate(message);
    return py::make_tuple(l.file, l.line, l.key);
  }, "The (file, line, key) at the front of an error message 'file:line: key: ...' (None where absent).");

  py::class_<Vehicle>(m, "Vehicle", "A vehicle as loaded (immutable): hevsim.load_vehicle() makes one.")
      .def_property_readonly("name", [](const Vehicle& v) { return v.spec->name; }, "The vehicle's name (vehicle.toml).")
      .def_property_readonly("description", [](const Vehicle& v) { return v.spec->description; })
      .def_property_readonly("architecture", [](const Vehicle& v) { return std::string(hevsim::vehicle::to_string(v.spec->architecture)); },
                             "\"power-split\" or \"conventional\".")
      .def_property_readonly("file", [](const Vehicle& v) { return v.vehicle_toml; }, "The vehicle.toml it was loaded from.")
      .def_property_readonly("overrides", [](const Vehicle& v) {
        py::dict d;
        for (const auto& [k, x] : v.given) std::visit([&](auto y) { d[py::str(k)] = y; }, x);
        return d;
      }, "The overrides it was loaded with (a copy: the vehicle does not change).")
      .def("key_figures", [](const Vehicle& v) { return to_py(hevsim::vehicle::key_figures(*v.spec)); },
           "Masses, engine, machine and battery ratings, road load at 50/90/120 km/h (as `hevsim check`).")
      .def("__repr__", [](const Vehicle& v) {
        return fmt::format("<hevsim.Vehicle {} ({}), {}{}{}>", v.spec->name, hevsim::vehicle::to_string(v.spec->architecture),
                           v.vehicle_toml.string(), v.given.empty() ? "" : fmt::format(", overrides: {}", v.given.size()),
                           v.dimensioning ? ", limits lifted" : "");
      })
      .def_property_readonly("dimensioning", [](const Vehicle& v) { return v.dimensioning; },
                             "The dimensioning definition whose lifted limits the vehicle has (None: its own limits).")
      .def(py::pickle([](const Vehicle& v) {
                        std::optional<std::string> dim;
                        if (v.dimensioning) dim = v.dimensioning->string();
                        return py::make_tuple(v.vehicle_toml.string(), v.given, dim);
                      },
                      [](const py::tuple& t) {
                        // Loaded again from its files: a pickled vehicle is its source, not a copy of its data.
                        const auto dim = t[2].cast<std::optional<std::string>>();
                        return load_vehicle(t[0].cast<std::string>(),
                                            t[1].cast<std::vector<std::pair<std::string, OverrideValue>>>(), dim.has_value(), dim);
                      }));

  m.def("load_vehicle", [](const py::object& name_or_path, const std::vector<std::pair<std::string, OverrideValue>>& overrides,
                           bool lift_limits, const std::optional<std::string>& dimensioning) {
    return load_vehicle(path_text(name_or_path), overrides, lift_limits, dimensioning);
  }, py::arg("name_or_path"), py::arg("overrides"), py::arg("lift_limits"), py::arg("dimensioning"));

  m.def("run_cycle", &run_cycle, py::arg("vehicle"), py::arg("cycle"), py::arg("csv_text"), py::arg("soc_start"),
        py::arg("engine_temp_c"), py::arg("dt_s"), py::arg("repeat"), py::arg("mass_kg"), py::arg("record"));

  m.def("fuel", [](const Vehicle& v, const std::optional<std::string>& cycle, bool matrix, const std::vector<std::string>& methods,
                   const std::vector<double>& soc, std::optional<double> engine_temp_c, std::optional<double> soc_tolerance,
                   std::optional<int> max_repeats, std::optional<double> multicycle_soc, std::optional<double> balanced_tolerance,
                   double dt_s, std::optional<double> mass_kg, const std::optional<std::string>& matrix_file) {
    FuelArgs a{methods, soc, engine_temp_c, soc_tolerance, multicycle_soc, balanced_tolerance, max_repeats};
    return fuel(v, cycle, matrix, a, dt_s, mass_kg, matrix_file);
  }, py::arg("vehicle"), py::arg("cycle"), py::arg("matrix"), py::arg("methods"), py::arg("soc"), py::arg("engine_temp_c"),
     py::arg("soc_tolerance"), py::arg("max_repeats"), py::arg("multicycle_soc"), py::arg("balanced_tolerance"),
     py::arg("dt_s"), py::arg("mass_kg"), py::arg("matrix_file"));

  m.def("perf", [](const Vehicle& v, const std::string& test, std::optional<double> from_kmh, std::optional<double> to_kmh,
                   std::optional<double> speed_kmh, std::optional<double> mass_kg, std::optional<double> soc_start,
                   std::optional<double> engine_temp_c, std::optional<double> dt_s, const std::optional<std::string>& tests) {
    return perf(v, test, PerfArgs{from_kmh, to_kmh, speed_kmh, mass_kg, soc_start, engine_temp_c, dt_s, tests});
  }, py::arg("vehicle"), py::arg("test"), py::arg("from_kmh"), py::arg("to_kmh"), py::arg("speed_kmh"), py::arg("mass_kg"),
     py::arg("soc_start"), py::arg("engine_temp_c"), py::arg("dt_s"), py::arg("tests"));

  m.def("transmission", &transmission_figures, py::arg("vehicle"), py::arg("diagram"), py::arg("wheel_radius_m"),
        py::arg("engine_rpm"), py::arg("vehicle_kmh"));

  m.def("shipped_vehicles", &hevsim::io::shipped_vehicles, "The names of the shipped vehicles.");
  m.def("shipped_cycles", &hevsim::io::shipped_cycles, "The names of the shipped drive cycles.");
  m.def("data_dir", &hevsim::io::data_dir, "The data folder ($HEVSIM_DATA, else the repository's data/).");
  m.def("write_file_atomic", [](const py::object& path, const std::string& text) {
    const fs::path p = path_text(path);
    hevsim::io::check_output_file(p);
    hevsim::io::write_file_atomic(p, text);
  }, py::arg("path"), py::arg("text"), "Writes a file as hevsim does (a temporary file renamed over it).");

  py::class_<sc::SweepRow>(m, "SweepRow", "One row of a sweep's table: a variant on a cycle.")
      .def_readonly("variant", &sc::SweepRow::variant)
      .def_readonly("cycle", &sc::SweepRow::cycle)
      .def_readonly("values", &sc::SweepRow::values)
      .def_readonly("ok", &sc::SweepRow::ok)
      .def_readonly("error", &sc::SweepRow::error)
      .def_readonly("fuel_g", &sc::SweepRow::fuel_g)
      .def_readonly("fuel_l_per_100km", &sc::SweepRow::fuel_l_per_100km)
      .def_readonly("co2_g_per_km", &sc::SweepRow::co2_g_per_km)
      .def_readonly("soc_end", &sc::SweepRow::soc_end)
      .def_readonly("delta_soc", &sc::SweepRow::delta_soc)
      .def_readonly("trace_error_max_kmh", &sc::SweepRow::trace_error_max_kmh)
      .def_readonly("trace_missed_s", &sc::SweepRow::missed_s)
      .def_readonly("engine_starts", &sc::SweepRow::engine_starts)
      .def("__repr__", [](const sc::SweepRow& r) {
        return r.ok ? fmt::format("<hevsim.SweepRow variant {} on {}: {} l/100 km>", r.variant, r.cycle, r.fuel_l_per_100km)
                    : fmt::format("<hevsim.SweepRow variant {} on {}: error {}>", r.variant, r.cycle, r.error);
      })
      .def(py::pickle([](const sc::SweepRow& r) { return row_state(r); }, [](const py::tuple& t) { return row_from_state(t); }));

  py::class_<Sweep>(m, "SweepSpec", "A sweep spec as loaded (immutable): its variants expanded as `hevsim sweep` does.")
      .def_property_readonly("file", [](const Sweep& s) { return s.spec->file; })
      .def_property_readonly("vehicle", [](const Sweep& s) { return s.spec->vehicle_toml; })
      .def_property_readonly("cycles", [](const Sweep& s) { return s.spec->cycles; })
      .def_property_readonly("soc_start", [](const Sweep& s) { return s.spec->soc_start; })
      .def_property_readonly("parameters", [](const Sweep& s) {
        std::vector<std::string> p;
        for (const auto& x : s.spec->parameters) p.push_back(x.path);
        return p;
      })
      .def_property_readonly("variant_values", [](const Sweep& s) { return s.spec->variant_values; })
      .def_property_readonly("runs", [](const Sweep& s) { return s.spec->variants.size() * s.spec->cycles.size(); },
                             "Variants times cycles: the table's rows, job i = variant i // len(cycles) on cycle i % len(cycles).")
      .def("__repr__", [](const Sweep& s) {
        return fmt::format("<hevsim.SweepSpec {}: {} variants on {} cycles>", s.spec->file.string(), s.spec->variants.size(),
                           s.spec->cycles.size());
      });

  m.def("load_sweep", [](const py::object& path) {
    const fs::path p = path_text(path);
    py::gil_scoped_release release;
    return Sweep{std::make_shared<const sc::SweepSpec>(sc::load_sweep(p))};
  }, py::arg("spec"));
  m.def("sweep_job", &sweep_job, py::arg("spec"), py::arg("job"));
  m.def("run_sweep", [](const Sweep& s, unsigned threads) {
    py::gil_scoped_release release;
    return sc::run_sweep(*s.spec, threads);
  }, py::arg("spec"), py::arg("threads"), "The whole sweep in this process on `threads` threads (0: all cores), as `hevsim sweep`.");
  m.def("sweep_outputs", [](const Sweep& s, const std::vector<sc::SweepRow>& rows) {
    const auto ordered = rows_in_order(s, rows);
    const auto j = sc::sweep_json(*s.spec, ordered);
    return py::make_tuple(sc::sweep_csv(*s.spec, ordered), j.dump(2) + "\n", to_py(j));
  }, py::arg("spec"), py::arg("rows"), "(sweep.csv text, sweep.json text, the JSON as Python objects) of the rows in table order.");
}
