#include "scenarios/sweep.h"

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "scenarios/scenario.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {

namespace fs = std::filesystem;

SweepSpec load_sweep(const fs::path& spec_toml) {
  SweepSpec s;
  s.file = spec_toml;
  auto r = io::TomlReader::open(spec_toml);
  try {
    s.vehicle_toml = io::resolve_vehicle(r.string("vehicle"));
  } catch (const io::DataError& e) {
    r.fail("vehicle", e.what());
  }
  for (const auto& c : r.strings("cycles")) {
    try {
      s.cycles.push_back(io::resolve_cycle(c));
    } catch (const io::DataError& e) {
      r.fail("cycles", e.what());
    }
  }
  if (s.cycles.empty()) r.fail("cycles", "expected at least one cycle");
  s.soc_start = r.number_or("soc_start", 0.6, io::fraction);
  const std::string combine = r.has("combine") ? r.choice("combine", {"grid", "list"}) : "grid";

  // The vehicle's files by role (the base data the paths refer to), one per parameter.
  std::vector<fs::path> targets;
  auto v = r.table("variants");
  for (const auto& key : v.keys()) {
    const auto dot = key.find('.');
    const fs::path target = dot == std::string::npos ? fs::path{} : role_file(s.vehicle_toml, key.substr(0, dot));
    if (target.empty())
      v.fail(key, std::string("unknown path: expected ROLE.KEY with ROLE one of ") + role_list);
    const std::string inner = key.substr(dot + 1);
    if (const auto why = io::override_problem(target, inner); !why.empty()) v.fail(key, "unknown path: " + why);
    SweepParameter p{key, v.numbers(key)};
    if (p.values.empty()) v.fail(key, "expected at least one value");
    s.parameters.push_back(std::move(p));
    targets.push_back(target);
  }
  v.finish();
  r.finish();

  // Variants: the grid (last parameter fastest) or the list (all the same length).
  std::size_t count = 1;
  if (combine == "list") {
    count = s.parameters.empty() ? 1 : s.parameters.front().values.size();
    for (const auto& p : s.parameters)
      if (p.values.size() != count)
        io::fail(spec_toml, v.line_of(p.path), "variants." + p.path,
                 fmt::format("combine = \"list\" needs {} values (as the first parameter), found {}", count,
                             p.values.size()));
  } else {
    // Counted without overflow: a product beyond the limit stops the count (16^16 would wrap to 0).
    for (const auto& p : s.parameters) {
      if (count > max_sweep_runs / p.values.size())
        io::fail(spec_toml, v.line(), "variants",
                 fmt::format("the grid has more than {} variants (at most {} runs, variants times cycles, are run; "
                             "use fewer values or combine = \"list\")",
                             max_sweep_runs, max_sweep_runs));
      count *= p.values.size();
    }
  }
  if (count > max_sweep_runs / s.cycles.size())
    io::fail(spec_toml, v.line(), "variants",
             fmt::format("{} variants on {} cycles are {} runs, more than the {} a sweep may run (use fewer values or "
                         "cycles)",
                         count, s.cycles.size(), count * s.cycles.size(), max_sweep_runs));
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<io::TomlOverride> ovr;
    std::vector<double> vals;
    std::size_t rest = i;
    std::vector<std::size_t> pick(s.parameters.size());
    for (std::size_t k = s.parameters.size(); k-- > 0;) {
      const auto n = s.parameters[k].values.size();
      pick[k] = combine == "list" ? i : rest % n;
      rest /= n;
    }
    for (std::size_t k = 0; k < s.parameters.size(); ++k) {
      const auto& path = s.parameters[k].path;
      const auto dot = path.find('.');
      const double x = s.parameters[k].values[pick[k]];
      ovr.push_back({targets[k], path.substr(dot + 1), x, std::nullopt});
      vals.push_back(x);
    }
    s.variants.push_back(std::move(ovr));
    s.variant_values.push_back(std::move(vals));
  }
  return s;
}

