#pragma once
// Each subcommand lives in its own cmd_*.cpp and registers itself here, so that the
// front end stays a list of thin adapters from the command line to the libraries.
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace hevsim::cli {

using AddCommand = std::function<void(CLI::App& app)>;

// `name` is the subcommand's name, as `add` gives it to CLI11.
struct CommandRegistration {
  CommandRegistration(int order, std::string name, AddCommand add);
};

// Adds the subcommand the command line names (argv[1]), or all of them when it names none
// (`hevsim --help`, a mistyped name): building every subcommand's options cost the start-up of
// each command a third of its heap pages, and every page touched is a page fault.
void add_registered_commands(CLI::App& app, int argc, const char* const* argv);

// Prints a JSON document (pretty) to stdout.
void print_json(const nlohmann::json& j);

// --lift-limits and --dimensioning FILE, alike on every command that offers dimensioning runs.
void add_dimensioning_options(CLI::App& cmd, bool& lift_limits, std::string& dimensioning_file);

}  // namespace hevsim::cli
