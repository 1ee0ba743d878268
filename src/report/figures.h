#pragma once
// The report's content: key-figure tables and Plotly figures built from the scenario results
// and the vehicle's own data (fuel map, variogram, SOCogram, machine envelopes). Nothing here
// computes physics: it only arranges what the simulation and the data already hold.
#include <optional>
#include <vector>

#include "report/html.h"
#include "scenarios/fuel.h"
#include "scenarios/performance.h"
#include "sim/hybrid_vehicle.h"
#include "sim/simulation.h"

namespace hevsim::report {

// What a run's plots draw on: the engine always; the hybrid's control data and machines when
// the vehicle is a hybrid.
struct VehicleView {
  const components::Engine* engine = nullptr;
  const sim::HybridVehicle* hybrid = nullptr;
  double wheel_radius_m = 0;
};

// Key figures of a run, its time-series plots, the engine map with the operating points,
// the variogram and SOCogram with the trajectory, machine and battery duty, energy audit.
// `prefix` keeps figure ids unique when a report holds several runs.
void add_run(Report& r, const sim::RunSummary& s, const sim::TimeSeries& ts, const VehicleView& v,
             const std::string& prefix = "run");

// The fuel matrix table and the regression plots (fuel against delta SOC).
void add_fuel(Report& r, const std::vector<scenarios::CycleFuelResult>& entries,
              const std::vector<scenarios::CombinedFuelResult>& combined);

// The performance summary table and, when given, the traction-force diagrams with road load.
void add_performance(Report& r, const std::vector<scenarios::SummaryRow>& rows,
                     const scenarios::TractionResult* traction);

// Key figures as a table (the study's terminal output uses the same rows).
Table run_key_figures(const sim::RunSummary& s);
Table fuel_table(const std::vector<scenarios::CycleFuelResult>& entries,
                 const std::vector<scenarios::CombinedFuelResult>& combined);
Table performance_table(const std::vector<scenarios::SummaryRow>& rows);

// Flat CSVs of the tables (one header line).
std::string table_csv(const Table& t);

}  // namespace hevsim::report
