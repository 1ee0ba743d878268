// Benchmarks of the reference hybrid: one simulation step, and a whole NEDC run with the
// summary only and with the full time series. Reported counters: steps per second and the
// real-time factor (simulated seconds per wall-clock second).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "cycle/drive_cycle.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace {

namespace fs = std::filesystem;
const fs::path kData = HEVSIM_BENCH_DATA_DIR;

const hevsim::vehicle::VehicleSpec& spec() {
  static const auto s = hevsim::vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}

void BM_SimulationStep(benchmark::State& state) {
  auto car = hevsim::hybrid::HybridVehicle::build(spec());
  hevsim::hybrid::Simulation sim(*car, {0.6, 90.0, 0.0});
  hevsim::driver::DriverCommand cmd{0.4, 0.0, 0.0};
  long k = 0;
  for (auto _ : state) {
    // A steady pattern of driving and braking so the step covers the hybrid modes.
    const long phase = (k++ / 3000) % 2;
    cmd.pedal = phase == 0 ? 0.45 : 0.0;
    cmd.brake = phase == 0 ? 0.0 : 0.05;
    sim.step(cmd, 0.0, hevsim::sim::default_step_s);
    benchmark::DoNotOptimize(sim.speed_m_s());
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulationStep);

void run_nedc(benchmark::State& state, bool record) {
  const auto cycle = hevsim::cycle::load_cycle(kData / "cycles" / "nedc.csv");
  hevsim::sim::RunOptions o;
  o.record = record;
  double simulated = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto car = hevsim::hybrid::HybridVehicle::build(spec());
    state.ResumeTiming();
    const auto r = run_cycle(*car, cycle, o);
    benchmark::DoNotOptimize(r.summary.fuel_g);
    simulated += r.summary.duration_s;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(simulated / hevsim::sim::default_step_s, benchmark::Counter::kIsRate);
}

void BM_NedcSummaryOnly(benchmark::State& state) { run_nedc(state, false); }
void BM_NedcWithTimeSeries(benchmark::State& state) { run_nedc(state, true); }
BENCHMARK(BM_NedcSummaryOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NedcWithTimeSeries)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
