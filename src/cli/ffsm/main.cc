// ffsm: conditioning of a free-flying space manipulator (Jacobians, Γ, studies).
#include <CLI/CLI.hpp>

#include "src/build_info/build_info.h"
#include "src/claims/plan.h"
#include "src/cli/command_registry.h"
#include "src/cli/help_export.h"

// The EXIT STATUS section of the man page (README.md has the same table).
constexpr const char* kExitStatus =
    ".TP\n.B 0\nSuccess.\n"
    ".TP\n.B 1\nA completed study whose property does not hold (e.g. \\fBfactorize\\fR: the "
    "coefficients differ from the link-length ratios).\n"
    ".TP\n.B 2\nBad input or usage.\n"
    ".TP\n.B 3\nAn internal error.\n"
    ".TP\n.B 4\nThe environment or I/O failed (a full disk, a file too large, a permission, "
    "an OS call): the input was fine; fix the machine and run again.\n";

int main(int argc, char** argv) {
  CLI::App app{"ffsm: singularity analysis of a free-flying space manipulator", "ffsm"};
  app.require_subcommand(1);
  // ffsm speaks no agent protocol itself; its agents (rebuild-*) speak this one.
  proofline::cli::add_version_flag(app, proofline::project_commit(),
                                   proofline::claims::kProtocolVersion);
  proofline::cli::add_registered_commands("ffsm", app);
  proofline::cli::add_help_export_commands(app, kExitStatus);
  return proofline::cli::run_program(app, argc, argv);
}
