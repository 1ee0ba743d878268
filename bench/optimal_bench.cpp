// Benchmark of the dynamic-programming fuel bound (src/optimal, `hevsim optimal`): the whole
// solve on the NEDC at the default grid (data/optimal/default.toml), on 1 and 2 threads.
// Counters: the bound (g), whether the 2-thread solve gave the 1-thread one's cost-to-go bit for
// bit (same_as_1_thread; the run fails otherwise), the SOC nodes x stages per second and the
// process's peak resident memory so far (MB). Issue 19's target: within 20 s and 2 GB on the two
// cores (bench/README.md: how to run it and the whole command).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>
#include <optional>
#include <vector>

#include "cycle/drive_cycle.h"
#include "optimal/dp.h"
#include "hybrid/vehicle.h"
#include "vehicle/vehicle.h"

namespace {

namespace fs = std::filesystem;
const fs::path kData = HEVSIM_BENCH_DATA_DIR;

// The 1-thread solve's bound and cost-to-go at the first stage (the run on 1 thread comes first).
std::optional<std::pair<double, std::vector<double>>> one_thread;

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

void BM_OptimalNedc(benchmark::State& state) {
  const auto spec = hevsim::vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  const auto car = hevsim::hybrid::HybridVehicle::build(spec);
  const auto cycle = hevsim::cycle::load_cycle(kData / "cycles" / "nedc.csv");
  const auto grid = hevsim::optimal::load_grid(kData / "optimal" / "default.toml");
  hevsim::optimal::SolveOptions o;
  o.threads = static_cast<unsigned>(state.range(0));
  double fuel = 0, cells = 0;
  bool same = true;
  for (auto _ : state) {
    const auto r = hevsim::optimal::solve(*car, cycle, 0.6, grid, o);
    benchmark::DoNotOptimize(r.fuel_g);
    fuel = r.fuel_g;
    cells += static_cast<double>(r.soc_nodes * r.stages);
    if (o.threads == 1 && !one_thread) one_thread.emplace(r.fuel_g, r.cost_to_go_start);
    if (one_thread) same = same && r.fuel_g == one_thread->first && r.cost_to_go_start == one_thread->second;
  }
  if (!same) state.SkipWithError("the bound differs from the 1-thread solve's");
  state.counters["fuel_g"] = fuel;
  state.counters["same_as_1_thread"] = one_thread ? (same ? 1.0 : 0.0) : -1.0;  // -1: no 1-thread run before
  state.counters["peak_rss_mb"] = peak_rss_mb();
  state.counters["node_stages_per_s"] = benchmark::Counter(cells, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OptimalNedc)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
