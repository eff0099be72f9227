#include "src/cli/command_registry.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>

#include "src/common/error.h"
#include "src/common/nearest_word.h"
#include "src/common/terminal_text.h"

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

// The status the command run_program ran returned (0 when none ran: --help). A
// command's callback runs inside app.parse(), on the thread of its run_program.
int& command_status() {
  thread_local int status = 0;
  return status;
}

}  // namespace

CommandRegistration::CommandRegistration(const std::string& program, int order, AddCommand add) {
  registry().emplace(program, Registered{order, std::move(add)});
}

void set_run(CLI::App& command, RunCommand run) {
  command.callback([run = std::move(run)] { command_status() = run(); });
}

void add_registered_commands(const std::string& program, CLI::App& app) {
  std::vector<Registered> commands;
  auto [begin, end] = registry().equal_range(program);
  for (auto it = begin; it != end; ++it) commands.push_back(it->second);
  std::stable_sort(commands.begin(), commands.end(),
                   [](const Registered& a, const Registered& b) { return a.order < b.order; });
  for (const Registered& command : commands) command.add(app);
}

namespace {

std::vector<const CLI::App*> subcommands_of(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App*) { return true; });
}

// A word naming no subcommand where one is expected: the command it was typed
// under (its path, "" for the program) and the word; the word is empty when every
// command word is known. Options and their values are skipped; words after a
// command without subcommands are its arguments.
struct UnknownWord {
  const CLI::App* parent = nullptr;
  std::string path;
  std::string word;
  // The first option no command on the way knows, and the command it was typed under.
  std::string option;
  const CLI::App* option_command = nullptr;
  std::string option_path;
};

const CLI::Option* find_option(const CLI::App* command, const std::string& name) {
  for (; command != nullptr; command = command->get_parent()) {
    if (const CLI::Option* option = command->get_option_no_throw(name)) return option;
  }
  return nullptr;
}

UnknownWord find_unknown_word(const CLI::App& app, int argc, char** argv) {
  UnknownWord found;
  const CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (!arg.empty() && arg[0] == '-') {
      const std::string name = arg.substr(0, arg.find('='));
      const CLI::Option* option = find_option(current, name);
      if (!option && found.option.empty() && name.size() > 1) {
        found.option = name;
        found.option_command = current;
        found.option_path = found.path;
      }
      if (arg.find('=') != std::string::npos) continue;
      if (option && option->get_type_size() != 0) ++i;  // skip its value
      continue;
    }
    const std::vector<const CLI::App*> commands = subcommands_of(*current);
    if (commands.empty()) continue;  // an argument; options may still follow
    const CLI::App* next = nullptr;
    for (const CLI::App* command : commands) {
      if (command->check_name(arg)) next = command;
    }
    if (!next) {
      found.parent = current;
      found.word = arg;
      return found;
    }
    found.path += (found.path.empty() ? "" : " ") + next->get_name();
    current = next;
  }
  found.path.clear();
  found.parent = nullptr;
  return found;
}

}  // namespace

std::vector<std::string> option_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

std::string nearest_command(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* command : subcommands_of(app)) names.push_back(command->get_name());
  return nearest_word(word, names);
}

int run_program(CLI::App& app, int argc, char** argv) {
  const std::string program = app.get_name();
  const UnknownWord unknown = find_unknown_word(app, argc, argv);
  if (!unknown.word.empty()) {
    const std::string nearest = nearest_command(*unknown.parent, unknown.word);
    const std::string where = unknown.path.empty() ? program : program + " " + unknown.path;
    std::cerr << where << ": unknown command '" << visible_text(unknown.word) << "'"
              << (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") << " (see " << where
              << " --help)\n";
    return kExitBadInput;
  }
  command_status() = 0;
  try {
    app.parse(argc, argv);
    return command_status();
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ExtrasError& error) {
    // An option no command knows: name it, with the nearest one the command has.
    if (!unknown.option.empty()) {
      const std::string where =
          unknown.option_path.empty() ? program : program + " " + unknown.option_path;
      std::cerr << where << ": unknown option '" << visible_text(unknown.option) << "'"
                << did_you_mean(unknown.option, option_names(*unknown.option_command)) << " (see "
                << where << " --help)\n";
      return kExitBadInput;
    }
    std::cerr << program << ": " << visible_text(error.what()) << " (see --help)\n";
    return kExitBadInput;
  } catch (const CLI::ParseError& error) {
    std::cerr << program << ": " << visible_text(error.what()) << " (see --help)\n";
    return kExitBadInput;
  } catch (const Error& error) {
    std::cerr << program << ": " << visible_text(error.what()) << "\n";
    return error.exit_status();
  } catch (const std::exception& error) {
    std::cerr << program << ": internal error: " << visible_text(error.what()) << "\n";
    return kExitInternal;
  }
}

CLI::App* add_command_group(CLI::App& app, const std::string& name,
                            const std::string& description) {
  CLI::App* group = app.add_subcommand(name, description);
  group->require_subcommand(1);
  return group;
}

void add_ledger_option(CLI::App& command, std::string* path) {
  command
      .add_option("--ledger", *path,
                  "Ledger file (default: the global --ledger, $PROOFLINE_LEDGER, else the nearest "
                  "proofline.db here or above)")
      ->type_name("FILE");
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void add_version_flag(CLI::App& app, const std::string& commit, int protocol) {
  app.set_version_flag("--version",
                       app.get_name() + " " PROOFLINE_VERSION " (commit " + commit + ", protocol " +
                           std::to_string(protocol) + ")",
                       "Print the version, the commit built from and the protocol version");
}

void add_global_ledger_option(CLI::App& app, std::string* path) {
  app.add_option("--ledger", *path,
                 "Ledger file for the command (default: $PROOFLINE_LEDGER, else the nearest "
                 "proofline.db here or above)")
      ->type_name("FILE");
}

std::string program_version() { return PROOFLINE_VERSION; }

std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", seconds);
  return std::string(buffer) + " s";
}

namespace {
void clear_negative_zero(nlohmann::json& value) {
  if (value.is_number_float() && value.get<double>() == 0.0) {
    value = 0.0;
  } else if (value.is_structured()) {
    for (nlohmann::json& child : value) clear_negative_zero(child);
  }
}
}  // namespace

std::string json_text(const nlohmann::json& document, int indent) {
  nlohmann::json copy = document;
  clear_negative_zero(copy);
  return copy.dump(indent);
}

std::string count_text(std::size_t count, const std::string& singular, const std::string& plural) {
  return std::to_string(count) + " " +
         (count == 1       ? singular
          : plural.empty() ? singular + "s"
                           : plural);
}

}  // namespace proofline::cli
