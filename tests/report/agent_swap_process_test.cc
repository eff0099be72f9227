// The attack on planning's per-process hash of an agent (src/claims/plan.h): between
// planning and launch, the agent's bytes are swapped for others of the same size and
// its times restored as `touch -r` does. The real program must then refuse the job
// or record the hash of the bytes that really ran, never the hash planned.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/report/synthesis_input.h"
#include "tests/support/scratch_directory.h"
#include "tests/support/shell_command.h"
#include "tests/support/toy_claim.h"

namespace proofline {
namespace {

using test_support::read_file;
using test_support::ScratchDirectory;
using test_support::write_file;

constexpr const char* kResult =
    "cat <<'JSON'\n"
    "{\"protocol\": 1, \"agent\": {\"name\": \"toy\", \"version\": \"1\"},"
    " \"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [1, 2], \"y\": [1.0, 2.5]}},"
    " \"checks\": []}\n"
    "JSON\n";

void executable(const std::string& path, const std::string& text) {
  write_file(path, text);
  ASSERT_EQ(::chmod(path.c_str(), 0755), 0);
}

TEST(AgentSwapProcessTest, SwappedBytesWithSizeAndMtimeKeptAreNotRecordedAsPlanned) {
  ScratchDirectory dir;
  const std::string victim = dir.file("victim.sh");
  const std::string original = std::string("#!/bin/sh\n# ONE\n") + kResult;
  const std::string swapped = std::string("#!/bin/sh\n# TWO\n") + kResult;  // same size
  executable(victim, original);
  ASSERT_EQ(std::system(("cp -p '" + victim + "' '" + dir.file("victim.ref") + "'").c_str()), 0);
  // The first rebuild swaps the second's bytes in place (same inode, same size) and
  // puts its times back, then reports as the toy agent does.
  executable(dir.file("swapper.sh"),
             "#!/bin/sh\nsed 's/# ONE/# TWO/' '" + dir.file("victim.ref") + "' > '" +
                 dir.file("victim.new") + "'\ncat '" + dir.file("victim.new") + "' > '" + victim +
                 "'\ntouch -r '" + dir.file("victim.ref") + "' '" + victim + "'\n" + kResult);
  nlohmann::json document = test_support::toy_claim_document("swap");
  document["rebuilds"] = {{{"agent", "./swapper.sh"}}, {{"agent", "./victim.sh"}}};
  write_file(dir.file("swap.json"), document.dump(2));
  const std::string proofline =
      test_support::bin("proofline") + " --ledger '" + dir.file("ledger.db") + "' ";
  ASSERT_EQ(test_support::run_shell(dir, proofline + "register swap.json").status, 0);
  // Settled for a second, so planning remembers the victim's hash.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const test_support::ShellOutcome run =
      test_support::run_shell(dir, proofline + "run --unconfined -j1 swap");
  ASSERT_EQ(read_file(victim), swapped) << "the swap did not happen: " << run.err;
  struct stat now {
  }, reference{};
  ASSERT_EQ(::stat(victim.c_str(), &now), 0);
  ASSERT_EQ(::stat(dir.file("victim.ref").c_str(), &reference), 0);
  ASSERT_EQ(now.st_mtim.tv_sec, reference.st_mtim.tv_sec);
  ASSERT_EQ(now.st_mtim.tv_nsec, reference.st_mtim.tv_nsec);
  ASSERT_EQ(now.st_size, reference.st_size);

  ledger::Options options;
  options.read_only = true;
  options.create_if_missing = false;
  std::unique_ptr<ledger::Ledger> ledger;
  ASSERT_TRUE(ledger::Ledger::open(dir.file("ledger.db"), options, &ledger).ok());
  const report::LedgerContents contents = report::read_ledger_contents(*ledger);
  int victim_verdicts = 0;
  for (const report::RecordedVerdict& verdict : contents.verdicts) {
    if (verdict.record.roster_index != 1) continue;
    ++victim_verdicts;
    const claims::VerdictRecord& record = verdict.record;
    if (record.verdict == claims::Verdict::kError) {
      EXPECT_NE(record.reason.find("changed since planning"), std::string::npos) << record.reason;
    } else {
      EXPECT_EQ(record.provenance.agent_sha256, sha256_hex(swapped))
          << "recorded the planned hash of bytes that did not run";
    }
    EXPECT_FALSE(record.verdict == claims::Verdict::kConfirmed &&
                 record.provenance.agent_sha256 == sha256_hex(original));
  }
  EXPECT_EQ(victim_verdicts, 1) << run.out << run.err;
}

}  // namespace
}  // namespace proofline
