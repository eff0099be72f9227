// register / unchanged / refused / amend against a real SQLite ledger file.
#include "src/claims/claim_registry.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/ledger/ledger.h"
#include "tests/claims/temp_directory.h"
#include "tests/support/build_paths.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

const std::string kToyGrowth =
    std::string(proofline::test_paths::source_dir()) + "/claims/toy-growth.json";

class ClaimRegistryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(ledger::Ledger::open(directory_.file("ledger.db"), {}, &ledger_).ok());
    document_ = read_json_file(kToyGrowth);
  }

  std::uint64_t size() {
    std::uint64_t n = 0;
    EXPECT_TRUE(ledger_->size(&n).ok());
    return n;
  }

  // The InputError message of `call`, or "" when it is accepted.
  static std::string refusal_of(const std::function<void()>& call) {
    try {
      call();
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  }

  Claim write_and_load(const std::string& name, const json& document) {
    return load_claim_file(directory_.write(name, document.dump(2)));
  }

  testing::TempDirectory directory_;
  std::unique_ptr<ledger::Ledger> ledger_;
  json document_;
};

TEST_F(ClaimRegistryTest, FirstRegistrationAppendsVersionOne) {
  const Claim claim = write_and_load("toy.json", document_);
  const auto results = ClaimRegistry(*ledger_).register_claims({claim});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].outcome, RegisterOutcome::kRegistered);
  EXPECT_EQ(results[0].version, 1);
  ASSERT_TRUE(results[0].seq.has_value());
  EXPECT_EQ(size(), 1u);

  ledger::Entry entry;
  ASSERT_TRUE(ledger_->get(*results[0].seq, &entry).ok());
  EXPECT_EQ(entry.kind, ledger::EntryKind::kClaimRegistered);
  EXPECT_EQ(entry.claim_id, "toy-growth");
  const json payload = entry.payload_json();
  EXPECT_EQ(payload["id"], "toy-growth");
  EXPECT_EQ(payload["version"], 1);
  EXPECT_EQ(payload["hash"], claim.hash);
  EXPECT_EQ(payload["document"], document_);
  EXPECT_EQ(payload["source_path"], directory_.file("toy.json"));
}

TEST_F(ClaimRegistryTest, IdenticalRegistrationIsUnchangedAndAppendsNothing) {
  ClaimRegistry registry(*ledger_);
  registry.register_claims({write_and_load("toy.json", document_)});
  // Same content in another layout is the same claim.
  const Claim again = load_claim_file(directory_.write("toy2.json", document_.dump()));
  const auto results = registry.register_claims({again});
  EXPECT_EQ(results[0].outcome, RegisterOutcome::kUnchanged);
  EXPECT_FALSE(results[0].seq.has_value());
  EXPECT_EQ(size(), 1u);
}

