// hevsim sweep SPEC: the variants of a sweep spec (data/sweeps/) on its cycles, in parallel;
// one table (CSV, or JSON with --json); --out DIR writes sweep.csv and sweep.json atomically.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include <fmt/format.h>

#include "cli/command.h"
#include "cli/options.h"
#include "io/csv.h"
#include "scenarios/sweep.h"

namespace hevsim::cli {
namespace {

struct SweepArgs {
  std::string spec, out;
  unsigned threads = 0;
  bool json = false;
};

const CommandRegistration sweep_command(80, "sweep", [](CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run the variants of a sweep spec (TOML) on its cycles, in parallel");
  cmd->add_option("spec", a->spec, "Sweep spec file (e.g. data/sweeps/example.toml)")->required();
  cmd->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(count_in(1, 1024));
  cmd->add_option("--out", a->out, "Folder for sweep.csv and sweep.json");
  cmd->add_flag("--json", a->json, "Print as JSON");
  cmd->callback([a] {
    const auto spec = scenarios::load_sweep(a->spec);
    // A progress bar only on a terminal; quiet in pipes and logs.
    const bool tty = isatty(fileno(stderr)) != 0;
    auto progress = [tty](std::size_t done, std::size_t total) {
      if (!tty) return;
      const int width = 40;
      const auto filled = static_cast<int>(total ? width * done / total : width);
      std::fprintf(stderr, "\r[%s%s] %zu/%zu", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
    const auto rows = scenarios::run_sweep(spec, a->threads, progress);
    const std::string csv = scenarios::sweep_csv(spec, rows);
    const auto json = scenarios::sweep_json(spec, rows);
    if (!a->out.empty()) {
      io::write_file_atomic(std::filesystem::path(a->out) / "sweep.csv", csv);
      io::write_file_atomic(std::filesystem::path(a->out) / "sweep.json", json.dump(2) + "\n");
    }
    if (a->json) print_json(json);
    else std::cout << csv;
  });
});

}  // namespace
}  // namespace hevsim::cli
