// hevsim: the command-line front end. Parsing and printing only; the work is in the libraries.
#include <algorithm>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

#include "cli/command.h"
#include "io/error.h"
#include "io/output.h"

namespace hevsim::cli {

namespace {
struct Registered {
  std::string name;
  AddCommand add;
};
std::multimap<int, Registered>& registry() {
  static std::multimap<int, Registered> r;
  return r;
}
}  // namespace

CommandRegistration::CommandRegistration(int order, std::string name, AddCommand add) {
  registry().emplace(order, Registered{std::move(name), std::move(add)});
}

void add_registered_commands(CLI::App& app, int argc, const char* const* argv) {
  const std::string named = argc > 1 ? argv[1] : "";
  const bool known = std::any_of(registry().begin(), registry().end(), [&](const auto& r) { return r.second.name == named; });
  for (auto& [order, r] : registry()) {
    if (known && r.name != named) continue;
    r.add(app);
    try {
      app.get_subcommand(r.name);
    } catch (const CLI::OptionNotFound&) {
      throw std::logic_error("registered subcommand \"" + r.name + "\" is not the name it adds");
    }
  }
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

void add_dimensioning_options(CLI::App& cmd, bool& lift_limits, std::string& dimensioning_file) {
  cmd.add_flag("--lift-limits", lift_limits,
               "A dimensioning run: the machines' and the battery's limits lifted as data/tests/dimensioning.toml says "
               "(the report's duty is measured against the real limits)");
  cmd.add_option("--dimensioning", dimensioning_file, "With --lift-limits: another dimensioning definition file")
      ->check(CLI::ExistingFile);
}

}  // namespace hevsim::cli

int main(int argc, char** argv) {
  // An interrupted run removes its staging folders and temporary files.
  hevsim::io::install_interrupt_cleanup();
  CLI::App app{"hevsim: forward-facing simulator of hybrid-electric vehicle powertrains"};
  app.set_version_flag("--version", "hevsim 0.1.0");
  app.require_subcommand(1);
  try {
    hevsim::cli::add_registered_commands(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a refused option or argument is bad input, exit code 2 as a data error.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const hevsim::io::DataError& e) {
    std::cerr << "hevsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hevsim: error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