TEST_F(ClaimRegistryTest, ChangedFileIsRefusedWithAPointerToAmend) {
  ClaimRegistry registry(*ledger_);
  registry.register_claims({write_and_load("toy.json", document_)});
  document_["rule"]["confirmed"] = "gain >= 1.5";
  const Claim changed = write_and_load("toy.json", document_);
  try {
    registry.register_claims({changed});
    FAIL() << "a changed claim was registered";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("proofline amend " + directory_.file("toy.json") + " --reason TEXT"),
              std::string::npos)
        << message;
    EXPECT_EQ(message.rfind(directory_.file("toy.json") + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  EXPECT_EQ(size(), 1u);
}

TEST_F(ClaimRegistryTest, ARefusedClaimInABatchLeavesTheLedgerUntouched) {
  ClaimRegistry registry(*ledger_);
  registry.register_claims({write_and_load("toy.json", document_)});
  json other = document_;
  other["id"] = "other-claim";
  json changed = document_;
  changed["quorum"] = 1;
  changed["statement"] = "y at least doubles, restated";
  EXPECT_THROW(registry.register_claims(
                   {write_and_load("other.json", other), write_and_load("toy.json", changed)}),
               InputError);
  EXPECT_EQ(size(), 1u);
  EXPECT_FALSE(registry.find("other-claim").has_value());
}

TEST_F(ClaimRegistryTest, TwoNewClaimsAreRegisteredTogether) {
  json other = document_;
  other["id"] = "other-claim";
  const auto results = ClaimRegistry(*ledger_).register_claims(
      {write_and_load("toy.json", document_), write_and_load("other.json", other)});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome, RegisterOutcome::kRegistered);
  EXPECT_EQ(results[1].outcome, RegisterOutcome::kRegistered);
  EXPECT_NE(*results[0].seq, *results[1].seq);
  EXPECT_EQ(size(), 2u);
}

// explained_by names registered claims (or claims of the same batch), and no cycle.
TEST_F(ClaimRegistryTest, ExplainedByMustNameARegisteredClaim) {
  ClaimRegistry registry(*ledger_);
  document_["explained_by"] = {"mechanism"};
  const Claim claim = write_and_load("toy.json", document_);
  EXPECT_EQ(refusal_of([&] { registry.register_claims({claim}); }),
            directory_.file("toy.json") +
                ": $.explained_by[0]: expected the id of a registered claim, found "
                "\"mechanism\", which is not registered (register it first, or in the same "
                "`proofline register` call)");
  EXPECT_EQ(size(), 0u);

  json mechanism = read_json_file(kToyGrowth);
  mechanism["id"] = "mechanism";
  // In the same batch, in either order, it counts as registered.
  const auto results = registry.register_claims({claim, write_and_load("m.json", mechanism)});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome, RegisterOutcome::kRegistered);
  EXPECT_EQ(results[1].outcome, RegisterOutcome::kRegistered);
  EXPECT_EQ(size(), 2u);
  EXPECT_EQ(registry.find("toy-growth")->latest().document["explained_by"], json({"mechanism"}));
}

TEST_F(ClaimRegistryTest, ExplainedByRefusesACycleAtRegistrationAndAmendment) {
  ClaimRegistry registry(*ledger_);
  json a = document_, b = document_, c = document_;
  a["id"] = "a";
  b["id"] = "b";
  c["id"] = "c";
  a["explained_by"] = {"b"};
  b["explained_by"] = {"a"};
  EXPECT_EQ(refusal_of([&] {
              registry.register_claims({write_and_load("a.json", a), write_and_load("b.json", b)});
            }),
            directory_.file("a.json") +
                ": $.explained_by[0]: expected explanations that do not lead back to \"a\", "
                "found the cycle a -> b -> a");
  EXPECT_EQ(size(), 0u);

  // c <- b <- a registered; then amending c to be explained by a closes a -> b -> c -> a.
  b["explained_by"] = {"c"};
  registry.register_claims(
      {write_and_load("c.json", c), write_and_load("b.json", b), write_and_load("a.json", a)});
  ASSERT_EQ(size(), 3u);
  c["explained_by"] = {"a"};
  EXPECT_EQ(refusal_of([&] { registry.amend_claim(write_and_load("c.json", c), "explain c"); }),
            directory_.file("c.json") +
                ": $.explained_by[0]: expected explanations that do not lead back to \"c\", "
                "found the cycle c -> a -> b -> c");
  EXPECT_EQ(size(), 3u);
  // An amendment naming an unregistered claim is refused the same way.
  c["explained_by"] = {"nowhere"};
  EXPECT_THROW(registry.amend_claim(write_and_load("c.json", c), "explain c"), InputError);
  EXPECT_EQ(size(), 3u);
  // A diamond is not a cycle.
  c["explained_by"] = json::array();
  a["explained_by"] = {"b", "c"};
  EXPECT_EQ(registry.amend_claim(write_and_load("a.json", a), "two mechanisms").outcome,
            RegisterOutcome::kAmended);
}

TEST_F(ClaimRegistryTest, AmendAppendsTheNextVersionAndKeepsTheOld) {
  ClaimRegistry registry(*ledger_);
  const Claim first = write_and_load("toy.json", document_);
  registry.register_claims({first});
  document_["rule"]["confirmed"] = "gain >= 1.5";
  document_["rule"]["broken"] = "gain < 1.5";
  const Claim second = write_and_load("toy.json", document_);
  const RegisterResult result = registry.amend_claim(second, "threshold from the pilot study");
  EXPECT_EQ(result.outcome, RegisterOutcome::kAmended);
  EXPECT_EQ(result.version, 2);

  const auto found = registry.find("toy-growth");
  ASSERT_TRUE(found.has_value());
  ASSERT_EQ(found->versions.size(), 2u);
  EXPECT_EQ(found->versions[0].hash, first.hash);
  EXPECT_EQ(found->versions[0].document["rule"]["confirmed"], "gain >= 2");
  EXPECT_EQ(found->versions[1].hash, second.hash);
  EXPECT_EQ(found->versions[1].reason, "threshold from the pilot study");
  EXPECT_EQ(found->versions[1].previous_hash, first.hash);
  EXPECT_EQ(found->latest().version, 2);

  ledger::Entry entry;
  ASSERT_TRUE(ledger_->get(*result.seq, &entry).ok());
  EXPECT_EQ(entry.kind, ledger::EntryKind::kClaimAmended);
}

