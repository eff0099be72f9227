// The exit-status taxonomy (src/common/error.h, README "Exit status"), on real
// processes and real OS failures: a write the kernel refuses is the environment's
// failure (exit 4), a directory that is not there is bad input (exit 2), and neither
// leaves a file behind. The ledger's statuses reach the same exits through the one
// conversion (src/ledger/status_error.h, throw_error()). A command's negative result
// is the status it returns (command_registry.h, set_run), with no error line.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "src/cli/command_registry.h"
#include "src/common/error.h"
#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

namespace fs = std::filesystem;

// --- run_program: the two channels meet at the program's edge ----------------------

struct EdgeOutcome {
  int status = -1;
  std::string err;
};

// `program COMMAND` through run_program, each command of the program doing what
// its name says; stderr captured.
EdgeOutcome run_edge(const std::string& command) {
  CLI::App app{"edge", "edge"};
  app.require_subcommand(1);
  cli::set_run(*app.add_subcommand("succeeds"), [] { return 0; });
  cli::set_run(*app.add_subcommand("negative"), [] {
    std::cerr << "edge negative: the result is negative\n";
    return kExitNegative;
  });
  cli::set_run(*app.add_subcommand("interrupted"), [] { return 128 + 15; });
  cli::set_run(*app.add_subcommand("bad-input"), []() -> int {
    throw InputError("claims/x.json:3:14: expected ',' or '}', found 'r'");
  });
  cli::set_run(*app.add_subcommand("environment"), []() -> int {
    throw EnvironmentError("CLAIMS.md: cannot write: No space left on device");
  });
  cli::set_run(*app.add_subcommand("damaged"), []() -> int {
    throw Error(kExitNegative, "l.db: entry 3: leaf hash does not match its contents");
  });
  cli::set_run(*app.add_subcommand("bug"), []() -> int { throw std::logic_error("unreachable"); });
  std::string program = "edge";
  std::vector<char*> argv = {program.data(), const_cast<char*>(command.c_str())};
  std::ostringstream captured;
  std::streambuf* const saved = std::cerr.rdbuf(captured.rdbuf());
  EdgeOutcome outcome;
  outcome.status = cli::run_program(app, static_cast<int>(argv.size()), argv.data());
  std::cerr.rdbuf(saved);
  outcome.err = captured.str();
  return outcome;
}

TEST(ProgramEdge, TheStatusACommandReturnsIsTheExitStatus) {
  EXPECT_EQ(run_edge("succeeds").status, 0);
  EXPECT_EQ(run_edge("succeeds").err, "");
  const EdgeOutcome negative = run_edge("negative");
  EXPECT_EQ(negative.status, 1);
  // Only what the command printed itself: a negative result is no error.
  EXPECT_EQ(negative.err, "edge negative: the result is negative\n");
  EXPECT_EQ(run_edge("interrupted").status, 143);
  EXPECT_EQ(run_edge("interrupted").err, "");
}

TEST(ProgramEdge, AnErrorEndsWithItsStatusAndOneLine) {
  const EdgeOutcome bad = run_edge("bad-input");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "edge: claims/x.json:3:14: expected ',' or '}', found 'r'\n");
  const EdgeOutcome environment = run_edge("environment");
  EXPECT_EQ(environment.status, 4);
  EXPECT_EQ(environment.err, "edge: CLAIMS.md: cannot write: No space left on device\n");
  const EdgeOutcome damaged = run_edge("damaged");
  EXPECT_EQ(damaged.status, 1);
  EXPECT_EQ(damaged.err, "edge: l.db: entry 3: leaf hash does not match its contents\n");
}

TEST(ProgramEdge, AnyOtherExceptionIsAnInternalErrorExit3) {
  const EdgeOutcome bug = run_edge("bug");
  EXPECT_EQ(bug.status, 3);
  EXPECT_EQ(bug.err, "edge: internal error: unreachable\n");
}

// The real programs: a negative result reaches the exit status as the command's
// returned value, with the command's own output and no error line.
TEST(ExitStatus, AnIkWithoutASolutionExits1WithoutAnErrorLine) {
  ScratchDirectory dir;
  // 10 m from the base: out of reach of the default arm for both solvers.
  const Outcome run = shell(dir, bin("ffsm") + " ik --pose 10,0,0,1,0,0,0 --solver both");
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("numerical: failed"), std::string::npos) << run.out;
  EXPECT_EQ(run.err, "");
  const Outcome json = shell(dir, bin("ffsm") + " ik --pose 10,0,0,1,0,0,0 --solver both --json");
  EXPECT_EQ(json.status, 1) << json.err;
  EXPECT_FALSE(nlohmann::json::parse(json.out)["numerical"]["converged"].get<bool>()) << json.out;
  EXPECT_EQ(json.err, "");
}

