// Loading valid claim files: the docs/design.md §4 example, hashing, let order, agent naming.
#include <gtest/gtest.h>

#include <filesystem>

#include "src/claims/claim.h"
#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/common/sha256.h"
#include "tests/claims/temp_directory.h"
#include "tests/support/build_paths.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

const std::string kToyGrowth =
    std::string(proofline::test_paths::source_dir()) + "/claims/toy-growth.json";

TEST(ClaimLoader, DesignExampleLoadsAsWritten) {
  const Claim claim = load_claim_file(kToyGrowth);
  EXPECT_EQ(claim.id, "toy-growth");
  EXPECT_EQ(claim.title, "Toy growth");
  EXPECT_EQ(claim.statement, "y at least doubles over the sweep");
  ASSERT_EQ(claim.metrics.size(), 1u);
  EXPECT_EQ(claim.metrics.at("y"), rules::MetricKind::kSeries);
  ASSERT_EQ(claim.rule.let.size(), 1u);
  EXPECT_EQ(claim.rule.let[0].first, "gain");
  EXPECT_EQ(claim.rule.let[0].second, "last(y) / first(y)");
  EXPECT_EQ(claim.rule.confirmed, "gain >= 2");
  EXPECT_EQ(claim.rule.broken, "gain < 2");
  ASSERT_EQ(claim.rebuilds.size(), 1u);
  EXPECT_EQ(claim.rebuilds[0].agent, "./toy-agent.sh");
  EXPECT_EQ(claim.rebuilds[0].params, json({{"k", 2}}));
  EXPECT_TRUE(claim.skeptics.empty());
  EXPECT_EQ(claim.quorum, 1);
  EXPECT_TRUE(claim.depends_on.empty());
  EXPECT_EQ(claim.study, json::object());
}

// Claims that share a rule's text and metrics share its compiled form (compiled once
// per process); any difference in either compiles its own, which judges by its own text.
TEST(ClaimLoader, ClaimsWithTheSameRuleShareItsCompiledForm) {
  json document = read_json_file(kToyGrowth);
  const Claim first = claim_from_document(document, "a", "/");
  document["id"] = "other-claim";
  document["title"] = "Another title";
  const Claim second = claim_from_document(document, "b", "/");
  EXPECT_EQ(first.compiled.get(), second.compiled.get());

  json stricter = document;
  stricter["rule"]["confirmed"] = "gain >= 3";
  const Claim third = claim_from_document(stricter, "c", "/");
  EXPECT_NE(third.compiled.get(), first.compiled.get());
  const rules::MetricSet doubled = {{"y", rules::Series{"alpha", {1, 2}, {1.0, 2.5}}}};
  EXPECT_EQ(first.compiled->rule.evaluate(doubled).decision, rules::Decision::kConfirmed);
  EXPECT_EQ(third.compiled->rule.evaluate(doubled).decision, rules::Decision::kInconclusive);

  json more_metrics = document;  // the same text over other declared metrics
  more_metrics["metrics"]["z"] = "scalar";
  EXPECT_NE(claim_from_document(more_metrics, "d", "/").compiled.get(), first.compiled.get());

  json skeptical = document;  // a refutes_if makes the claim's own compiled rule
  skeptical["skeptics"] = {{{"agent", "skeptic-gain"}, {"refutes_if", "gain < 1"}}};
  const Claim fourth = claim_from_document(skeptical, "f", "/");
  EXPECT_NE(fourth.compiled.get(), first.compiled.get());
  ASSERT_NE(fourth.compiled->refutes_if_of(0), nullptr);
  EXPECT_EQ(first.compiled->refutes_if_of(0), nullptr);
}

TEST(ClaimLoader, RelativeAgentPathIsResolvedAgainstTheClaimFile) {
  const Claim claim = load_claim_file(kToyGrowth);
  const std::filesystem::path expected = std::filesystem::canonical(
      std::string(proofline::test_paths::source_dir()) + "/claims/toy-agent.sh");
  EXPECT_EQ(std::filesystem::path(claim.rebuilds[0].path), expected);
}