TEST_F(ClaimRegistryTest, AfterAmendTheNewVersionRegistersAsUnchanged) {
  ClaimRegistry registry(*ledger_);
  registry.register_claims({write_and_load("toy.json", document_)});
  document_["statement"] = "y at least doubles over the whole sweep";
  const Claim second = write_and_load("toy.json", document_);
  registry.amend_claim(second, "wording");
  EXPECT_EQ(registry.register_claims({second})[0].outcome, RegisterOutcome::kUnchanged);
}

TEST_F(ClaimRegistryTest, AmendingAnUnregisteredClaimIsRefused) {
  EXPECT_THROW(ClaimRegistry(*ledger_).amend_claim(write_and_load("toy.json", document_), "why"),
               InputError);
  EXPECT_EQ(size(), 0u);
}

TEST_F(ClaimRegistryTest, AmendingWithAnEmptyReasonIsRefused) {
  ClaimRegistry registry(*ledger_);
  registry.register_claims({write_and_load("toy.json", document_)});
  document_["quorum"] = 1;
  document_["title"] = "Toy growth (2)";
  EXPECT_THROW(registry.amend_claim(write_and_load("toy.json", document_), "  "), InputError);
  EXPECT_EQ(size(), 1u);
}

TEST_F(ClaimRegistryTest, AmendingWithIdenticalContentAppendsNothing) {
  ClaimRegistry registry(*ledger_);
  const Claim claim = write_and_load("toy.json", document_);
  registry.register_claims({claim});
  EXPECT_EQ(registry.amend_claim(claim, "no change").outcome, RegisterOutcome::kUnchanged);
  EXPECT_EQ(size(), 1u);
}

TEST_F(ClaimRegistryTest, RegisteredRuleStaysFrozenWhenTheFileChanges) {
  ClaimRegistry registry(*ledger_);
  registry.register_claims({write_and_load("toy.json", document_)});
  document_["rule"]["confirmed"] = "gain >= 100";
  write_and_load("toy.json", document_);  // the file on disk now says something else
  const auto found = registry.find("toy-growth");
  ASSERT_TRUE(found.has_value());
  const Claim frozen = claim_from_registered(*found, found->latest());
  EXPECT_EQ(frozen.rule.confirmed, "gain >= 2");
  EXPECT_EQ(frozen.hash, found->latest().hash);
  EXPECT_EQ(frozen.rebuilds[0].path, directory_.file("toy-agent.sh"));
}

TEST_F(ClaimRegistryTest, AllListsClaimsInOrderOfFirstRegistration) {
  ClaimRegistry registry(*ledger_);
  json zeta = document_;
  zeta["id"] = "zeta";
  json alpha = document_;
  alpha["id"] = "alpha";
  registry.register_claims({write_and_load("z.json", zeta)});
  registry.register_claims({write_and_load("a.json", alpha)});
  zeta["title"] = "Zeta, amended";
  registry.amend_claim(write_and_load("z.json", zeta), "title");
  const auto claims = registry.all();
  ASSERT_EQ(claims.size(), 2u);
  EXPECT_EQ(claims[0].id, "zeta");
  EXPECT_EQ(claims[0].versions.size(), 2u);
  EXPECT_EQ(claims[1].id, "alpha");
}

TEST_F(ClaimRegistryTest, OutcomeNames) {
  EXPECT_STREQ(to_string(RegisterOutcome::kRegistered), "registered");
  EXPECT_STREQ(to_string(RegisterOutcome::kUnchanged), "unchanged");
  EXPECT_STREQ(to_string(RegisterOutcome::kAmended), "amended");
}

}  // namespace
}  // namespace proofline::claims
