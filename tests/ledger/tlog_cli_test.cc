// The outsider's path through the proofline program (issue 13): keys, signed
// checkpoints, verify --checkpoint, proofs checked here with RFC 9162's
// verification, tiles, the witness, and the attacks: a row slipped in with the
// sqlite3 program, and a history rewritten and re-signed with the same key.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "src/common/sha256.h"
#include "src/ledger/checkpoint.h"
#include "src/ledger/merkle.h"
#include "src/ledger/note.h"
#include "tests/ledger/ledger_test_util.h"
#include "tests/support/build_paths.h"

namespace proofline::ledger {
namespace {

using testing::TempDir;

using testing::CommandResult;
using testing::slurp;

class TlogCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string claims = std::string(proofline::test_paths::source_dir()) + "/claims/";
    nlohmann::json claim = nlohmann::json::parse(slurp(claims + "toy-growth.json"));
    for (const char* id : {"toy-a", "toy-b", "toy-c"}) {
      claim["id"] = id;
      std::ofstream(dir_.file(std::string(id) + ".json")) << claim.dump(2);
    }
    std::ofstream(dir_.file("toy-agent.sh")) << slurp(claims + "toy-agent.sh");
    ::chmod(dir_.file("toy-agent.sh").c_str(), 0755);  // register refuses an agent it cannot run
  }

  CommandResult run(const std::string& args) {
    return testing::run_proofline(dir_, args, "env -u PROOFLINE_KEY -u PROOFLINE_LEDGER");
  }

  SignedCheckpoint checkpoint_file(const std::string& name) {
    SignedCheckpoint checkpoint;
    EXPECT_TRUE(read_checkpoint_file(dir_.file(name), &checkpoint).ok()) << name;
    return checkpoint;
  }

  std::vector<Hash> proof_of(const std::string& text) {
    std::vector<Hash> proof;
    EXPECT_TRUE(parse_proof(text, "stdout", &proof).ok()) << text;
    return proof;
  }

  TempDir dir_;
};

