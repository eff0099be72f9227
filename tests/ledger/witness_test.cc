// The witness cosigns the first checkpoint of an origin, then only what a proof
// shows consistent with the last one, and refuses split views, smaller sizes and
// bad proofs without writing anything.
#include "src/ledger/witness.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "src/ledger/checkpoint.h"
#include "src/ledger/merkle.h"
#include "src/ledger/note.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

class WitnessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    log_key_ = std::make_shared<note::Signer>();
    ASSERT_TRUE(note::generate_signer("example.org/log", log_key_.get()).ok());
    ASSERT_TRUE(note::generate_signer("example.org/witness", &witness_key_).ok());
    Options options;
    options.signer = log_key_;
    ledger_ = testing::open_ledger(dir_.file("l.db"), options);
  }

  // Appends `count` entries (claim `claim`) and returns the signed checkpoint.
  std::string grow(int count, const std::string& claim = "c") {
    for (int i = 0; i < count; ++i) {
      EXPECT_TRUE(ledger_->append(testing::verdict(claim, i), nullptr).ok());
    }
    StoredCheckpoint checkpoint;
    EXPECT_TRUE(ledger_->sign_checkpoint(&checkpoint).ok());
    return checkpoint.note;
  }

  Status cosign(const std::string& note_text, std::optional<std::vector<Hash>> proof,
                std::string* out) {
    witness::Request request;
    request.checkpoint_path = "checkpoint";
    request.checkpoint_note = note_text;
    request.log_key = log_key_->verifier();
    request.witness_key = witness_key_;
    request.state_dir = dir_.file("state");
    request.proof = std::move(proof);
    request.timestamp = 1700000000;
    return witness::cosign(request, out);
  }

  std::string state() {
    std::ifstream in(witness::state_path(dir_.file("state"), log_key_->name));
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  testing::TempDir dir_{/*prefer_memory=*/true};
  std::shared_ptr<note::Signer> log_key_;
  note::Signer witness_key_;
  std::unique_ptr<Ledger> ledger_;
};

TEST_F(WitnessTest, FirstCheckpointIsCosignedWithBothWitnessLines) {
  const std::string first = grow(3);
  std::string cosigned;
  ASSERT_LEDGER_OK(cosign(first, std::nullopt, &cosigned));
  SignedCheckpoint parsed;
  ASSERT_LEDGER_OK(parse_signed_checkpoint(cosigned, "out", &parsed));
  EXPECT_EQ(cosigned.rfind(first, 0), 0u);  // the log's note, lines added
  EXPECT_EQ(note::check(parsed.note, log_key_->verifier()), note::Check::kVerified);
  EXPECT_EQ(note::check(parsed.note, witness_key_.verifier()), note::Check::kVerified);
  EXPECT_EQ(note::check(parsed.note, witness_key_.cosignature_verifier()), note::Check::kVerified);
  EXPECT_EQ(state(), first);
}

TEST_F(WitnessTest, LargerCheckpointNeedsAGoodConsistencyProof) {
  const std::string first = grow(3);
  std::string out;
  ASSERT_LEDGER_OK(cosign(first, std::nullopt, &out));
  const std::string second = grow(5);
  EXPECT_TRUE(cosign(second, std::nullopt, &out).is_corruption());  // a refusal
  std::vector<Hash> proof;
  ASSERT_LEDGER_OK(ledger_->consistency_proof(3, 8, &proof));
  std::vector<Hash> bad = proof;
  bad[0][0] ^= 1;
  out.clear();
  const Status refused = cosign(second, bad, &out);
  EXPECT_TRUE(refused.is_corruption()) << refused.to_string();
  EXPECT_NE(refused.message().find("bad proof"), std::string::npos);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(state(), first);  // nothing written
  ASSERT_LEDGER_OK(cosign(second, proof, &out));
  EXPECT_EQ(state(), second);
}

TEST_F(WitnessTest, SmallerSizeIsRefused) {
  const std::string first = grow(3);
  const std::string second = grow(2);
  std::vector<Hash> proof;
  ASSERT_LEDGER_OK(ledger_->consistency_proof(3, 5, &proof));
  std::string out;
  ASSERT_LEDGER_OK(cosign(first, std::nullopt, &out));
  ASSERT_LEDGER_OK(cosign(second, proof, &out));
  out.clear();
  const Status refused = cosign(first, std::nullopt, &out);
  EXPECT_TRUE(refused.is_corruption());
  EXPECT_NE(refused.message().find("smaller"), std::string::npos) << refused.message();
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(state(), second);
}

TEST_F(WitnessTest, SplitViewOfTheSameSizeIsRefused) {
  const std::string first = grow(4);
  std::string out;
  ASSERT_LEDGER_OK(cosign(first, std::nullopt, &out));
  // The same key signs another history of the same size.
  Options options;
  options.signer = log_key_;
  auto fork = testing::open_ledger(dir_.file("fork.db"), options);
  for (int i = 0; i < 4; ++i) ASSERT_LEDGER_OK(fork->append(testing::verdict("fork", i), nullptr));
  StoredCheckpoint other;
  ASSERT_LEDGER_OK(fork->sign_checkpoint(&other));
  out.clear();
  const Status refused = cosign(other.note, std::vector<Hash>{}, &out);
  EXPECT_TRUE(refused.is_corruption());
  EXPECT_NE(refused.message().find("split view"), std::string::npos) << refused.message();
  EXPECT_TRUE(out.empty());
  // And a larger fork with a proof from its own history is refused too.
  for (int i = 4; i < 9; ++i) ASSERT_LEDGER_OK(fork->append(testing::verdict("fork", i), nullptr));
  ASSERT_LEDGER_OK(fork->sign_checkpoint(&other));
  std::vector<Hash> fork_proof;
  ASSERT_LEDGER_OK(fork->consistency_proof(4, 9, &fork_proof));
  EXPECT_TRUE(cosign(other.note, fork_proof, &out).is_corruption());
  EXPECT_EQ(state(), first);
}

TEST_F(WitnessTest, CheckpointNotSignedByTheLogIsRefused) {
  note::Signer impostor;
  ASSERT_TRUE(note::generate_signer("example.org/log", &impostor).ok());
  std::string out;
  EXPECT_FALSE(cosign(sign_checkpoint(impostor, 0, merkle::empty_root()), std::nullopt, &out).ok());
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(std::filesystem::exists(witness::state_path(dir_.file("state"), "example.org/log")));
}

}  // namespace
}  // namespace proofline::ledger
