// One claim's contents read through the claim index (read_claim_contents, what
// `proofline show` reads) give that claim the same versions, verdicts and status as
// the whole ledger does (read_ledger_contents, what `proofline status` reads), for
// claims whose status depends on ancestors, a mechanism, an amendment and a cycle.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "src/claims/claim_registry.h"
#include "src/claims/verdict_key.h"
#include "src/common/json_file.h"
#include "src/ledger/ledger.h"
#include "src/report/synthesis.h"
#include "src/report/synthesis_input.h"
#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline::report {
namespace {

using nlohmann::json;
using test_support::ScratchDirectory;
using test_support::write_file;

class ClaimContentsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(ledger::Ledger::open(dir_.file("ledger.db"), {}, &ledger_).ok());
    toy_ = read_json_file(std::string(test_paths::source_dir()) + "/claims/toy-growth.json");
    // The claims' agent, so that their jobs plan and their identities are recorded.
    std::filesystem::copy_file(std::string(test_paths::source_dir()) + "/claims/toy-agent.sh",
                               dir_.file("toy-agent.sh"));
  }

  claims::Claim claim(const std::string& id, const json& extra, int threshold = 2) {
    json document = toy_;
    document["id"] = id;
    document["rule"]["confirmed"] = "gain >= " + std::to_string(threshold);
    document["rule"]["broken"] = "gain < " + std::to_string(threshold);
    document.update(extra);
    const std::string path = dir_.file(id + "-" + std::to_string(threshold) + ".json");
    write_file(path, document.dump(2));
    return claims::load_claim_file(path);
  }

  void register_claims(const std::vector<claims::Claim>& claims) {
    claims::ClaimRegistry(*ledger_).register_claims(claims);
  }

  // A verdict of rebuilds[0] of `id`'s version `version` (hash `hash`).
  void verdict(const std::string& id, int version, const std::string& hash,
               claims::Verdict verdict) {
    claims::VerdictRecord record;
    record.claim_hash = hash;
    record.claim_version = version;
    record.role = claims::Role::kRebuild;
    record.roster_index = 0;
    record.agent = "./toy-agent.sh";
    record.params = {{"k", 2}};
    record.inputs_key = id + "-job-" + std::to_string(version);
    record.verdict = verdict;
    record.reason = "recorded by the test";
    std::uint64_t seq = 0;
    ASSERT_TRUE(ledger_->append(claims::verdict_entry(id, json(record)), &seq).ok());
  }

  ScratchDirectory dir_;
  std::unique_ptr<ledger::Ledger> ledger_;
  json toy_;
};

json versions_json(const claims::RegisteredClaim& claim) {
  json out = json::array();
  for (const claims::RegisteredVersion& version : claim.versions) {
    out.push_back({version.version, version.hash, version.document, version.seq, version.time,
                   version.reason, version.previous_hash, version.source_path});
  }
  return out;
}

json verdicts_json(const std::vector<RecordedVerdict>& verdicts) {
  json out = json::array();
  for (const RecordedVerdict& verdict : verdicts) {
    out.push_back({verdict.claim_id, verdict.seq, verdict.time, json(verdict.record)});
  }
  return out;
}

const claims::RegisteredClaim* find_claim(const LedgerContents& contents, const std::string& id) {
  for (const claims::RegisteredClaim& claim : contents.claims) {
    if (claim.id == id) return &claim;
  }
  return nullptr;
}

json status_of(const LedgerContents& contents, const std::string& id) {
  for (const ClaimStatus& status :
       synthesize(claim_inputs(contents, claims::PlanOptions{}), contents.verdicts)) {
    if (status.id == id) return status_json(status);
  }
  return nullptr;
}

