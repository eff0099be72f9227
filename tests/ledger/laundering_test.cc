// Signing must never launder a forgery (issue 21, the ledger): each attack run with
// the real proofline program against a ledger it wrote, by someone who can write
// the ledger file but holds no key, and by a log operator who holds one.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "src/ledger/checkpoint.h"
#include "src/ledger/merkle.h"
#include "src/ledger/note.h"
#include "src/ledger/subtrees.h"
#include "tests/cli/cli_run.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using cli_test::write_agent;
using cli_test::write_claim;
using testing::CommandResult;
using testing::raw_query;
using testing::raw_sql;
using testing::rows_of;
using testing::slurp;
using testing::TempDir;

// The whole forgery a co-researcher without the key can make: every verdict
// payload holding `from` gets `to` instead, every leaf hash is recomputed (RFC 6962,
// independently of the ledger's code), every stored subtree and head rebuilt, the
// signed checkpoints deleted, and the triggers put back with their exact SQL text
// so the schema check finds nothing. Returns the number of verdicts changed.
int forge_verdicts(const std::string& db, const std::string& from, const std::string& to) {
  const auto triggers = rows_of(db, "SELECT name, sql FROM sqlite_master WHERE type = 'trigger'");
  std::string drop;
  for (const auto& trigger : triggers) drop += "DROP TRIGGER " + trigger[0] + ";";
  EXPECT_EQ(raw_sql(db, drop), "");
  EXPECT_EQ(raw_sql(db, "UPDATE entries SET payload = replace(payload, '" + from + "', '" + to +
                            "') WHERE kind = 'verdict' AND instr(payload, '" + from + "') > 0"),
            "");
  const int changed = std::stoi(raw_query(
      db, "SELECT count(*) FROM entries WHERE kind = 'verdict' AND instr(payload, '" + to + "')"));
  merkle::Frontier tree;
  std::string rewrite = "DELETE FROM tree_nodes; DELETE FROM tree_heads; DELETE FROM checkpoints;";
  for (const auto& row :
       rows_of(db,
               "SELECT seq, kind, claim_id, time, payload, hex(claims_map) FROM entries "
               "ORDER BY seq")) {
    const Hash leaf = testing::independent_leaf_hash(std::stoull(row[0]), row[1], row[2], row[3],
                                                     row[4], testing::claims_map_of_hex(row[5]));
    rewrite += "UPDATE entries SET leaf_hash = X'" + to_hex(leaf) + "' WHERE seq = " + row[0] + ";";
    tree.add(leaf, [&](const merkle::Subtree& subtree) {
      if (subtree.height < merkle::kStoredMinHeight) return;
      rewrite += "INSERT INTO tree_nodes (height, idx, hash) VALUES (" +
                 std::to_string(subtree.height) + ", " + std::to_string(subtree.index) + ", X'" +
                 to_hex(subtree.hash) + "');";
    });
  }
  EXPECT_EQ(raw_sql(db, rewrite), "");
  for (const auto& trigger : triggers) EXPECT_EQ(raw_sql(db, trigger[1]), "") << trigger[1];
  return changed;
}

class LaunderingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_agent(dir_, "flat.sh", 1.2);  // gain 1.2 < 2: BROKEN
    for (const char* id : {"c", "d", "e"}) write_claim(dir_, id, "flat.sh");
  }

  CommandResult run(const std::string& args) {
    // `timeout`: a read that blocks is a failure of the test, not a hang of it.
    return testing::run_proofline(dir_, args, "timeout 60 env -u PROOFLINE_KEY");
  }
  std::string db() const { return dir_.file("proofline.db"); }
  std::string entries() const { return raw_query(db(), "SELECT count(*) FROM entries"); }

  TempDir dir_;
};

