#pragma once
// The report's content: key-figure tables and Plotly figures built from the scenario results
// and the vehicle's own data (fuel map, variogram, SOCogram, machine envelopes). Nothing here
// computes physics: it only arranges what the simulation and the data already hold.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "optimal/comparison.h"
#include "report/html.h"
#include "scenarios/compare.h"
#include "scenarios/dimensioning.h"
#include "scenarios/fuel.h"
#include "scenarios/performance.h"
#include "hybrid/vehicle.h"
#include "hybrid/simulation.h"

namespace hevsim::report {

// What a run's plots draw on: the engine always; the hybrid's control data and machines when
// the vehicle is a hybrid; the real limits the duty is measured against (default: the
// hybrid's own, which are the real ones unless the run was a dimensioning run).
struct VehicleView {
  const components::Engine* engine = nullptr;
  const hybrid::HybridVehicle* hybrid = nullptr;
  double wheel_radius_m = 0;
  const scenarios::DutyLimits* limits = nullptr;
};

// Key figures of a run, its time-series plots, the engine map with the operating points,
// the variogram and SOCogram with the trajectory, machine and battery duty, energy audit.
// `prefix` keeps figure ids unique when a report holds several runs.
void add_run(Report& r, const sim::RunSummary& s, const sim::TimeSeries& ts, const VehicleView& v,
             const std::string& prefix = "run");

// The pieces add_run is made of, for the performance and dimensioning sections.
struct SeriesPlots {
  bool trace = true;  // the speed plot draws the cycle's trace (the samples' target speed)
  std::string trace_name = "cycle";
  std::string speed_title = "Vehicle speed against the cycle (thesis fig. 4.1)";
  std::vector<std::pair<std::string, const sim::TimeSeries*>> others;  // more runs on the speed plot
  std::vector<double> speed_lines_kmh;                                  // dashed marks (a test's end speed)
};
// Speed, pedals, operating and transmission mode, engine speed with its set points, machine
// and engine torques, machine electric powers, battery power with its set point, SOC:
// ids PREFIX-speed, -pedal, -mode, -engine-speed, -machine-torque, -machine-power,
// -battery-power, -soc.
void add_time_series(Section& sec, const sim::TimeSeries& ts, const std::string& prefix, const SeriesPlots& o = {});
// The engine map (PREFIX-engine-map) and, for a hybrid, the variogram and the speed-ratio
// diagram with the run (PREFIX-variogram, -speed-ratio) and, with socogram, the SOCograms.
void add_operating_maps(Section& sec, const sim::TimeSeries& ts, const VehicleView& v, const std::string& prefix,
                        bool socogram);
// The duty table (peak, RMS, shares beyond the real limits), the machines' operating points
// over their real envelopes and the time and energy histograms of the machines and the
// battery (PREFIX-generator-envelope, -traction-motor-envelope, -generator-histogram,
// -traction-motor-histogram, -battery-histogram).
void add_duty(Section& sec, const sim::TimeSeries& ts, const scenarios::DutyLimits& limits, const std::string& prefix);

// The fuel matrix table and the regression plots (fuel against delta SOC).
void add_fuel(Report& r, const std::vector<scenarios::CycleFuelResult>& entries,
              const std::vector<scenarios::CombinedFuelResult>& combined);

// The performance summary table and, when given, the traction-force diagrams with road load.
void add_performance(Report& r, const std::vector<scenarios::SummaryRow>& rows,
                     const scenarios::TractionResult* traction);

// One performance test (hevsim perf VEHICLE TEST --report): its key figures first, then the
// plots of its run (ids accel-*, top-speed-*, grade-*, takeoff-*).
// Acceleration: the run's time series (speed with the end speed, pedal, modes, engine speed,
// machine torques and powers, battery power, SOC), the engine map and variogram, and the duty.
void add_acceleration(Report& r, const scenarios::AccelerationResult& a, const VehicleView& v);
// Top speed: the approach (speed, engine speed, modes, battery power, SOC), the power balance
// over the run and over the sustained window (top-speed-power, top-speed-balance).
void add_top_speed(Report& r, const scenarios::TopSpeedResult& t, const scenarios::PerformanceDefinition& def,
                   const VehicleView& v);
// Grade at speed: the trials (grade-trials: speed and battery power per grade) and the run at
// the largest grade held, the lowest failing grade beside it on the speed plot.
void add_grade(Report& r, const scenarios::GradeResult& g, const VehicleView& v);
// Take-off: the trials (takeoff-trials: time to the target speed per grade) and the run at
// the largest grade, the lowest failing grade beside it.
void add_takeoff(Report& r, const scenarios::TakeoffResult& t, const VehicleView& v);

// Dimensioning: the demand of the lifted runs against the real limits, one table over every
// run, then per run the outcome (real against lifted), the duty of both, the speed, the
// machines' operating points of both over the real envelopes, battery power, and the
// histograms of the lifted run (ids dim-RUN-speed, -generator-envelope,
// -traction-motor-envelope, -battery-power, -generator-histogram, -traction-motor-histogram,
// -battery-histogram; RUN the run's id, e.g. cycle-nedc, accel-0-100).
void add_dimensioning(Report& r, const scenarios::DimensioningResult& d, const scenarios::DutyLimits& limits);
Table dimensioning_table(const scenarios::DimensioningResult& d);

// The energy audit's flows as the Sankey draws them (names of its nodes), in joules, >= 0.
struct EnergyFlow {
  std::string from, to, name;
  double j = 0;
};
std::vector<EnergyFlow> energy_flows(const sim::EnergyAudit& a);
// The flows with their names, kJ and share of the fuel energy, one pair of columns per run
// (labels empty for a single run), then the terminal energy, sources, sinks and residual.
Table audit_table(const std::string& title, const std::vector<std::pair<std::string, const sim::EnergyAudit*>>& runs);

// The comparison of cars (hevsim compare --report, the study): a table of the fuel per cycle
// and the performance figures with the differences against the first car, the same as
// grouped bar charts (ids compare-fuel, compare-difference (two cars or more),
// compare-acceleration, compare-top-speed, compare-gradient: one bar per car and category),
// and per cycle the cars' energy flows side by side.
void add_comparison(Report& r, const std::vector<scenarios::VehicleComparison>& vehicles);

// The strategies against the DP bound on one cycle (hevsim optimal --report, the study's
// optimal sections): the fuel figures with their gaps, the grid, the quasi-static plant's
// simplifications and the mode shares as tables, and four figures with one series per
// strategy, the DP's first (its trajectory), then each strategy's run from the bound's start
// SOC (ComparisonOptions::record): PREFIX-soc (SOC against time), PREFIX-engine-map (engine
// operating points over the BSFC contours and the full-load line), PREFIX-mode-use (time share
// per operating mode, grouped bars), PREFIX-fuel (l/100 km, one bar per strategy, labelled with
// its gap; the physical floor dashed). A strategy without a recorded run has its bar in
// PREFIX-fuel only.
void add_optimal(Report& r, const optimal::Comparison& c, const components::Engine& engine,
                 const std::string& prefix = "optimal");

// Key figures as a table (the study's terminal output uses the same rows).
Table run_key_figures(const sim::RunSummary& s);
// The run's drivability figures (sim/drivability.h).
Table run_drivability(const sim::RunSummary& s);
Table fuel_table(const std::vector<scenarios::CycleFuelResult>& entries,
                 const std::vector<scenarios::CombinedFuelResult>& combined);
Table performance_table(const std::vector<scenarios::SummaryRow>& rows);

// Flat CSVs of the tables (one header line).
std::string table_csv(const Table& t);

}  // namespace hevsim::report