TEST(ExitStatus, AStatusGateExits1WithOnlyItsOwnLine) {
  ScratchDirectory dir;
  write_agent(dir, "doubles.sh", 2.5);
  write_claim(dir, "grows", "doubles.sh");
  ASSERT_EQ(proofline(dir, "register grows.json --ledger l.db").status, 0);
  // Registered, never run: INCOMPLETE.
  const Outcome run = proofline(dir, "status --ledger l.db --fail-on incomplete");
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_EQ(run.err, "proofline status: 1 claim is in a --fail-on state\n");
  EXPECT_NE(run.out.find("grows"), std::string::npos) << run.out;
  EXPECT_EQ(proofline(dir, "status --ledger l.db --fail-on broken").status, 0);
}

// `ffsm map` writing its CSV under a file-size limit of zero: the kernel refuses the
// first write with EFBIG (SIGXFSZ ignored, as a shell's `trap '' XFSZ` does, so the
// process sees the error instead of dying). stderr goes through a pipe, which the
// limit does not cover; the exit status is echoed after it.
Outcome map_under_file_size_limit(const ScratchDirectory& dir, const std::string& out) {
  const std::string line = "( ( trap '' XFSZ; ulimit -f 0; exec " + bin("ffsm") +
                           " map --axes 3,5 --resolution 3 --q 0.1,0.2,0.3,0.4,0.5,0.6 --out " +
                           out + " ) 2>&1; echo \"exit=$?\" ) | cat";
  return shell(dir, line);
}

TEST(ExitStatus, AWriteTheKernelRefusesIsAnEnvironmentFailureExit4) {
  ScratchDirectory dir;
  const Outcome run = map_under_file_size_limit(dir, "map.csv");
  EXPECT_NE(run.out.find("exit=4"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("map.csv: cannot write: File too large"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("internal error"), std::string::npos) << run.out;
  // Nothing half-written: neither the file nor its temporary.
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().rfind("map.csv", 0), std::string::npos)
        << entry.path();
  }
}

TEST(ExitStatus, AnOutputDirectoryThatIsNotThereIsBadInputExit2) {
  ScratchDirectory dir;
  const Outcome run = shell(
      dir, bin("ffsm") +
               " map --axes 3,5 --resolution 3 --q 0.1,0.2,0.3,0.4,0.5,0.6 --out missing/map.csv");
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("missing/map.csv: cannot create: No such file or directory"),
            std::string::npos)
      << run.err;
}

TEST(ExitStatus, TheSameCommandWithoutTheLimitSucceeds) {
  ScratchDirectory dir;
  const Outcome run =
      shell(dir, bin("ffsm") +
                     " map --axes 3,5 --resolution 3 --q 0.1,0.2,0.3,0.4,0.5,0.6 --out map.csv");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir.file("map.csv")));
}

TEST(ExitStatus, TheManualListsEveryExitStatus) {
  ScratchDirectory dir;
  for (const char* program : {"proofline", "ffsm"}) {
    const Outcome run = shell(dir, bin(program) + " man");
    ASSERT_EQ(run.status, 0) << program << ": " << run.err;
    for (const char* status : {".B 2", ".B 3", ".B 4"}) {
      EXPECT_NE(run.out.find(status), std::string::npos) << program << " man page lacks " << status;
    }
  }
}

// --- The ledger's failures, one exit each -------------------------------------------

// A shell prefix that runs a command without root's power to ignore file modes, so
// that a permission means the same in a root CI container as for a user.
std::string unprivileged() {
  return ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups -- " : "";
}

Outcome register_unprivileged(const ScratchDirectory& dir, const std::string& args) {
  return shell(dir, unprivileged() + bin("proofline") + " register " + args);
}

// One line on stderr, naming `file`.
void expect_one_line_naming(const Outcome& run, const std::string& file) {
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find(file), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
}

