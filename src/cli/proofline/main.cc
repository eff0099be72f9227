// proofline: register claims with frozen rules, run agents, judge, report.
#include <CLI/CLI.hpp>
#include <iostream>

#include "src/build_info/build_info.h"
#include "src/claims/plan.h"
#include "src/cli/command_registry.h"
#include "src/cli/help_export.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/terminal_text.h"
#include "src/report/gating.h"

// The EXIT STATUS section of the man page (README.md "Exit status" has the same
// codes, command by command).
constexpr const char* kExitStatus =
    ".TP\n.B 0\nSuccess: registered (or unchanged), every job has a verdict, printed, "
    "written, or the ledger is intact.\n"
    ".TP\n.B 1\nA completed command whose result is negative: \\fBrun\\fR had a job end in "
    "ERROR (recorded or not) or a claim it could not plan; \\fBstatus \\-\\-fail\\-on\\fR found "
    "a claim in a listed state; \\fBstatus \\-\\-verify\\fR or \\fBverify\\fR found a bad entry "
    "or a head the ledger does not extend; a checkpoint, signature or proof does not check "
    "out; or any command found the ledger damaged, or signed under another key.\n"
    ".TP\n.B 2\nBad input or usage: one line on stderr names the file, the line:column or JSON "
    "path, and what was expected (an unknown command or option gets the nearest one); a "
    "ledger that is not there, or a file that is not a ledger; a file that is not a claim "
    "file (\\fBregister \\-\\-keep\\-going\\fR registers the others and still exits 2).\n"
    ".TP\n.B 3\nAn internal error.\n"
    ".TP\n.B 4\nThe environment or I/O failed (a full disk, a file too large, a permission, "
    "a read-only ledger, an OS call, a Slurm command that is missing or fails, another writer "
    "that changed the ledger first): the input was fine; fix the machine and run again.\n"
    ".TP\n.B 128+N\n\\fBrun\\fR or \\fBdemo\\fR stopped by signal N; verdicts already recorded "
    "stay.\n";

// The claim format and the agent protocol, in brief (claims/README.md and
// agents/PROTOCOL.md are the full texts).
constexpr const char* kManSections =
    ".SH \"CLAIM FILES\"\n"
    "A claim is one JSON object, frozen by \\fBregister\\fR before any agent runs:\n"
    ".PP\n.nf\n"
    "{\"id\": \"toy\\-growth\", \"title\": \"Toy growth\",\n"
    " \"statement\": \"y at least doubles over the sweep\",\n"
    " \"metrics\": {\"y\": \"series\"},\n"
    " \"rule\": {\"let\": {\"gain\": \"last(y) / first(y)\"},\n"
    "          \"confirmed\": \"gain >= 2\", \"broken\": \"gain < 2\"},\n"
    " \"rebuilds\": [{\"agent\": \"./toy\\-agent.sh\", \"params\": {\"k\": 2}}],\n"
    " \"skeptics\": [], \"quorum\": 1}\n"
    ".fi\n.PP\n"
    "Required: \\fBid\\fR, \\fBtitle\\fR, \\fBstatement\\fR, \\fBmetrics\\fR (each \"scalar\" or "
    "\"series\"), \\fBrule\\fR (\\fBconfirmed\\fR and \\fBbroken\\fR expressions over the "
    "metrics and the optional \\fBlet\\fR names), \\fBrebuilds\\fR, \\fBskeptics\\fR, "
    "\\fBquorum\\fR. Optional: \\fBorigin\\fR, \\fBdepends_on\\fR, \\fBstudy\\fR, "
    "\\fBinputs\\fR, \\fBreport\\fR, and on a skeptic \\fBrefutes_if\\fR. An agent path is "
    "relative to the claim file. A changed file is refused; \\fBamend FILE \\-\\-reason "
    "TEXT\\fR records a new version. See claims/README.md and src/rules/README.md.\n"
    ".SH \"AGENT PROTOCOL\"\n"
    "An agent is any executable, started without a shell as \\fIAGENT\\fR \\-\\-job "
    "\\fI/ABSOLUTE/PATH/job.json\\fR, in a private work directory (its current directory, "
    "HOME and TMPDIR, the only place it can write), with an allowlisted environment, "
    "standard input /dev/null, confined, under a time limit (\\fB\\-\\-timeout\\fR). It "
    "prints one JSON document on standard output and exits 0:\n"
    ".PP\n.nf\n"
    "{\"protocol\": 1, \"agent\": {\"name\": \"toy\", \"version\": \"1\"},\n"
    " \"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [1, 2], \"y\": [1.0, 2.5]}},\n"
    " \"checks\": []}\n"
    ".fi\n.PP\n"
    "Anything else (a non-zero exit, a signal, a timeout, output that is not that document) "
    "is that job's ERROR, with the last line of its standard error as the reason. See "
    "agents/PROTOCOL.md.\n"
    ".SH FILES\n"
    ".TP\n.B proofline.db\nThe ledger: the one named by \\fB\\-\\-ledger\\fR or "
    "$PROOFLINE_LEDGER, else the nearest proofline.db in the working directory or above it "
    "(the search stops at a directory holding .git and at a file-system boundary).\n"
    ".TP\n.B proofline.db.key, proofline.db.vkey\nIts signing key (keep it secret) and "
    "verifier key (publish it).\n";

int main(int argc, char** argv) {
  // Whatever a command prints, from a claim, an agent, the ledger or an error, reaches
  // the terminal with its control sequences and bidi controls made visible.
  const proofline::VisibleTextGuard visible_out(std::cout);
  const proofline::VisibleTextGuard visible_err(std::cerr);
  CLI::App app{"Proofline: pre-registered claims, independent agents, a tamper-evident ledger",
               "proofline"};
  app.require_subcommand(1);
  proofline::cli::add_version_flag(app, proofline::project_commit(),
                                   proofline::claims::kProtocolVersion);
  // The environment is read here, once; commands resolve their ledger against it.
  proofline::cli::ProgramEnvironment& environment = proofline::cli::program_environment();
  environment = proofline::cli::read_program_environment();
  proofline::cli::add_global_ledger_option(app, &environment.global_ledger);
  proofline::cli::add_registered_commands("proofline", app);
  proofline::cli::CompletionHints hints;
  std::string states;
  for (const std::string& state : proofline::report::gate_states())
    states += (states.empty() ? "" : " ") + state;
  hints.option_values = {
      {"--fail-on", states}, {"--executor", "local slurm"}, {"--record-errors", "yes no"}};
  hints.ids_option = "--claim";
  hints.id_positionals = {"CLAIM", "ID"};
  hints.ids_command = "status --ids";
  proofline::cli::add_help_export_commands(app, kExitStatus, kManSections, hints);
  return proofline::cli::run_program(app, argc, argv);
}
