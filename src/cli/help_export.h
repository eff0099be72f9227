#pragma once
// Shell completion scripts and man pages generated from a program's command
// definitions (the CLI::App tree), so they never drift from what the program parses.
//
// The bash script defines _PROGRAM and `complete -F _PROGRAM PROGRAM`; the zsh script
// is a #compdef function. Both complete subcommand names at any depth and the
// options of the command typed so far. The man page is roff (man(7) macros).

#include <string>

namespace CLI {
class App;
}

namespace proofline::cli {

std::string bash_completion(const CLI::App& app);
std::string zsh_completion(const CLI::App& app);

/// `exit_status` is roff text for the EXIT STATUS section (one .TP per status).
std::string man_page(const CLI::App& app, const std::string& exit_status);

/// Adds `completion bash|zsh` and `man` to `app`; they print to stdout.
void add_help_export_commands(CLI::App& app, const std::string& exit_status);

}  // namespace proofline::cli