TEST(ClaimLoader, BuiltAgentNameHasNoPath) {
  json document = read_json_file(kToyGrowth);
  document["rebuilds"][0]["agent"] = "rebuild-linear";
  const Claim claim = claim_from_document(document, "doc", "/somewhere");
  EXPECT_EQ(claim.rebuilds[0].agent, "rebuild-linear");
  EXPECT_TRUE(claim.rebuilds[0].path.empty());
}

TEST(ClaimLoader, HashIsSha256OfTheCanonicalDocument) {
  const Claim claim = load_claim_file(kToyGrowth);
  // Independent: hash the canonical form of the file parsed by nlohmann directly.
  const json parsed = json::parse(read_text_file(kToyGrowth));
  EXPECT_EQ(claim.hash, sha256_hex(canonical_json(parsed)));
  EXPECT_EQ(claim.document, parsed);
}

TEST(ClaimLoader, WhiteSpaceAndKeyOrderDoNotChangeTheHash) {
  testing::TempDirectory directory;
  const json parsed = read_json_file(kToyGrowth);
  // Same content, one line, keys in nlohmann's sorted order rather than the file's.
  const std::string path = directory.write("same.json", parsed.dump());
  EXPECT_EQ(load_claim_file(path).hash, load_claim_file(kToyGrowth).hash);
}

TEST(ClaimLoader, AnyChangeOfContentChangesTheHash) {
  json changed = read_json_file(kToyGrowth);
  changed["rule"]["confirmed"] = "gain >= 2.0001";
  EXPECT_NE(claim_from_document(changed, "doc", "/").hash, load_claim_file(kToyGrowth).hash);
}

TEST(ClaimLoader, LetsAreOrderedByDependencyWhateverTheFileOrder) {
  json document = read_json_file(kToyGrowth);
  // "a" sorts first but needs "z", which needs "gain".
  document["rule"]["let"] = {{"a", "z * 2"}, {"z", "gain + 1"}, {"gain", "last(y) / first(y)"}};
  document["rule"]["confirmed"] = "a >= 2";
  const Claim claim = claim_from_document(document, "doc", "/");
  ASSERT_EQ(claim.rule.let.size(), 3u);
  EXPECT_EQ(claim.rule.let[0].first, "gain");
  EXPECT_EQ(claim.rule.let[1].first, "z");
  EXPECT_EQ(claim.rule.let[2].first, "a");
}

TEST(ClaimLoader, IndependentLetsAreOrderedByName) {
  json document = read_json_file(kToyGrowth);
  document["rule"]["let"] = {{"gain", "last(y) / first(y)"}, {"b", "first(y)"}, {"c", "last(y)"}};
  const Claim claim = claim_from_document(document, "doc", "/");
  ASSERT_EQ(claim.rule.let.size(), 3u);
  EXPECT_EQ(claim.rule.let[0].first, "b");
  EXPECT_EQ(claim.rule.let[1].first, "c");
  EXPECT_EQ(claim.rule.let[2].first, "gain");
}

TEST(ClaimLoader, NumberExponentsAreNotMistakenForLetNames) {
  json document = read_json_file(kToyGrowth);
  // "e5" must not count as a reference to a let named e5 (which would be a cycle).
  document["rule"]["let"] = {{"gain", "last(y) / first(y)"}, {"e5", "gain * 1e5"}};
  document["rule"]["confirmed"] = "e5 >= 2e5";
  const Claim claim = claim_from_document(document, "doc", "/");
  ASSERT_EQ(claim.rule.let.size(), 2u);
  EXPECT_EQ(claim.rule.let[0].first, "gain");
  EXPECT_EQ(claim.rule.let[1].first, "e5");
}