TEST_F(ClaimContentsTest, OneClaimsContentsGiveItTheWholeLedgersStatus) {
  const claims::Claim a = claim("a", json::object());
  register_claims({a, claim("m", json::object()), claim("u", json::object())});
  register_claims({claim("b", {{"depends_on", {"a"}}}),
                   claim("e", {{"depends_on", {"f"}}}),  // f comes later: a cycle
                   claim("f", {{"depends_on", {"e"}}}), claim("g", {{"depends_on", {"ghost"}}})});
  register_claims({claim("c", {{"depends_on", {"b"}}, {"explained_by", {"m"}}})});
  // a's rule is amended: its version-1 verdict is older, its version-2 one counts.
  const std::string a1 = a.hash;
  verdict("a", 1, a1, claims::Verdict::kBroken);
  const claims::Claim a2 = claim("a", json::object(), 3);
  claims::ClaimRegistry(*ledger_).amend_claim(a2, "the threshold was 3");
  for (const char* id : {"b", "c", "e", "f", "g", "u"}) {
    const std::optional<claims::RegisteredClaim> registered =
        claims::ClaimRegistry(*ledger_).find(id);
    ASSERT_TRUE(registered);
    verdict(id, 1, registered->latest().hash, claims::Verdict::kConfirmed);
  }
  verdict("a", 2, a2.hash, claims::Verdict::kConfirmed);
  verdict("m", 1, claims::ClaimRegistry(*ledger_).find("m")->latest().hash,
          claims::Verdict::kBroken);
  verdict("u", 1, claims::ClaimRegistry(*ledger_).find("u")->latest().hash,
          claims::Verdict::kError);

  const LedgerContents whole = read_ledger_contents(*ledger_);
  ASSERT_EQ(whole.claims.size(), 8u);
  for (const char* id : {"a", "b", "c", "e", "f", "g", "m", "u"}) {
    SCOPED_TRACE(id);
    const LedgerContents one = read_claim_contents(*ledger_, id);
    ASSERT_NE(find_claim(one, id), nullptr);
    EXPECT_EQ(versions_json(*find_claim(one, id)), versions_json(*find_claim(whole, id)));
    EXPECT_EQ(verdicts_json(verdicts_of(one, id)), verdicts_json(verdicts_of(whole, id)));
    const json status = status_of(one, id);
    EXPECT_EQ(status, status_of(whole, id));
    EXPECT_FALSE(status.is_null());
  }

  // What the statuses above depend on, checked against the rules of synthesis.h:
  // c holds through b and a (a at version 2), m is its mechanism, e and f close a cycle.
  const json c = status_of(read_claim_contents(*ledger_, "c"), "c");
  EXPECT_EQ(c["status"], "CONFIRMED");
  EXPECT_EQ(c["ancestors"]["hold"], true);
  EXPECT_EQ(c["mechanism_text"], "stated mechanism: BROKEN (m)");
  EXPECT_EQ(status_of(read_claim_contents(*ledger_, "e"), "e")["ancestors"]["failing"],
            json({"f"}));
  EXPECT_EQ(status_of(read_claim_contents(*ledger_, "g"), "g")["ancestors"]["unknown"],
            json({"ghost"}));
  EXPECT_EQ(status_of(read_claim_contents(*ledger_, "u"), "u")["status"], "INCOMPLETE");
}

TEST_F(ClaimContentsTest, ReadsOnlyTheClaimsItsStatusDependsOn) {
  register_claims({claim("a", json::object()), claim("m", json::object()),
                   claim("n", json::object()), claim("u", json::object())});
  register_claims({claim("k", {{"explained_by", {"n"}}})});
  register_claims({claim("b", {{"depends_on", {"a"}}, {"explained_by", {"m"}}}),
                   claim("c", {{"depends_on", {"b"}}, {"explained_by", {"k"}}})});
  verdict("u", 1, claims::ClaimRegistry(*ledger_).find("u")->latest().hash,
          claims::Verdict::kConfirmed);
  // c: its ancestors b and a, and its own mechanism k, not b's mechanism m nor k's n.
  std::vector<std::string> ids;
  const LedgerContents contents = read_claim_contents(*ledger_, "c");
  for (const claims::RegisteredClaim& claim : contents.claims) ids.push_back(claim.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"a", "k", "b", "c"}));  // order of registration
  EXPECT_TRUE(contents.verdicts.empty());
  EXPECT_TRUE(read_claim_contents(*ledger_, "nope").claims.empty());
}

}  // namespace
}  // namespace proofline::report
