#pragma once
// Fuel consumption on drive cycles, corrected to zero battery balance (thesis section 5.2).
//
// A hybrid's fuel on one cycle depends on how much battery energy it used, so three
// corrections are offered:
//   regression  - runs at several start SOCs, a least-squares line of l/100 km against
//                 delta SOC (and against battery energy change), read at zero;
//   multicycle  - the cycle back to back until the end SOC repeats from one cycle to the
//                 next; the settled cycles' consumption (and the first cycle's);
//   balanced    - the start SOC whose run ends where it started (bracketed secant).
// Sign convention: delta_soc = soc_end - soc_start, > 0 when the run charged the battery;
// battery energy change > 0 when stored energy rose. (The thesis plots start - end.)
//
// The arithmetic (line fit, R101 criterion, multicycle settling, the root search) is pure
// and separate from running the simulation, so that it can be tested on known numbers.
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "sim/energy_audit.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {

// ---------------------------------------------------------------- pure arithmetic

struct LinearFit {
  double slope = 0, intercept = 0, r2 = 0;
  std::size_t n = 0;
  double at(double x) const { return intercept + slope * x; }
};

// Least squares y = intercept + slope x. r2 = 1 - SS_res / SS_tot (1 when y is constant
// and fitted exactly). Throws std::invalid_argument for fewer than 2 points, unequal
// lengths, non-finite values or all x equal.
LinearFit fit_line(std::span<const double> x, std::span<const double> y);

double co2_g_per_km(double fuel_l_per_100km, double co2_kg_per_l);

// One run of a cycle, as the corrections see it.
struct FuelPoint {
  double soc_start = 0, soc_end = 0, delta_soc = 0;
  double engine_temp_start_c = 0, engine_temp_end_c = 0;
  double fuel_g = 0, fuel_l_per_100km = 0, co2_g_per_km = 0;
  double fuel_energy_kj = 0, battery_energy_change_kj = 0;
  double distance_km = 0, cycle_distance_km = 0;
  double trace_error_max_kmh = 0;
  sim::EnergyAudit audit;
  // |battery energy change| / fuel energy (R101 Annex 8 uses 1 %).
  double battery_to_fuel_energy() const;
  nlohmann::json to_json() const;
};

FuelPoint fuel_point(const sim::RunSummary& s, double co2_kg_per_l);

// UN ECE R101 Annex 8 style validity of a charge-balance correction: valid when the runs
// bracket zero (at least one charging and one discharging: delta SOC of both signs), or
// when one run's battery energy change is within `energy_tolerance` of its fuel energy
// (that run may be used without correction).
struct R101Check {
  bool valid = false;
  bool brackets_zero = false;        // delta SOC of both signs
  int balanced_run = -1;             // index of the run with the smallest ratio within tolerance
  double best_energy_ratio = 0;      // smallest |dE_batt| / E_fuel over the runs
  double energy_tolerance = 0.01;
  nlohmann::json to_json() const;
};

R101Check r101_check(std::span<const FuelPoint> points, double energy_tolerance = 0.01);

struct RegressionResult {
  std::vector<FuelPoint> points;
  LinearFit vs_delta_soc;                // l/100 km against delta SOC
  LinearFit vs_battery_energy;           // l/100 km against battery energy change, kJ
  double corrected_l_per_100km = 0;      // vs_delta_soc at delta SOC 0
  double corrected_by_energy_l_per_100km = 0;
  double corrected_co2_g_per_km = 0;
  bool extrapolated = false;             // zero lies outside the points' delta SOC range
  R101Check r101;
  nlohmann::json to_json() const;
};

// Fits the points (at least 2 with distinct delta SOC, else std::invalid_argument).
RegressionResult regress(std::vector<FuelPoint> points, double co2_kg_per_l, double r101_energy_tolerance = 0.01);

