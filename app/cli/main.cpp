// `dip`: the command-line face of DIP Studio. Subcommands live in cmd_*.cpp files.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <exception>
#include <iostream>
#include <map>

#include "app/cli/command_registry.h"

namespace dipcli {
std::vector<CommandSpec>& Commands() {
  static std::vector<CommandSpec> commands;
  return commands;
}
}  // namespace dipcli

int main(int argc, char** argv) {
  CLI::App app{"dip: scene-aware motion synthesis with a diffusion implicit policy"};
  app.require_subcommand(1);
  auto& specs = dipcli::Commands();
  std::sort(specs.begin(), specs.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<std::string, std::function<int()>> runners;
  std::map<CLI::App*, std::string> names;
  for (auto& spec : specs) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.help);
    runners[spec.name] = spec.setup(*sub);
    names[sub] = spec.name;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (CLI::App* sub : app.get_subcommands()) {
    try {
      return runners.at(names.at(sub))();
    } catch (const std::exception& e) {
      std::cerr << "dip " << names.at(sub) << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  return 1;
}