TEST_F(TlogCliTest, KeygenWritesAPrivateKeyOnlyItsOwnerReadsAndAVerifierKey) {
  const CommandResult keygen = run("keygen example.org/mylog --out k");
  ASSERT_EQ(keygen.status, 0) << keygen.err;
  struct stat info {};
  ASSERT_EQ(::stat(dir_.file("k.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  const std::string key = slurp(dir_.file("k.key"));
  const std::string vkey = slurp(dir_.file("k.vkey"));
  std::smatch match;
  ASSERT_TRUE(std::regex_match(
      key, std::regex(R"(PRIVATE\+KEY\+example\.org/mylog\+[0-9a-f]{8}\+[A-Za-z0-9+/]{44}\n)")));
  ASSERT_TRUE(std::regex_match(
      vkey, match, std::regex(R"((example\.org/mylog)\+([0-9a-f]{8})\+([A-Za-z0-9+/]{44})\n)")));
  EXPECT_EQ(keygen.out, vkey);
  // The key hash is SHA-256(name ‖ 0x0A ‖ type ‖ public key)[:4] (c2sp.org/signed-note).
  std::string material;
  ASSERT_TRUE(note::base64_decode(match[3].str(), &material));
  ASSERT_EQ(material.size(), 33u);
  EXPECT_EQ(material[0], '\x01');
  EXPECT_EQ(match[2].str(), sha256_hex("example.org/mylog\n" + material).substr(0, 8));
  EXPECT_EQ(run("keygen example.org/mylog --out k").status, 2);  // never overwritten
  EXPECT_EQ(run("keygen 'bad name' --out j").status, 2);
}

TEST_F(TlogCliTest, OutsiderChecksTheLedgerGrewAppendOnlyFromAPublishedCheckpoint) {
  const CommandResult first = run("register toy-a.json");
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_NE(first.err.find("new signing key proofline.db.key"), std::string::npos) << first.err;
  struct stat info {};
  ASSERT_EQ(::stat(dir_.file("proofline.db.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  ASSERT_EQ(run("checkpoint --out old.txt").status, 0);
  ASSERT_EQ(run("register toy-b.json toy-c.json").status, 0);
  const CommandResult signed_now = run("checkpoint --out new.txt");
  ASSERT_EQ(signed_now.status, 0) << signed_now.err;
  EXPECT_EQ(signed_now.out, slurp(dir_.file("new.txt")));

  const SignedCheckpoint old_checkpoint = checkpoint_file("old.txt");
  const SignedCheckpoint new_checkpoint = checkpoint_file("new.txt");
  note::Verifier log_key;
  ASSERT_TRUE(note::read_verifier_file(dir_.file("proofline.db.vkey"), &log_key).ok());
  EXPECT_EQ(note::check(new_checkpoint.note, log_key), note::Check::kVerified);
  EXPECT_EQ(old_checkpoint.body.size, 1u);
  EXPECT_EQ(new_checkpoint.body.size, 3u);
  EXPECT_EQ(new_checkpoint.body.origin, log_key.name);

  const CommandResult verify = run("verify --checkpoint old.txt --key proofline.db.vkey");
  EXPECT_EQ(verify.status, 0) << verify.err;
  EXPECT_NE(verify.out.find("append-only extension of the checkpoint 1:"), std::string::npos);

  const CommandResult consistency = run("prove consistency --from old.txt --to new.txt");
  ASSERT_EQ(consistency.status, 0) << consistency.err;
  EXPECT_TRUE(merkle::verify_consistency(1, 3, old_checkpoint.body.root, new_checkpoint.body.root,
                                         proof_of(consistency.out)));
  for (std::uint64_t entry = 0; entry < 3; ++entry) {
    const CommandResult inclusion = run("prove inclusion --entry " + std::to_string(entry) +
                                        " --checkpoint new.txt --entry-out leaf.bin");
    ASSERT_EQ(inclusion.status, 0) << inclusion.err;
    const std::string leaf = slurp(dir_.file("leaf.bin"));
    EXPECT_NE(leaf.find("\"seq\":" + std::to_string(entry)), std::string::npos) << leaf;
    EXPECT_TRUE(merkle::verify_inclusion(entry, 3, sha256(std::string(1, '\0') + leaf),
                                         proof_of(inclusion.out), new_checkpoint.body.root));
  }
  EXPECT_EQ(run("prove inclusion --entry 3 --checkpoint new.txt").status, 1);

  const CommandResult json = run("verify --json --checkpoint new.txt --key proofline.db.vkey");
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json outcome = nlohmann::json::parse(json.out);
  EXPECT_EQ(outcome["intact"], true);
  EXPECT_EQ(outcome["covered"], 3);

  const CommandResult exported = run("export tiles site --checkpoint new.txt");
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_EQ(slurp(dir_.file("site/checkpoint")), slurp(dir_.file("new.txt")));
  EXPECT_EQ(std::filesystem::file_size(dir_.file("site/tile/0/000.p/3")), 3u * 32);
  EXPECT_TRUE(std::filesystem::exists(dir_.file("site/tile/entries/000.p/3")));
}

TEST_F(TlogCliTest, RowSlippedInWithTheSqliteProgramIsNamedAndReportsRefuse) {
  ASSERT_EQ(run("register toy-a.json toy-b.json").status, 0);
  ASSERT_EQ(run("status").status, 0);
  // Another process, without the key, appends entry 2 with a correct leaf hash.
  const std::string time = "2026-12-16T00:00:00.000000Z";
  const std::string payload = R"({"verdict":"confirmed"})";
  const Hash leaf = merkle::leaf_hash(entry_bytes(2, EntryKind::kVerdict, "toy-a", time, payload));
  const std::string sql =
      "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash) VALUES (2, 'verdict', "
      "'toy-a', '" +
      time + "', '" + payload + "', X'" + to_hex(leaf) + "');";
  std::ofstream(dir_.file("attack.sql")) << sql;
  ASSERT_EQ(std::system(
                ("sqlite3 '" + dir_.file("proofline.db") + "' < '" + dir_.file("attack.sql") + "'")
                    .c_str()),
            0);

  const CommandResult verify = run("verify");
  EXPECT_EQ(verify.status, 1);
  EXPECT_NE(verify.err.find("entries 2..2 are not covered by a signed checkpoint"),
            std::string::npos)
      << verify.err;
  const CommandResult status = run("status");
  EXPECT_EQ(status.status, 1);
  EXPECT_NE(status.err.find("entries 2..2 are not covered"), std::string::npos) << status.err;
  EXPECT_EQ(run("show toy-a").status, 1);
  EXPECT_EQ(run("report -o CLAIMS.md --no-plots").status, 1);
  EXPECT_EQ(run("status --unverified").status, 0);
  ASSERT_EQ(run("report -o CLAIMS.md --no-plots --unverified").status, 0);
  EXPECT_NE(slurp(dir_.file("CLAIMS.md")).find("UNVERIFIED"), std::string::npos);
  // The writer refuses to sign over the row: nothing is appended.
  const CommandResult more = run("register toy-c.json");
  EXPECT_NE(more.status, 0);
  EXPECT_NE(more.err.find("not covered by a signed checkpoint"), std::string::npos) << more.err;
  EXPECT_EQ(testing::raw_query(dir_.file("proofline.db"), "SELECT count(*) FROM entries"), "3");
  EXPECT_EQ(run("checkpoint").status, 1);
}

TEST_F(TlogCliTest, HistoryRewrittenAndResignedWithTheSameKeyIsCaughtByAnOldCheckpoint) {
  ASSERT_EQ(run("register toy-a.json toy-b.json").status, 0);
  ASSERT_EQ(run("checkpoint --out old.txt").status, 0);
  // The key holder starts over, keeping the key, with the claims in another order.
  for (const char* file : {"proofline.db", "proofline.db-wal", "proofline.db-shm"}) {
    std::filesystem::remove(dir_.file(file));
  }
  // The key's own record (proofline.db.key.state) knows the tree it signed: starting
  // over is refused until it is done on purpose, which says what is given up.
  EXPECT_EQ(run("register toy-b.json toy-a.json toy-c.json").status, 1);
  const CommandResult accepted = run("checkpoint --accept-rollback");
  ASSERT_EQ(accepted.status, 0) << accepted.err;
  EXPECT_NE(accepted.err.find("entries 0..1 (2) were removed"), std::string::npos) << accepted.err;
  ASSERT_EQ(run("register toy-b.json toy-a.json toy-c.json").status, 0);
  ASSERT_EQ(run("checkpoint --out new.txt").status, 0);
  ASSERT_EQ(run("verify").status, 0);  // self-consistent, every entry signed
  const CommandResult verify = run("verify --checkpoint old.txt --key proofline.db.vkey");
  EXPECT_EQ(verify.status, 1);
  EXPECT_NE(verify.err.find("does not match entries 0..2"), std::string::npos) << verify.err;
  EXPECT_EQ(run("prove consistency --from old.txt --to new.txt").status, 1);
}

TEST_F(TlogCliTest, ExistingSignedLedgerWithoutItsKeyRefusesToAppend) {
  ASSERT_EQ(run("register toy-a.json").status, 0);
  std::filesystem::remove(dir_.file("proofline.db.key"));
  const CommandResult refused = run("register toy-b.json");
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("no signing key"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1);
  EXPECT_EQ(testing::raw_query(dir_.file("proofline.db"), "SELECT count(*) FROM entries"), "1");
  EXPECT_FALSE(std::filesystem::exists(dir_.file("proofline.db.key")));
}

TEST_F(TlogCliTest, ReportsReadALedgerInAReadOnlyDirectory) {
  ASSERT_EQ(run("register toy-a.json").status, 0);
  ASSERT_EQ(run("report -o CLAIMS.md --no-plots").status, 0);
  const std::string report = slurp(dir_.file("CLAIMS.md"));
  EXPECT_NE(report.find("proofline verify --ledger proofline.db --checkpoint checkpoint.txt "
                        "--key proofline.db.vkey"),
            std::string::npos)
      << report;
  ASSERT_EQ(run("checkpoint --out cp.txt").status, 0);
  EXPECT_NE(report.find(slurp(dir_.file("cp.txt"))), std::string::npos);
  ::chmod(dir_.file("proofline.db").c_str(), 0444);
  EXPECT_EQ(run("status").status, 0);
  EXPECT_EQ(run("show toy-a").status, 0);
}

TEST_F(TlogCliTest, WitnessCosignsOnlyConsistentGrowth) {
  ASSERT_EQ(run("keygen example.org/witness --out w").status, 0);
  ASSERT_EQ(run("register toy-a.json").status, 0);
  ASSERT_EQ(run("checkpoint --out one.txt").status, 0);
  const std::string cosign = "witness cosign --log-key proofline.db.vkey --key w.key --state st ";
  const CommandResult first = run(cosign + "one.txt --out one.cosigned");
  ASSERT_EQ(first.status, 0) << first.err;
  const CommandResult verify =
      run("verify --checkpoint one.cosigned --key proofline.db.vkey --witness w.vkey");
  EXPECT_EQ(verify.status, 0) << verify.err;
  EXPECT_EQ(run("verify --checkpoint one.txt --key proofline.db.vkey --witness w.vkey").status, 1);

  ASSERT_EQ(run("register toy-b.json").status, 0);
  ASSERT_EQ(run("checkpoint --out two.txt").status, 0);
  const CommandResult without = run(cosign + "two.txt --out two.cosigned");
  EXPECT_EQ(without.status, 1);
  EXPECT_FALSE(std::filesystem::exists(dir_.file("two.cosigned")));
  const CommandResult proof = run("prove consistency --from one.txt --to two.txt");
  ASSERT_EQ(proof.status, 0);
  std::ofstream(dir_.file("bad.proof")) << "AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA=\n";
  EXPECT_EQ(run(cosign + "two.txt --proof bad.proof --out two.cosigned").status, 1);
  EXPECT_FALSE(std::filesystem::exists(dir_.file("two.cosigned")));
  std::ofstream(dir_.file("good.proof")) << proof.out;
  EXPECT_EQ(run(cosign + "two.txt --proof good.proof --out two.cosigned").status, 0);
  const CommandResult smaller = run(cosign + "one.txt --out again.cosigned");
  EXPECT_EQ(smaller.status, 1);
  EXPECT_NE(smaller.err.find("smaller"), std::string::npos) << smaller.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("again.cosigned")));
}

}  // namespace
}  // namespace proofline::ledger
