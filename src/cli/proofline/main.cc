// proofline: register claims with frozen rules, run agents, judge, report.
#include <CLI/CLI.hpp>

#include "cli/command_registry.h"

int main(int argc, char** argv) {
  CLI::App app{"Proofline: pre-registered claims, independent agents, a tamper-evident ledger",
               "proofline"};
  app.require_subcommand(1);
  proofline::cli::add_registered_commands("proofline", app);
  return proofline::cli::run_program(app, argc, argv);
}