namespace {
SweepRow run_one(const SweepSpec& s, std::size_t variant, const cycle::DriveCycle& c) {
  SweepRow row;
  row.variant = variant;
  row.cycle = c.name;
  row.values = s.variant_values[variant];
  try {
    auto car = build_hybrid(vehicle::load_vehicle(s.vehicle_toml, s.variants[variant]));
    sim::RunOptions o;
    o.record = false;  // summaries only: memory does not grow with the number of runs
    o.soc_start = s.soc_start;
    const auto r = run_cycle(*car, c, o);
    const auto& m = r.summary;
    row.ok = true;
    row.fuel_g = m.fuel_g;
    row.fuel_l_per_100km = m.fuel_l_per_100km;
    row.co2_g_per_km = m.co2_g_per_km;
    row.soc_end = m.soc_end;
    row.delta_soc = m.soc_end - m.soc_start;
    row.trace_error_max_kmh = m.trace_error_max_kmh;
    row.missed_s = m.missed_s;
    row.engine_starts = m.engine_starts;
  } catch (const std::exception& e) {
    row.ok = false;
    row.error = e.what();
  }
  return row;
}
}  // namespace

std::vector<SweepRow> run_sweep(const SweepSpec& s, unsigned threads,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<cycle::DriveCycle> cycles;
  for (const auto& f : s.cycles) cycles.push_back(cycle::load_cycle(f));
  const std::size_t total = s.variants.size() * cycles.size();
  std::vector<SweepRow> rows(total);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(total, 1)));

  // Work stealing by a shared counter; each job writes only its own row (index = job), so
  // the table is the same whatever the thread count and the scheduling.
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex m;
  std::condition_variable cv;
  auto worker = [&] {
    for (std::size_t j; (j = next.fetch_add(1)) < total;) {
      rows[j] = run_one(s, j / cycles.size(), cycles[j % cycles.size()]);
      done.fetch_add(1);
      cv.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  {
    std::unique_lock lock(m);
    std::size_t shown = static_cast<std::size_t>(-1);
    while (true) {
      const std::size_t d = done.load();
      if (progress && d != shown) progress(d, total);
      shown = d;
      if (d >= total) break;
      cv.wait_for(lock, std::chrono::milliseconds(100));
    }
  }
  for (auto& t : pool) t.join();
  return rows;
}

namespace {
std::string csv_escape(const std::string& x) {
  std::string out = "\"";
  for (char ch : x) {
    if (ch == '"') out += '"';
    out += ch == '\n' ? ' ' : ch;
  }
  return out + "\"";
}
}  // namespace

std::string sweep_csv(const SweepSpec& s, const std::vector<SweepRow>& rows) {
  std::ostringstream o;
  o << "variant,cycle";
  for (const auto& p : s.parameters) o << ',' << p.path;
  o << ",ok,fuel_g,fuel_l_per_100km,co2_g_per_km,soc_end,delta_soc,trace_error_max_kmh,trace_missed_s,engine_starts,error\n";
  for (const auto& r : rows) {
    o << r.variant << ',' << r.cycle;
    for (double x : r.values) o << ',' << fmt::format("{}", x);
    o << ',' << (r.ok ? 1 : 0);
    for (double x : {r.fuel_g, r.fuel_l_per_100km, r.co2_g_per_km, r.soc_end, r.delta_soc, r.trace_error_max_kmh,
                     r.missed_s})
      o << ',' << (r.ok ? fmt::format("{}", x) : "");
    o << ',' << (r.ok ? std::to_string(r.engine_starts) : "") << ',' << (r.ok ? "" : csv_escape(r.error)) << '\n';
  }
  return o.str();
}

nlohmann::json sweep_json(const SweepSpec& s, const std::vector<SweepRow>& rows) {
  nlohmann::json j;
  j["spec"] = s.file.string();
  j["vehicle"] = s.vehicle_toml.string();
  j["parameters"] = nlohmann::json::array();
  for (const auto& p : s.parameters) j["parameters"].push_back(p.path);
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json x{{"variant", r.variant}, {"cycle", r.cycle}, {"ok", r.ok}};
    for (std::size_t k = 0; k < s.parameters.size(); ++k) x["values"][s.parameters[k].path] = r.values[k];
    if (r.ok) {
      x.update({{"fuel_g", r.fuel_g}, {"fuel_l_per_100km", r.fuel_l_per_100km}, {"co2_g_per_km", r.co2_g_per_km},
                {"soc_end", r.soc_end}, {"delta_soc", r.delta_soc}, {"trace_error_max_kmh", r.trace_error_max_kmh},
                {"trace_missed_s", r.missed_s}, {"engine_starts", r.engine_starts}});
    } else {
      x["error"] = r.error;
    }
    j["rows"].push_back(std::move(x));
  }
  return j;
}

}  // namespace hevsim::scenarios