TEST_F(LaunderingTest, ForgedVerdictWithItsCheckpointsDeletedIsNeverSignedOver) {
  ASSERT_EQ(run("register c.json").status, 0);
  const CommandResult judged = run("run --all");
  ASSERT_EQ(judged.status, 0) << judged.err;
  ASSERT_NE(run("status").out.find("BROKEN"), std::string::npos);
  ASSERT_EQ(forge_verdicts(db(), "\"verdict\":\"BROKEN\"", "\"verdict\":\"CONFIRMED\""), 1);
  const std::string before = entries();

  // The victim's next ordinary append refuses, naming the first entry no
  // checkpoint it trusts covers, and appends nothing.
  const CommandResult next = run("register d.json");
  EXPECT_EQ(next.status, 1) << next.err;
  EXPECT_NE(next.err.find("proofline.db.key.state"), std::string::npos) << next.err;
  EXPECT_NE(next.err.find("entries 0..1 give"), std::string::npos) << next.err;
  EXPECT_NE(next.err.find("were rewritten"), std::string::npos) << next.err;
  EXPECT_NE(next.err.find("nothing was appended"), std::string::npos) << next.err;
  EXPECT_EQ(std::count(next.err.begin(), next.err.end(), '\n'), 1) << next.err;
  EXPECT_EQ(entries(), before);
  EXPECT_EQ(raw_query(db(), "SELECT count(*) FROM checkpoints"), "0");
  EXPECT_EQ(run("checkpoint").status, 1);
  EXPECT_EQ(raw_query(db(), "SELECT count(*) FROM checkpoints"), "0");
  // Nor do the readers take the forged CONFIRMED.
  const CommandResult status = run("status");
  EXPECT_EQ(status.status, 1) << status.out;
  EXPECT_EQ(status.out.find("CONFIRMED"), std::string::npos) << status.out;
  EXPECT_EQ(run("report -o CLAIMS.md --no-plots").status, 1);
  EXPECT_EQ(run("verify").status, 1);
}

TEST_F(LaunderingTest, ForgeryKeepingTheEarlierCheckpointsIsRefusedToo) {
  ASSERT_EQ(run("register c.json").status, 0);
  ASSERT_EQ(run("run --all").status, 0);
  ASSERT_EQ(run("register e.json").status, 0);
  // Only the checkpoints over the forged verdict go; the older ones still verify.
  const std::string verdict_seq =
      raw_query(db(), "SELECT seq FROM entries WHERE kind = 'verdict' LIMIT 1");
  const auto kept = rows_of(
      db(), "SELECT size, hex(root), note, time FROM checkpoints WHERE size <= " + verdict_seq +
                " ORDER BY id");
  ASSERT_FALSE(kept.empty());
  ASSERT_EQ(forge_verdicts(db(), "\"verdict\":\"BROKEN\"", "\"verdict\":\"CONFIRMED\""), 1);
  for (const auto& row : kept) {
    ASSERT_EQ(raw_sql(db(), "INSERT INTO checkpoints (size, root, note, time) VALUES (" + row[0] +
                                ", X'" + row[1] + "', '" + row[2] + "', '" + row[3] + "')"),
              "");
  }
  const std::string before = entries();
  const CommandResult next = run("register d.json");
  EXPECT_EQ(next.status, 1) << next.err;
  EXPECT_EQ(entries(), before);
  EXPECT_EQ(run("status").status, 1);
}

TEST_F(LaunderingTest, OlderCopyPutBackIsCaughtUntilTheRollbackIsAcceptedOnPurpose) {
  ASSERT_EQ(run("register c.json").status, 0);
  ASSERT_EQ(raw_sql(db(), "VACUUM INTO '" + dir_.file("backup.db") + "'"), "");
  ASSERT_EQ(run("register d.json").status, 0);
  ASSERT_EQ(run("run --all").status, 0);
  const std::string grown = entries();
  for (const char* file : {"proofline.db", "proofline.db-wal", "proofline.db-shm"}) {
    std::filesystem::remove(dir_.file(file));
  }
  std::filesystem::copy_file(dir_.file("backup.db"), db());
  ASSERT_EQ(entries(), "1");

  // The copy is a self-consistent signed ledger; only the signer's record knows better.
  const CommandResult append = run("register e.json");
  EXPECT_EQ(append.status, 1) << append.err;
  EXPECT_NE(append.err.find("the ledger holds 1"), std::string::npos) << append.err;
  EXPECT_NE(append.err.find("--accept-rollback"), std::string::npos) << append.err;
  EXPECT_EQ(entries(), "1");
  const CommandResult status = run("status");
  EXPECT_EQ(status.status, 1);
  EXPECT_NE(status.err.find("were removed"), std::string::npos) << status.err;
  EXPECT_EQ(run("status --unverified").status, 0);
  const CommandResult verify = run("verify");
  EXPECT_EQ(verify.status, 1);
  EXPECT_NE(verify.err.find("were removed"), std::string::npos) << verify.err;

  // Truncation (every entry gone) is the same case.
  const CommandResult accepted = run("checkpoint --accept-rollback");
  ASSERT_EQ(accepted.status, 0) << accepted.err;
  const std::string lost = std::to_string(std::stoi(grown) - 1);
  EXPECT_NE(accepted.err.find("given up: "), std::string::npos) << accepted.err;
  EXPECT_NE(accepted.err.find("entries 1.." + lost + " (" + lost + ")"), std::string::npos)
      << accepted.err;
  EXPECT_EQ(run("status").status, 0);
  const CommandResult after = run("register e.json");
  EXPECT_EQ(after.status, 0) << after.err;
  EXPECT_EQ(run("verify").status, 0);
}

