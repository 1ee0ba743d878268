#pragma once
// Parameter sweep: one base vehicle, its variants (data keys overridden by path), run on
// drive cycles in parallel. Each (variant, cycle) run is independent (a fresh vehicle loaded
// with its overrides), so the results are the same whatever the thread count; rows come in
// variant order, cycle order. Runs keep only their summaries (no time series).
//
// Spec file (TOML), e.g. data/sweeps/example.toml:
//   vehicle = "reference-hev"          # name or path
//   cycles = ["nedc", "ece15x4"]
//   soc_start = 0.6                    # optional
//   combine = "grid"                   # "grid": every combination; "list": i-th of each
//   [variants]
//   "battery.parallel_strings" = [1, 2]
//   "control.electric_propulsion.soc_min" = [0.4, 0.5]
// A path is ROLE.KEY: ROLE is a file key of vehicle.toml (engine, generator, traction_motor,
// battery, transmission, control) or "vehicle" (vehicle.toml itself); KEY the dotted path of
// an existing number in that file. An unknown role or key is an error at spec file:line:key.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/toml_reader.h"

namespace hevsim::scenarios {

struct SweepParameter {
  std::string path;  // as written in the spec
  std::vector<double> values;
};

// The most runs (variants times cycles) a sweep may hold: refused at loading beyond it, before
// anything runs (each run takes about a tenth of a second and some memory for its row).
inline constexpr std::size_t max_sweep_runs = 100000;

struct SweepSpec {
  std::filesystem::path file, vehicle_toml;
  std::vector<std::filesystem::path> cycles;
  double soc_start = 0.6;
  std::vector<SweepParameter> parameters;
  std::vector<std::vector<io::TomlOverride>> variants;  // the overrides of each variant
  std::vector<std::vector<double>> variant_values;      // per variant, one value per parameter
};

SweepSpec load_sweep(const std::filesystem::path& spec_toml);

struct SweepRow {
  std::size_t variant = 0;
  std::string cycle;
  std::vector<double> values;  // the parameters' values
  bool ok = false;
  std::string error;           // when !ok
  double fuel_g = 0, fuel_l_per_100km = 0, co2_g_per_km = 0, soc_end = 0, delta_soc = 0;
  double trace_error_max_kmh = 0, missed_s = 0;
  int engine_starts = 0;
};

// threads = 0: all cores. progress(done, total) is called from the calling thread only.
std::vector<SweepRow> run_sweep(const SweepSpec& spec, unsigned threads,
                                const std::function<void(std::size_t, std::size_t)>& progress = {});

std::string sweep_csv(const SweepSpec& spec, const std::vector<SweepRow>& rows);
nlohmann::json sweep_json(const SweepSpec& spec, const std::vector<SweepRow>& rows);

}  // namespace hevsim::scenarios