// A scratch directory an unprivileged user can work in, with a registrable claim.
void prepare_claim(const ScratchDirectory& dir) {
  ASSERT_EQ(::chmod(dir.path().c_str(), 0777), 0);
  write_agent(dir, "doubles.sh", 2.5);
  write_claim(dir, "grows", "doubles.sh");
}

TEST(LedgerExitStatus, RegisterIntoAReadOnlyDirectoryExits4NamingTheLedger) {
  ScratchDirectory dir;
  prepare_claim(dir);
  ASSERT_EQ(::mkdir(dir.file("sealed").c_str(), 0555), 0);
  ASSERT_EQ(::chmod(dir.file("sealed").c_str(), 0555), 0);  // whatever the umask
  const Outcome run = register_unprivileged(dir, "grows.json --ledger sealed/l.db");
  EXPECT_EQ(run.status, 4) << run.err;
  expect_one_line_naming(run, "sealed/l.db: cannot write to the ledger: directory sealed");
  EXPECT_TRUE(fs::is_empty(dir.file("sealed")));
}

TEST(LedgerExitStatus, RegisterIntoAReadOnlyLedgerFileExits4NamingIt) {
  ScratchDirectory dir;
  prepare_claim(dir);
  ASSERT_EQ(proofline(dir, "register grows.json --ledger l.db").status, 0);
  write_claim(dir, "second", "doubles.sh");
  const std::string before = read_file(dir.file("l.db"));
  ASSERT_EQ(::chmod(dir.file("l.db").c_str(), 0444), 0);
  // The key is not the point here: it is made the unprivileged writer's own (a
  // private key others can read is refused).
  if (::geteuid() == 0) {
    ASSERT_EQ(::chown(dir.file("l.db.key").c_str(), 65534, 65534), 0);
  }
  const Outcome run = register_unprivileged(dir, "second.json --ledger l.db");
  EXPECT_EQ(run.status, 4) << run.err;
  expect_one_line_naming(run, "l.db: cannot write to the ledger: the file is read-only");
  EXPECT_EQ(read_file(dir.file("l.db")), before);
}

TEST(LedgerExitStatus, StatusOfAMissingLedgerExits2NamingIt) {
  ScratchDirectory dir;
  const Outcome run = proofline(dir, "status --ledger absent.db");
  EXPECT_EQ(run.status, 2) << run.err;
  expect_one_line_naming(run, "absent.db: no ledger here");
  EXPECT_FALSE(fs::exists(dir.file("absent.db")));
}

TEST(LedgerExitStatus, ADirectoryGivenAsTheLedgerExits2NamingIt) {
  ScratchDirectory dir;
  prepare_claim(dir);
  ASSERT_EQ(::mkdir(dir.file("folder.db").c_str(), 0755), 0);
  for (const char* command : {"status", "log", "register grows.json"}) {
    const Outcome run = proofline(dir, std::string(command) + " --ledger folder.db");
    EXPECT_EQ(run.status, 2) << command << ": " << run.err;
    expect_one_line_naming(run, "folder.db: not a proofline ledger (it is a directory)");
  }
  EXPECT_TRUE(fs::is_empty(dir.file("folder.db")));
}

TEST(LedgerExitStatus, AFileThatIsNotSqliteExits2AndIsLeftUntouched) {
  ScratchDirectory dir;
  prepare_claim(dir);
  const std::string text = "these are my notes, not a database\n";
  write_file(dir.file("notes.db"), text);
  for (const char* command : {"status", "head", "register grows.json"}) {
    const Outcome run = proofline(dir, std::string(command) + " --ledger notes.db");
    EXPECT_EQ(run.status, 2) << command << ": " << run.err;
    expect_one_line_naming(run, "notes.db: not a proofline ledger (not an SQLite database)");
  }
  EXPECT_EQ(read_file(dir.file("notes.db")), text);
}

// The size field of `proofline head` (SIZE:ROOT), or -1.
long ledger_size(const ScratchDirectory& dir) {
  const Outcome head = proofline(dir, "head --ledger l.db");
  if (head.status != 0) return -1;
  return std::stol(head.out.substr(0, head.out.find(':')));
}

