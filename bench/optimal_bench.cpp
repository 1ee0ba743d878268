// Benchmark of the dynamic-programming fuel bound (src/optimal, `hevsim optimal`): the whole
// solve on the NEDC at the default grid (data/optimal/default.toml), on 1 and 2 threads.
// Counters: the bound (g, identical for both thread counts) and the SOC nodes x stages per second.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "cycle/drive_cycle.h"
#include "optimal/dp.h"
#include "hybrid/vehicle.h"
#include "vehicle/vehicle.h"

namespace {

namespace fs = std::filesystem;
const fs::path kData = HEVSIM_BENCH_DATA_DIR;

void BM_OptimalNedc(benchmark::State& state) {
  const auto spec = hevsim::vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  const auto car = hevsim::hybrid::HybridVehicle::build(spec);
  const auto cycle = hevsim::cycle::load_cycle(kData / "cycles" / "nedc.csv");
  const auto grid = hevsim::optimal::load_grid(kData / "optimal" / "default.toml");
  hevsim::optimal::SolveOptions o;
  o.threads = static_cast<unsigned>(state.range(0));
  double fuel = 0, cells = 0;
  for (auto _ : state) {
    const auto r = hevsim::optimal::solve(*car, cycle, 0.6, grid, o);
    benchmark::DoNotOptimize(r.fuel_g);
    fuel = r.fuel_g;
    cells += static_cast<double>(r.soc_nodes * r.stages);
  }
  state.counters["fuel_g"] = fuel;
  state.counters["node_stages_per_s"] = benchmark::Counter(cells, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OptimalNedc)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