struct MulticycleResult {
  std::vector<sim::RepetitionSummary> repetitions;
  double soc_tolerance = 0;
  bool settled = false;
  int settled_from = -1;                   // 0-based index of the first settled repetition
  double first_l_per_100km = 0, first_delta_soc = 0;
  double settled_l_per_100km = 0, settled_delta_soc = 0;  // over repetitions settled_from..end
  double settled_co2_g_per_km = 0, first_co2_g_per_km = 0;
  double all_l_per_100km = 0;              // the whole multicycle
  std::optional<FuelPoint> run;            // the whole run (audit, distance)
  nlohmann::json to_json() const;
};

// The first repetition k >= 1 with |soc_end(k) - soc_end(k-1)| < soc_tolerance starts the
// settled part; its consumption is the fuel over the distance of repetitions k..end. When
// none settles, the settled figures are those of the last repetition and settled = false.
MulticycleResult analyse_multicycle(std::vector<sim::RepetitionSummary> reps, double soc_tolerance,
                                    double fuel_density_g_per_l, double co2_kg_per_l);

struct BalancedSettings {
  double soc_min = 0.4, soc_max = 0.85;  // search interval when the seeds do not bracket
  double delta_soc_tolerance = 5e-4;     // |delta SOC| accepted as balanced
  int max_runs = 10;                     // new runs beyond the seeds
  // The balanced run's l/100 km against the line through the last bracket's ends: a larger
  // relative difference marks fuel as non-smooth in start SOC there (the run is suspect).
  double interpolation_tolerance = 0.03;
};

struct BalancedResult {
  bool found = false;                    // |delta SOC| within the tolerance
  bool bracketed = false;                // a sign change of delta SOC was found
  FuelPoint point;                       // the best run (smallest |delta SOC|)
  std::vector<FuelPoint> evaluations;    // new runs, in order
  double bracket_lo = 0, bracket_hi = 0; // last bracket of start SOCs
  std::optional<double> interpolated_l_per_100km;  // bracket ends' line at delta SOC 0
  bool consistent = true;                // run and interpolation agree within the tolerance
  nlohmann::json to_json() const;
};

// Root of delta_soc(soc_start) by regula falsi with the Illinois modification (bisection
// when a step would not shrink the bracket enough). `seeds` are runs already made (for
// example the regression points); `run` makes a new one.
BalancedResult find_balanced(const std::function<FuelPoint(double soc_start)>& run, std::vector<FuelPoint> seeds,
                             const BalancedSettings& settings);

// ---------------------------------------------------------------- the fuel test matrix

enum class FuelMethod { regression, multicycle, balanced };
std::string_view name(FuelMethod m);
FuelMethod parse_fuel_method(std::string_view s);  // throws std::invalid_argument

struct MulticycleSettings {
  double soc_start = 0.6;
  double soc_tolerance = 0.002;
  int max_repeats = 6;
};

struct FuelSettings {
  std::vector<double> soc_list{0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8};
  std::vector<FuelMethod> methods{FuelMethod::regression, FuelMethod::multicycle, FuelMethod::balanced};
  double r101_energy_tolerance = 0.01;
  MulticycleSettings multicycle;
  BalancedSettings balanced;
};

struct MatrixEntry {
  std::string name;       // e.g. "ec-city"
  std::string cycle;      // shipped cycle name or path (relative to the matrix file)
  std::string label;      // free text for tables
  double engine_temp_c = 20;
  FuelSettings settings;  // the file's defaults, with this entry's overrides
  int line = 0;
};

// A result derived from entries by weights of fuel per distance (US combined).
struct MatrixCombination {
  std::string name, label;
  std::vector<std::string> parts;
  std::vector<double> weights;
  int line = 0;
};

struct FuelMatrix {
  std::filesystem::path file;
  FuelSettings defaults;
  std::vector<MatrixEntry> entries;
  std::vector<MatrixCombination> combinations;
  const MatrixEntry* find_entry(std::string_view name_or_cycle) const;
  const MatrixCombination* find_combination(std::string_view name) const;
};

