// hevsim: the command-line front end. Parsing and printing only; the work is in the libraries.
#include <iostream>
#include <map>

#include "cli/command.h"
#include "io/error.h"

namespace hevsim::cli {

namespace {
std::multimap<int, AddCommand>& registry() {
  static std::multimap<int, AddCommand> r;
  return r;
}
}  // namespace

CommandRegistration::CommandRegistration(int order, AddCommand add) { registry().emplace(order, std::move(add)); }

void add_registered_commands(CLI::App& app) {
  for (auto& [order, add] : registry()) add(app);
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace hevsim::cli

int main(int argc, char** argv) {
  CLI::App app{"hevsim: forward-facing simulator of hybrid-electric vehicle powertrains"};
  app.set_version_flag("--version", "hevsim 0.1.0");
  app.require_subcommand(1);
  hevsim::cli::add_registered_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hevsim::io::DataError& e) {
    std::cerr << "hevsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hevsim: error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
