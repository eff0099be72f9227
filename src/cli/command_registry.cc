#include "cli/command_registry.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <map>

#include "common/input_error.h"

namespace proofline::cli {
namespace {

struct Registered {
  int order;
  AddCommand add;
};

std::multimap<std::string, Registered>& registry() {
  static std::multimap<std::string, Registered> commands;
  return commands;
}

}  // namespace

CommandRegistration::CommandRegistration(const std::string& program, int order, AddCommand add) {
  registry().emplace(program, Registered{order, std::move(add)});
}

void add_registered_commands(const std::string& program, CLI::App& app) {
  std::vector<Registered> commands;
  auto [begin, end] = registry().equal_range(program);
  for (auto it = begin; it != end; ++it) commands.push_back(it->second);
  std::stable_sort(commands.begin(), commands.end(),
                   [](const Registered& a, const Registered& b) { return a.order < b.order; });
  for (const Registered& command : commands) command.add(app);
}

int run_program(CLI::App& app, int argc, char** argv) {
  const std::string program = app.get_name();
  try {
    app.parse(argc, argv);
    return 0;
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    std::cerr << program << ": " << error.what() << " (see --help)\n";
    return kExitBadInput;
  } catch (const InputError& error) {
    std::cerr << program << ": " << error.what() << "\n";
    return kExitBadInput;
  } catch (const Exit& exit) {
    return exit.status;
  } catch (const std::exception& error) {
    std::cerr << program << ": internal error: " << error.what() << "\n";
    return 3;
  }
}

void add_ledger_option(CLI::App& command, std::string* path) {
  command.add_option("--ledger", *path,
                     "Ledger file (default: $PROOFLINE_LEDGER, else proofline.db)");
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace proofline::cli