FuelMatrix load_fuel_matrix(const std::filesystem::path& file);
FuelMatrix parse_fuel_matrix(std::string_view text, const std::filesystem::path& file);
std::filesystem::path default_fuel_matrix_file();  // data/tests/fuel_matrix.toml

// ---------------------------------------------------------------- running

struct FuelRunner {
  const vehicle::VehicleSpec* spec = nullptr;
  std::optional<double> mass_kg;
  double dt_s = sim::default_step_s;

  // One run on a fresh vehicle (runs are independent and deterministic).
  sim::RunSummary run(const cycle::DriveCycle& c, double soc_start, double engine_temp_c, int repeat = 1) const;
  // The same run with its time series (sim::RunOptions' record interval): the same summary.
  sim::RunResult run_recorded(const cycle::DriveCycle& c, double soc_start, double engine_temp_c) const;
  FuelPoint point(const cycle::DriveCycle& c, double soc_start, double engine_temp_c) const;
  double co2_kg_per_l() const;
  double fuel_density_g_per_l() const;
};

RegressionResult run_regression(const FuelRunner& r, const cycle::DriveCycle& c, double engine_temp_c,
                                const FuelSettings& s);
MulticycleResult run_multicycle(const FuelRunner& r, const cycle::DriveCycle& c, double engine_temp_c,
                                const FuelSettings& s);
BalancedResult run_balanced(const FuelRunner& r, const cycle::DriveCycle& c, double engine_temp_c,
                            const FuelSettings& s, std::vector<FuelPoint> seeds = {});

// All the methods asked for on one cycle (balanced reuses the regression's runs as seeds).
struct CycleFuelResult {
  std::string name, cycle, label;
  double engine_temp_c = 0;
  std::optional<RegressionResult> regression;
  std::optional<MulticycleResult> multicycle;
  std::optional<BalancedResult> balanced;
  nlohmann::json to_json() const;
};

CycleFuelResult run_fuel(const FuelRunner& r, const cycle::DriveCycle& c, const std::string& name,
                         double engine_temp_c, const FuelSettings& s);

// Weighted by fuel per distance; a figure is present only when every part has it.
struct CombinedFuelResult {
  std::string name, label;
  std::vector<double> weights;
  std::vector<CycleFuelResult> parts;
  std::optional<double> regression_l_per_100km, multicycle_settled_l_per_100km, multicycle_first_l_per_100km,
      balanced_l_per_100km;
  bool r101_valid = false;  // every part's regression valid
  double co2_kg_per_l = 0;
  nlohmann::json to_json() const;
};

CombinedFuelResult combine(const MatrixCombination& c, std::vector<CycleFuelResult> parts, double co2_kg_per_l);

// ---------------------------------------------------------------- a request

// What a command line or a script changes of the matrix file's settings (unset or empty: the
// file's, or the entry's).
struct FuelOverrides {
  std::vector<double> soc_list;     // the regression's start SOCs, at least 2
  std::vector<FuelMethod> methods;
  std::optional<double> engine_temp_c, soc_tolerance, multicycle_soc, balanced_tolerance;
  std::optional<int> max_repeats;
  FuelSettings applied_to(FuelSettings s) const;
};

// "regression", "multicycle", "balanced", or "all" for the three.
std::vector<FuelMethod> parse_fuel_methods(const std::vector<std::string>& names);

// One request: the whole matrix (`cycle` empty), one of its combinations, one of its entries,
// or a cycle outside it (the file's defaults, regression unless asked otherwise, 20 C).
struct FuelRequestResult {
  std::vector<CycleFuelResult> entries;      // the entries run (a combination's parts)
  std::vector<CombinedFuelResult> combined;  // the combinations derived from them
  nlohmann::json json;                       // as `hevsim fuel --json` prints it
};
FuelRequestResult run_fuel_request(const FuelRunner& r, const FuelMatrix& m, const std::string& cycle,
                                   const FuelOverrides& o);

}  // namespace hevsim::scenarios
