// proofline: register claims with frozen rules, run agents, judge, report.
#include <CLI/CLI.hpp>

#include "src/build_info/build_info.h"
#include "src/claims/plan.h"
#include "src/cli/command_registry.h"
#include "src/cli/help_export.h"
#include "src/cli/proofline/ledger_access.h"

// The EXIT STATUS section of the man page (README.md has the same table).
constexpr const char* kExitStatus =
    ".TP\n.B 0\nSuccess.\n"
    ".TP\n.B 1\nA completed command whose result is negative: \\fBstatus \\-\\-fail\\-on\\fR found "
    "a "
    "claim in a listed state, \\fBverify\\fR found a bad entry or a head the ledger does not "
    "extend, or any command found the ledger damaged.\n"
    ".TP\n.B 2\nBad input or usage: one line on stderr names the file, the line:column or JSON "
    "path, and what was expected; a ledger that is not there, or a file that is not a ledger.\n"
    ".TP\n.B 3\nAn internal error.\n"
    ".TP\n.B 4\nThe environment or I/O failed (a full disk, a file too large, a permission, "
    "a read-only ledger, an OS call, a Slurm command that is missing or fails, another writer "
    "that changed the ledger first): the input was fine; fix the machine and run again.\n"
    ".TP\n.B 128+N\n\\fBrun\\fR or \\fBdemo\\fR stopped by signal N; verdicts already recorded "
    "stay.\n";

int main(int argc, char** argv) {
  CLI::App app{"Proofline: pre-registered claims, independent agents, a tamper-evident ledger",
               "proofline"};
  app.require_subcommand(1);
  proofline::cli::add_version_flag(app, proofline::project_commit(),
                                   proofline::claims::kProtocolVersion);
  proofline::cli::add_global_ledger_option(app);
  proofline::cli::add_registered_commands("proofline", app);
  proofline::cli::add_help_export_commands(app, kExitStatus);
  return proofline::cli::run_program(app, argc, argv, proofline::cli::convert_status_error);
}
