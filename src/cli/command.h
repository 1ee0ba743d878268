#pragma once
// Each subcommand lives in its own cmd_*.cpp and registers itself here, so that the
// front end stays a list of thin adapters from the command line to the libraries.
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace hevsim::cli {

using AddCommand = std::function<void(CLI::App& app)>;

struct CommandRegistration {
  CommandRegistration(int order, AddCommand add);
};

void add_registered_commands(CLI::App& app);

// Prints a JSON document (pretty) to stdout.
void print_json(const nlohmann::json& j);

// --lift-limits and --dimensioning FILE, alike on every command that offers dimensioning runs.
void add_dimensioning_options(CLI::App& cmd, bool& lift_limits, std::string& dimensioning_file);

}  // namespace hevsim::cli
