#pragma once
// Subcommands of a program register themselves, one file per command, so that
// adding a command never edits main(). A command file does:
//
//   namespace {
//   void add_verify(CLI::App& app) { auto* cmd = app.add_subcommand("verify", "..."); ... }
//   const proofline::cli::CommandRegistration kRegistration("proofline", 40, add_verify);
//   }
//
// The callback set with cmd->callback() runs the command; it returns by throwing
// proofline::cli::Exit{status} for a non-zero status, or InputError for bad input.

#include <functional>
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

/// Thrown by a command callback to end the program with `status` (e.g. 1 for a
/// tampered ledger) after it has printed what it had to say.
struct Exit {
  int status;
};

/// Runs `app` on argv: parse errors and InputError print one line to stderr and
/// give status 2; Exit{s} gives s; anything else unexpected gives 3.
int run_program(CLI::App& app, int argc, char** argv);

/// Adds the shared `--ledger FILE` option (default: $PROOFLINE_LEDGER, else proofline.db).
void add_ledger_option(CLI::App& command, std::string* path);

/// Whether stdout / stderr is a terminal (progress lines only on a terminal).
bool stderr_is_terminal();

}  // namespace proofline::cli
