// ffsm: conditioning of a free-flying space manipulator (Jacobians, Γ, studies).
#include <CLI/CLI.hpp>

#include "claims/plan.h"
#include "cli/command_registry.h"
#include "cli/help_export.h"
#include "common/build_info.h"

// The EXIT STATUS section of the man page (README.md has the same table).
constexpr const char* kExitStatus =
    ".TP\n.B 0\nSuccess.\n"
    ".TP\n.B 1\nA completed study whose property does not hold (e.g. \\fBfactorize\\fR: the "
    "coefficients differ from the link-length ratios).\n"
    ".TP\n.B 2\nBad input or usage.\n"
    ".TP\n.B 3\nAn internal error.\n";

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
