// hevsim list: the shipped vehicles and cycles.
#include <iostream>

#include "cli/command.h"
#include "io/data_paths.h"

namespace hevsim::cli {
namespace {

const CommandRegistration data_command(0, "list", [](CLI::App& app) {
  auto* cmd = app.add_subcommand("list", "List the shipped vehicles and drive cycles");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print as JSON");
  cmd->callback([json] {
    const auto vehicles = io::shipped_vehicles();
    const auto cycles = io::shipped_cycles();
    if (*json) {
      print_json({{"data_dir", io::data_dir().string()}, {"vehicles", vehicles}, {"cycles", cycles}});
      return;
    }
    std::cout << "data folder: " << io::data_dir().string() << "\nvehicles:";
    for (const auto& v : vehicles) std::cout << " " << v;
    std::cout << "\ncycles:";
    for (const auto& c : cycles) std::cout << " " << c;
    std::cout << "\n";
  });
});

}  // namespace
}  // namespace hevsim::cli
