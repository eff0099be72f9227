#pragma once
// Subcommands of a program register themselves, one file per command, so that
// adding a command never edits main(). A command file does:
//
//   namespace {
//   void add_verify(CLI::App& app) {
//     auto* cmd = app.add_subcommand("verify", "...");
//     ...
//     set_run(*cmd, [args] { return run_verify(*args); });
//   }
//   const proofline::cli::CommandRegistration kRegistration("proofline", 40, add_verify);
//   }
//
// set_run says what the command does: a function that returns the command's exit
// status as a value (0, or kExitNegative after it has printed a negative result)
// and throws proofline::Error (src/common/error.h) for an error.

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace proofline::cli {

using AddCommand = std::function<void(CLI::App&)>;

struct CommandRegistration {
  /// `program` is "proofline" or "ffsm"; `order` sorts commands in --help.
  CommandRegistration(const std::string& program, int order, AddCommand add);
};

/// Adds every command registered for `program` to `app`, in order.
void add_registered_commands(const std::string& program, CLI::App& app);

/// What a command does. It returns the command's exit status: 0, kExitNegative
/// (src/common/error.h) after it has printed a negative result (a tampered ledger,
/// a claim in a --fail-on state), 128+N for a run stopped by signal N. It throws
/// proofline::Error for an error, with the status that error maps to.
using RunCommand = std::function<int()>;

/// Makes `run` what `command` does when it is typed; run_program returns its status.
void set_run(CLI::App& command, RunCommand run);

/// Runs `app` on argv and returns the exit status: the status the command's
/// RunCommand returned; for a proofline::Error it let out, its exit_status() after
/// one line "PROGRAM: MESSAGE" on stderr; 2 with one line for a parse error (an
/// unknown command or option gets the nearest one); 3 with "PROGRAM: internal
/// error: ..." for any other exception (a bug).
int run_program(CLI::App& app, int argc, char** argv);

/// Moves `value` into storage that is never destroyed and returns it: for the large
/// reads a command holds until it ends (10^4 claims' documents, verdicts and
/// statuses, whose destructors took a quarter of a second, one block at a time), the
/// memory goes back with the process instead. It stays reachable, so a leak checker
/// does not report it. Call it once per command run, not in a loop.
template <typename T>
T& kept_until_exit(T&& value) {
  static auto* kept = new std::vector<const void*>();
  T* stored = new T(std::forward<T>(value));
  kept->push_back(stored);
  return *stored;
}

/// Adds a command that only groups subcommands (`proofline export tiles`): one of
/// them is required.
CLI::App* add_command_group(CLI::App& app, const std::string& name, const std::string& description);

/// Adds the shared `--ledger FILE` option (src/cli/proofline/ledger_location.h says
/// which ledger is used without it).
void add_ledger_option(CLI::App& command, std::string* path);

/// Whether stdout / stderr is a terminal (progress lines only on a terminal).
bool stderr_is_terminal();

/// Adds `--version` to the program: "PROGRAM VERSION (commit COMMIT, protocol N)".
void add_version_flag(CLI::App& app, const std::string& commit, int protocol);

/// Adds `--ledger FILE` before the subcommand (`proofline --ledger X status`), parsed
/// into *path before any command runs; a command's own --ledger still wins.
void add_global_ledger_option(CLI::App& app, std::string* path);

/// The project version the program was built as ("0.9.0").
std::string program_version();

/// Every spelling of every option of `command`, as typed: "--fail-on", "-n".
std::vector<std::string> option_names(const CLI::App& command);

/// The known subcommand nearest to `word` by edit distance, or empty when none is
/// within a third of the word's length (at least 2 edits).
std::string nearest_command(const CLI::App& app, const std::string& word);

/// A duration in seconds with 3 significant digits: "0.0123 s", "1.23 s", "123 s".
std::string seconds_text(double seconds);

/// `document` as text for stdout (`indent` as nlohmann's dump), with every -0.0
/// written as 0: a reader (and a diff) should not see a sign on zero.
std::string json_text(const nlohmann::json& document, int indent = 2);

/// "1 claim", "3 claims".
std::string count_text(std::size_t count, const std::string& singular,
                       const std::string& plural = "");

}  // namespace proofline::cli