TEST_F(LaunderingTest, TheSignersRecordIsSignedAndATornOneCountsAsNone) {
  ASSERT_EQ(run("register c.json").status, 0);
  const std::string record = dir_.file("proofline.db.key.state");
  struct stat info {};
  ASSERT_EQ(::stat(record.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  SignedCheckpoint recorded;
  ASSERT_TRUE(read_checkpoint_file(record, &recorded).ok());
  EXPECT_EQ(recorded.body.size, 1u);
  // A crash may leave it empty: the ledger's own latest checkpoint is trusted then.
  std::ofstream(record, std::ios::trunc).flush();
  EXPECT_EQ(run("register d.json").status, 0);
  ASSERT_TRUE(read_checkpoint_file(record, &recorded).ok());
  EXPECT_EQ(recorded.body.size, 2u);
  // A record whose signature is not the key's is tampering, refused.
  std::string text = slurp(record);
  const std::size_t line = text.find("\n\u2014 ");
  ASSERT_NE(line, std::string::npos) << text;
  // The signature's base64 ends "c0 c1 c2 =\n", c2 carrying 4 data bits and 2 padding
  // bits that a decoder ignores; the character changed here, before that last group,
  // carries 6 data bits, so the signature itself changes.
  char& changed = text[text.size() - 8];
  changed = changed == 'A' ? 'Q' : 'A';
  std::ofstream(record, std::ios::trunc) << text;
  const CommandResult forged = run("register e.json");
  EXPECT_EQ(forged.status, 1) << forged.err;
  EXPECT_EQ(entries(), "2");
  // A FIFO in its place is one line, not a hang.
  std::filesystem::remove(record);
  ASSERT_EQ(::mkfifo(record.c_str(), 0600), 0);
  const CommandResult fifo = run("register e.json");
  EXPECT_EQ(fifo.status, 1) << fifo.err;
  EXPECT_EQ(std::count(fifo.err.begin(), fifo.err.end(), '\n'), 1) << fifo.err;
  EXPECT_EQ(entries(), "2");
}

TEST_F(LaunderingTest, ReadersRefuseAnEditedPayloadUnlessToldToReadItUnverified) {
  ASSERT_EQ(run("register c.json").status, 0);
  ASSERT_EQ(run("run --all").status, 0);
  const std::string seq = raw_query(db(), "SELECT seq FROM entries WHERE kind = 'verdict'");
  // The payload alone is edited: the leaf hashes, the tree and the checkpoints stand.
  ASSERT_EQ(
      raw_sql(db(), std::string(testing::kDropTriggers) +
                        "UPDATE entries SET payload = replace(payload, "
                        "'\"verdict\":\"BROKEN\"', '\"verdict\":\"CONFIRMED\"') WHERE seq = " +
                        seq),
      "");
  ASSERT_NE(raw_query(db(), "SELECT payload FROM entries WHERE seq = " + seq).find("CONFIRMED"),
            std::string::npos);
  const std::string named = "entry " + seq + ": leaf hash does not match its contents";
  for (const char* command :
       {"status", "show c", "report -o CLAIMS.md --no-plots", "diff ledger --from 0"}) {
    const CommandResult refused = run(command);
    EXPECT_EQ(refused.status, 1) << command << "\n" << refused.out;
    EXPECT_NE(refused.err.find(named), std::string::npos) << command << ": " << refused.err;
    EXPECT_EQ(refused.out.find("CONFIRMED"), std::string::npos) << command << ": " << refused.out;
  }
  for (const char* command :
       {"status --unverified", "show c --unverified", "diff ledger --from 0 --unverified"}) {
    EXPECT_EQ(run(command).status, 0) << command;
  }
  ASSERT_EQ(run("report -o CLAIMS.md --no-plots --unverified").status, 0);
  const std::string report = slurp(dir_.file("CLAIMS.md"));
  EXPECT_LT(report.find("UNVERIFIED"), report.find("\n## ")) << report;
}

TEST_F(LaunderingTest, TwoConcurrentCosigningsOfASplitViewNeverBothSucceed) {
  ASSERT_EQ(run("keygen example.org/log --out log").status, 0);
  ASSERT_EQ(run("keygen example.org/witness --out w").status, 0);
  note::Signer log_key;
  ASSERT_TRUE(note::read_signer_file(dir_.file("log.key"), &log_key).ok());
  // A log operator holding its key shows two views of size 1.
  std::ofstream(dir_.file("a.txt")) << sign_checkpoint(log_key, 1, sha256("view a"));
  std::ofstream(dir_.file("b.txt")) << sign_checkpoint(log_key, 1, sha256("view b"));
  const std::string cosign = "witness cosign --log-key log.vkey --key w.key ";
  int both = 0;
  for (int round = 0; round < 40; ++round) {
    const std::string state = "st" + std::to_string(round);
    const std::string proofline =
        test_support::bin("proofline") + " " + cosign + "--state " + state + " ";
    const CommandResult race =
        test_support::run_shell(dir_, "(" + proofline + "a.txt --out a" + state + " & " +
                                          proofline + "b.txt --out b" + state + " & wait)");
    const bool a = std::filesystem::exists(dir_.file("a" + state));
    const bool b = std::filesystem::exists(dir_.file("b" + state));
    EXPECT_TRUE(a || b) << race.err;
    if (a && b) ++both;
  }
  EXPECT_EQ(both, 0) << "rounds where both views were cosigned";
}

TEST_F(LaunderingTest, APrivateKeyOthersCanReadIsRefusedWithTheRemedy) {
  ASSERT_EQ(run("register c.json").status, 0);
  ::chmod(dir_.file("proofline.db.key").c_str(), 0644);
  const CommandResult refused = run("register d.json");
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("chmod 600 proofline.db.key"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_EQ(entries(), "1");
  ::chmod(dir_.file("proofline.db.key").c_str(), 0640);
  EXPECT_EQ(run("register d.json").status, 2);
  ::chmod(dir_.file("proofline.db.key").c_str(), 0600);
  EXPECT_EQ(run("register d.json").status, 0);
}

TEST_F(LaunderingTest, AKeyGivenWithDashDashKeyPublishesItsVerifierWhereReadersLook) {
  ASSERT_EQ(run("keygen example.org/lab --out lab").status, 0);
  const CommandResult registered = run("register c.json --ledger lab.db --key lab.key");
  ASSERT_EQ(registered.status, 0) << registered.err;
  EXPECT_EQ(slurp(dir_.file("lab.db.vkey")), slurp(dir_.file("lab.vkey")));
  EXPECT_EQ(run("status --ledger lab.db").status, 0);
  for (const char* reader : {"status", "show c", "report -o R.md --no-plots"}) {
    const CommandResult read = run(std::string(reader) + " --ledger lab.db --key lab.vkey");
    EXPECT_EQ(read.status, 0) << reader << ": " << read.err;
  }
  // Another key's verifier does not vouch for this ledger.
  ASSERT_EQ(run("keygen example.org/other --out other").status, 0);
  EXPECT_EQ(run("status --ledger lab.db --key other.vkey").status, 1);
}

TEST_F(LaunderingTest, AFifoOrDevZeroGivenForASmallFileIsOneLineNotAHang) {
  ASSERT_EQ(run("register c.json").status, 0);
  ASSERT_EQ(run("checkpoint --out cp.txt").status, 0);
  ASSERT_EQ(run("keygen example.org/witness --out w").status, 0);
  ASSERT_EQ(::mkfifo(dir_.file("fifo").c_str(), 0600), 0);
  const std::string cosign = "witness cosign cp.txt --log-key proofline.db.vkey --out o ";
  const std::vector<std::string> commands = {
      "verify --checkpoint fifo",
      "verify --checkpoint /dev/zero",
      "verify --checkpoint cp.txt --key fifo",
      "verify --checkpoint cp.txt --key proofline.db.vkey --witness /dev/zero",
      "prove consistency --from fifo --to cp.txt",
      "register d.json --key fifo",
      "register d.json --key /dev/zero",
      "status --key fifo",
      "witness cosign fifo --log-key proofline.db.vkey --key w.key --state st --out o",
      cosign + "--key fifo --state st",
      cosign + "--key w.key --state st --proof fifo",
      cosign + "--key w.key --state st --proof /dev/zero",
  };
  for (const std::string& command : commands) {
    const CommandResult refused = run(command);
    EXPECT_EQ(refused.status, 2) << command << ": " << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1)
        << command << ": " << refused.err;
  }
  // The witness's own state file replaced by a FIFO.
  ASSERT_EQ(run(cosign + "--key w.key --state st").status, 0);
  for (const auto& file : std::filesystem::directory_iterator(dir_.file("st"))) {
    std::filesystem::remove(file.path());
    ASSERT_EQ(::mkfifo(file.path().c_str(), 0600), 0);
  }
  const CommandResult state = run(cosign + "--key w.key --state st");
  EXPECT_EQ(state.status, 2) << state.err;
  EXPECT_EQ(std::count(state.err.begin(), state.err.end(), '\n'), 1) << state.err;
  EXPECT_EQ(entries(), "1");
}

}  // namespace
}  // namespace proofline::ledger