TEST(ClaimLoader, OptionalKeysAreRead) {
  json document = read_json_file(kToyGrowth);
  document["origin"] = "journal 000, section 3";
  document["depends_on"] = {"base-claim", "other-claim"};
  document["study"] = {{"mass_law", "cubic"}};
  document["skeptics"] = {{{"agent", "skeptic-gain"}, {"refutes_if", "gain < 1"}}};
  const Claim claim = claim_from_document(document, "doc", "/");
  EXPECT_EQ(claim.origin, "journal 000, section 3");
  EXPECT_EQ(claim.depends_on, (std::vector<std::string>{"base-claim", "other-claim"}));
  EXPECT_EQ(claim.study, json({{"mass_law", "cubic"}}));
  ASSERT_EQ(claim.skeptics.size(), 1u);
  EXPECT_EQ(claim.skeptics[0].refutes_if, std::optional<std::string>("gain < 1"));
  EXPECT_EQ(claim.skeptics[0].params, json::object());
}

TEST(ClaimLoader, ExplainedByAndPriorKnowledgeAreReadAndHashed) {
  json document = read_json_file(kToyGrowth);
  const std::string unhashed = load_claim_file(kToyGrowth).hash;
  document["explained_by"] = {"mechanism-a", "mechanism-b"};
  document["prior_knowledge"] = {{"results_seen", true}, {"what", "the README's table"}};
  const Claim claim = claim_from_document(document, "doc", "/");
  EXPECT_EQ(claim.explained_by, (std::vector<std::string>{"mechanism-a", "mechanism-b"}));
  ASSERT_TRUE(claim.prior_knowledge.has_value());
  EXPECT_TRUE(claim.prior_knowledge->results_seen);
  EXPECT_EQ(claim.prior_knowledge->what, "the README's table");
  // Part of the frozen document: the hash covers them.
  EXPECT_EQ(claim.hash, sha256_hex(canonical_json(document)));
  EXPECT_NE(claim.hash, unhashed);

  document["prior_knowledge"] = {{"results_seen", false}};  // "what" optional when unseen
  const Claim unseen = claim_from_document(document, "doc", "/");
  ASSERT_TRUE(unseen.prior_knowledge.has_value());
  EXPECT_FALSE(unseen.prior_knowledge->results_seen);
  EXPECT_TRUE(unseen.prior_knowledge->what.empty());
  EXPECT_FALSE(load_claim_file(kToyGrowth).prior_knowledge.has_value());
}

TEST(ClaimLoader, QuorumUpToTheNumberOfRebuildsIsAccepted) {
  json document = read_json_file(kToyGrowth);
  document["rebuilds"].push_back({{"agent", "rebuild-b"}});
  document["rebuilds"].push_back({{"agent", "rebuild-c"}});
  document["quorum"] = 3;
  EXPECT_EQ(claim_from_document(document, "doc", "/").quorum, 3);
}

TEST(ClaimLoader, MissingFileIsAnInputErrorNamingIt) {
  try {
    load_claim_file("/nonexistent/claim.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/claim.json: cannot open", 0), 0u);
  }
}

// The README's "every key" example must itself be a valid claim.
TEST(ClaimLoader, ReadmeCompleteExampleIsValid) {
  const std::string readme =
      read_text_file(std::string(proofline::test_paths::source_dir()) + "/claims/README.md");
  const std::string heading = "## A complete example with every key";
  const std::size_t section = readme.find(heading);
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = readme.find("```json\n", section);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = readme.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const json document = json::parse(readme.substr(begin + 8, end - begin - 8));
  const Claim claim = claim_from_document(document, "README.md", "/claims");
  EXPECT_EQ(claim.id, "arm-conditioning-rises");
  EXPECT_EQ(claim.quorum, 2);
  ASSERT_EQ(claim.rule.let.size(), 3u);
  EXPECT_EQ(claim.rule.let[2].first, "gamma_flat");  // after gamma_gain, which it uses
  EXPECT_EQ(claim.rebuilds[1].path, "/claims/my-rebuild.py");
  EXPECT_EQ(claim.skeptics[0].refutes_if, std::optional<std::string>("model_error > 1e-9"));
}

TEST(ClaimLoader, RoleNames) {
  EXPECT_STREQ(to_string(Role::kRebuild), "rebuild");
  EXPECT_STREQ(to_string(Role::kSkeptic), "skeptic");
}

}  // namespace
}  // namespace proofline::claims
