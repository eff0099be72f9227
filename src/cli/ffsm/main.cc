// ffsm: conditioning of a free-flying space manipulator (Jacobians, Γ, studies).
#include <CLI/CLI.hpp>

#include "cli/command_registry.h"

int main(int argc, char** argv) {
  CLI::App app{"ffsm: singularity analysis of a free-flying space manipulator", "ffsm"};
  app.require_subcommand(1);
  proofline::cli::add_registered_commands("ffsm", app);
  return proofline::cli::run_program(app, argc, argv);
}