// An agent whose result (its series of 40 000 points, recorded in the verdict) is
// larger than a file-size limit of 256 KiB lets through: run's only large write is
// the verdict's append to the ledger's WAL.
void write_large_result_agent(const ScratchDirectory& dir) {
  std::string x;
  std::string y;
  for (int i = 1; i <= 40000; ++i) {
    x += (i > 1 ? "," : "") + std::to_string(i);
    y += i == 1 ? "1.0" : i == 40000 ? ",2.5" : ",1.5";
  }
  write_file(dir.file("result.json"),
             "{\"protocol\": 1, \"agent\": {\"name\": \"large\", \"version\": \"1\"}, "
             "\"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [" +
                 x + "], \"y\": [" + y + "]}}, \"checks\": []}\n");
  write_file(dir.file("large.sh"), "#!/bin/sh\nexec cat '" + dir.file("result.json") + "'\n");
  ASSERT_EQ(::chmod(dir.file("large.sh").c_str(), 0755), 0);
}

TEST(LedgerExitStatus, AnAppendTheFileSizeLimitRefusesExits4AndWritesNothing) {
  ScratchDirectory dir;
  write_large_result_agent(dir);
  write_claim(dir, "grows", "large.sh");
  ASSERT_EQ(proofline(dir, "register grows.json --ledger l.db").status, 0);
  const long before = ledger_size(dir);
  ASSERT_GT(before, 0);
  ASSERT_LT(fs::file_size(dir.file("l.db")), 200u * 1024);  // the limit is above the file
  // SIGXFSZ ignored (as `trap '' XFSZ` does), so the process sees EFBIG and says so.
  const Outcome run = shell(dir, "( trap '' XFSZ; ulimit -f 256; exec " + bin("proofline") +
                                     " run --all --unconfined --ledger l.db )");
  EXPECT_EQ(run.status, 4) << run.out << run.err;
  expect_one_line_naming(run, "l.db: cannot append");
  // Nothing half-written: the ledger verifies and holds what it held.
  const Outcome verify = proofline(dir, "verify --ledger l.db");
  EXPECT_EQ(verify.status, 0) << verify.err;
  EXPECT_EQ(ledger_size(dir), before);
  // The input was fine: without the limit the same command records the verdict.
  const Outcome again = proofline(dir, "run --all --unconfined --ledger l.db");
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_GT(ledger_size(dir), before);
}

TEST(LedgerExitStatus, ASlurmRunWithoutSbatchOnPathExits4NamingIt) {
  ScratchDirectory dir;
  prepare_claim(dir);
  ASSERT_EQ(proofline(dir, "register grows.json --ledger l.db").status, 0);
  ASSERT_EQ(::mkdir(dir.file("empty-bin").c_str(), 0755), 0);
  const long before = ledger_size(dir);
  const Outcome run = shell(dir, "PATH='" + dir.file("empty-bin") + "' " + bin("proofline") +
                                     " run --all --executor slurm --unconfined --ledger l.db");
  EXPECT_EQ(run.status, 4) << run.err;
  expect_one_line_naming(run, "sbatch is not on PATH");
  EXPECT_EQ(ledger_size(dir), before);
  EXPECT_FALSE(fs::exists(dir.file("proofline-spool")));
}

// A stored claim whose document no longer matches its hash (edited with the
// append-only trigger dropped and put back, so the schema still checks) is a damaged
// ledger: exit 1 naming the file and the entry, as verify finds too, not bad input.
TEST(LedgerExitStatus, AStoredClaimEditedInTheLedgerExits1NamingTheEntry) {
  ScratchDirectory dir;
  prepare_claim(dir);
  ASSERT_EQ(proofline(dir, "register grows.json --ledger l.db").status, 0);
  const Outcome edit = shell(
      dir,
      "python3 -c \"import sqlite3; c = sqlite3.connect('l.db'); t = c.execute(\\\"SELECT sql "
      "FROM sqlite_master WHERE name = 'entries_no_update'\\\").fetchone()[0]; c.execute('DROP "
      "TRIGGER entries_no_update'); c.execute(\\\"UPDATE entries SET payload = replace(payload, "
      "'gain >= 2', 'gain >= 1') WHERE seq = 0\\\"); c.execute(t); c.commit()\"");
  ASSERT_EQ(edit.status, 0) << edit.err;
  const Outcome run = proofline(dir, "status --ledger l.db");
  EXPECT_EQ(run.status, 1) << run.err;
  // The ledger refuses the entry before the claim registry reads it (its leaf hash).
  expect_one_line_naming(run, "l.db: entry 0: leaf hash does not match its contents");
  EXPECT_EQ(proofline(dir, "verify --ledger l.db").status, 1);
}

}  // namespace
}  // namespace proofline::cli_test
