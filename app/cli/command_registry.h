#pragma once
// A tiny registry of `dip` subcommands: each app/cli/cmd_*.cpp registers itself with a
// static CommandRegistrar, so adding a command never touches main.cpp.
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace dipcli {

// Adds options to `sub` and returns the function that runs the command (exit code).
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandSpec {
  std::string name;
  std::string help;
  CommandSetup setup;
};

std::vector<CommandSpec>& Commands();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string help, CommandSetup setup) {
    Commands().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

}  // namespace dipcli
