#pragma once
// Shell completion scripts and man pages generated from a program's command
// definitions (the CLI::App tree), so they never drift from what the program parses.
//
// The bash script defines _PROGRAM and `complete -F _PROGRAM PROGRAM`; the zsh script
// is a #compdef function. Both complete subcommand names at any depth and the
// options of the command typed so far. The man page is roff (man(7) macros).

#include <map>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace proofline::cli {

/// What the generated scripts complete beyond command and option names. An option
/// that takes a value completes file paths unless `option_values` lists its words
/// (a comma-separated list completes after its last comma) or it is `ids_option`;
/// a positional named FILE completes file paths, one named in `id_positionals` the
/// words `ids_command` prints (run with the --ledger typed on the line, if any).
struct CompletionHints {
  std::map<std::string, std::string> option_values;  // "--fail-on" -> "BROKEN CONTESTED ..."
  std::string ids_option;                            // "--claim"
  std::vector<std::string> id_positionals;           // "CLAIM", "ID"
  std::string ids_command;                           // prints one id a line; ARGS: --ledger X
};

std::string bash_completion(const CLI::App& app, const CompletionHints& hints = {});
std::string zsh_completion(const CLI::App& app, const CompletionHints& hints = {});

/// `exit_status` is roff text for the EXIT STATUS section (one .TP per status);
/// `sections`, roff text of further sections (.SH ...) put before SEE ALSO.
std::string man_page(const CLI::App& app, const std::string& exit_status,
                     const std::string& sections = "");

/// Adds `completion bash|zsh` and `man` to `app`; they print to stdout.
void add_help_export_commands(CLI::App& app, const std::string& exit_status,
                              const std::string& man_sections = "",
                              const CompletionHints& hints = {});

}  // namespace proofline::cli
