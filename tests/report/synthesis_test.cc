// The verdict algebra of docs/design.md §5 on hand-built verdict records.
#include "src/report/synthesis.h"

#include <gtest/gtest.h>

namespace proofline::report {
namespace {

using claims::AgentSpec;
using claims::Claim;
using claims::VerdictRecord;
using nlohmann::json;

class SynthesisTest : public ::testing::Test {
 protected:
  // A claim with `rebuilds` rebuild agents and `skeptics` skeptic agents.
  ClaimInput claim(const std::string& id, int rebuilds, int skeptics, int quorum,
                   std::vector<std::string> depends_on = {}) {
    ClaimInput input;
    input.claim.id = id;
    input.claim.hash = "hash-of-" + id;
    input.claim.source_path = "/claims/" + id + ".json";
    input.claim.quorum = quorum;
    input.claim.depends_on = std::move(depends_on);
    for (int i = 0; i < rebuilds; ++i) input.claim.rebuilds.push_back(agent("rebuild", i));
    for (int i = 0; i < skeptics; ++i) input.claim.skeptics.push_back(agent("skeptic", i));
    input.version = 1;
    return input;
  }

  static AgentSpec agent(const std::string& role, int index) {
    AgentSpec spec;
    spec.agent = role + "-" + std::to_string(index);
    return spec;
  }

  // A record of `role`[index] for `input`'s current version.
  RecordedVerdict record(const ClaimInput& input, const std::string& role, int index,
                         const std::string& verdict) {
    RecordedVerdict recorded;
    recorded.claim_id = input.claim.id;
    recorded.seq = next_seq_++;
    recorded.record.claim_hash = input.claim.hash;
    recorded.record.claim_version = input.version;
    recorded.record.role = *claims::parse_role(role);
    recorded.record.roster_index = index;
    recorded.record.agent = role + "-" + std::to_string(index);
    recorded.record.verdict = claims::parse_verdict(verdict);
    recorded.record.reason = "because";
    return recorded;
  }

  static claims::VariantRecord variant(const std::string& label, const std::string& verdict,
                                       std::optional<bool> refutes_if = std::nullopt) {
    claims::VariantRecord v;
    v.label = label;
    v.verdict = *claims::parse_verdict(verdict);
    v.refutes_if = std::move(refutes_if);
    return v;
  }

  ClaimStatus only(const ClaimInput& input, const std::vector<RecordedVerdict>& verdicts) {
    const auto statuses = synthesize({input}, verdicts);
    EXPECT_EQ(statuses.size(), 1u);
    return statuses.at(0);
  }

  std::uint64_t next_seq_ = 10;
};

TEST_F(SynthesisTest, AgreeingRebuildsGiveTheirCommonVerdict) {
  const ClaimInput c = claim("c", 2, 0, 2);
  const ClaimStatus s =
      only(c, {record(c, "rebuild", 0, "CONFIRMED"), record(c, "rebuild", 1, "CONFIRMED")});
  EXPECT_EQ(s.status, claims::ClaimState::kConfirmed);
  EXPECT_EQ(s.rebuilds.verdict_name(), "CONFIRMED");
  EXPECT_EQ(s.rebuilds.agree, 2);
  EXPECT_EQ(s.rebuilds.total, 2);
  EXPECT_TRUE(s.holds);
  EXPECT_FALSE(s.stale);
}

// Giving the verdicts up (they move into the statuses) changes no status: checked
// against the synthesis that copies them, with older verdicts, repeated jobs, a
// skeptic and an ERROR among them.
TEST_F(SynthesisTest, TakingTheVerdictsGivesTheStatusesOfCopyingThem) {
  const std::vector<ClaimInput> claims = {claim("a", 2, 1, 1), claim("b", 1, 0, 1, {"a"}),
                                          claim("c", 2, 0, 2)};
  std::vector<RecordedVerdict> verdicts = {
      record(claims[0], "rebuild", 0, "BROKEN"),    record(claims[0], "rebuild", 0, "CONFIRMED"),
      record(claims[0], "rebuild", 1, "CONFIRMED"), record(claims[0], "skeptic", 0, "BROKEN"),
      record(claims[1], "rebuild", 0, "CONFIRMED"), record(claims[2], "rebuild", 0, "ERROR"),
      record(claims[2], "rebuild", 1, "CONFIRMED")};
  for (std::size_t i = 0; i < verdicts.size(); ++i) verdicts[i].seq = 10 + i;
  const std::vector<ClaimStatus> copied = synthesize(claims, verdicts);
  const std::vector<ClaimStatus> taken = synthesize(claims, std::vector<RecordedVerdict>(verdicts));
  ASSERT_EQ(taken.size(), copied.size());
  for (std::size_t i = 0; i < copied.size(); ++i) {
    EXPECT_EQ(status_json(taken[i]), status_json(copied[i])) << copied[i].id;
    ASSERT_EQ(taken[i].jobs.size(), copied[i].jobs.size());
    for (std::size_t j = 0; j < copied[i].jobs.size(); ++j) {
      ASSERT_EQ(taken[i].jobs[j].verdict.has_value(), copied[i].jobs[j].verdict.has_value());
      if (!copied[i].jobs[j].verdict) continue;
      EXPECT_EQ(taken[i].jobs[j].verdict->seq, copied[i].jobs[j].verdict->seq);
      EXPECT_EQ(nlohmann::json(taken[i].jobs[j].verdict->record),
                nlohmann::json(copied[i].jobs[j].verdict->record));
    }
  }
  EXPECT_EQ(copied[0].jobs[0].verdict->seq, 11u);  // the newest of rebuilds[0]
}

TEST_F(SynthesisTest, AgreeingBrokenRebuildsGiveBroken) {
  const ClaimInput c = claim("c", 1, 0, 1);
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "BROKEN")});
  EXPECT_EQ(s.status, claims::ClaimState::kBroken);
  EXPECT_FALSE(s.holds);
}

TEST_F(SynthesisTest, InconclusiveRebuildsGiveInconclusive) {
  const ClaimInput c = claim("c", 2, 0, 2);
  const ClaimStatus s =
      only(c, {record(c, "rebuild", 0, "INCONCLUSIVE"), record(c, "rebuild", 1, "INCONCLUSIVE")});
  EXPECT_EQ(s.status, claims::ClaimState::kInconclusive);
  EXPECT_EQ(s.rebuilds.verdict_name(), "INCONCLUSIVE");
}

TEST_F(SynthesisTest, OppositeRebuildVerdictsAreContested) {
  const ClaimInput c = claim("c", 2, 0, 1);
  const ClaimStatus s =
      only(c, {record(c, "rebuild", 0, "CONFIRMED"), record(c, "rebuild", 1, "BROKEN")});
  EXPECT_EQ(s.status, claims::ClaimState::kContested);
  EXPECT_EQ(s.rebuilds.verdict_name(), "SPLIT");
  EXPECT_EQ(s.rebuilds.agree, 1);
}

TEST_F(SynthesisTest, QuorumMetDespiteAnInconclusiveRebuild) {
  const ClaimInput c = claim("c", 3, 0, 2);
  const ClaimStatus s =
      only(c, {record(c, "rebuild", 0, "CONFIRMED"), record(c, "rebuild", 1, "INCONCLUSIVE"),
               record(c, "rebuild", 2, "CONFIRMED")});
  EXPECT_EQ(s.status, claims::ClaimState::kConfirmed);
  EXPECT_EQ(s.rebuilds.agree, 2);
  EXPECT_EQ(s.rebuilds.total, 3);
}

TEST_F(SynthesisTest, QuorumNotMetIsInconclusive) {
  const ClaimInput c = claim("c", 3, 0, 2);
  const ClaimStatus s =
      only(c, {record(c, "rebuild", 0, "CONFIRMED"), record(c, "rebuild", 1, "INCONCLUSIVE"),
               record(c, "rebuild", 2, "INCONCLUSIVE")});
  EXPECT_EQ(s.status, claims::ClaimState::kInconclusive);
  EXPECT_EQ(s.rebuilds.verdict_name(), "INCONCLUSIVE");
  EXPECT_EQ(s.rebuilds.agree, 2);
}

TEST_F(SynthesisTest, AMissingJobMakesItIncompleteAndStale) {
  const ClaimInput c = claim("c", 2, 0, 1);
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "CONFIRMED")});
  EXPECT_EQ(s.status, claims::ClaimState::kIncomplete);
  EXPECT_TRUE(s.stale);
  EXPECT_EQ(s.stale_reasons,
            std::vector<std::string>{"rebuilds[1] (rebuild-1) has no verdict for version 1"});
}

TEST_F(SynthesisTest, AnErroredJobMakesItIncomplete) {
  const ClaimInput c = claim("c", 1, 1, 1);
  const ClaimStatus s =
      only(c, {record(c, "rebuild", 0, "CONFIRMED"), record(c, "skeptic", 0, "ERROR")});
  EXPECT_EQ(s.status, claims::ClaimState::kIncomplete);
}

TEST_F(SynthesisTest, TheNewestVerdictOfAJobCounts) {
  const ClaimInput c = claim("c", 1, 0, 1);
  const RecordedVerdict old = record(c, "rebuild", 0, "ERROR");
  const RecordedVerdict fresh = record(c, "rebuild", 0, "CONFIRMED");
  EXPECT_EQ(only(c, {fresh, old}).status,
            claims::ClaimState::kConfirmed);  // order in the input does not matter
  const RecordedVerdict newer_error = record(c, "rebuild", 0, "ERROR");
  EXPECT_EQ(only(c, {fresh, newer_error}).status, claims::ClaimState::kIncomplete);
}

TEST_F(SynthesisTest, SkepticVariantWithTheOppositeVerdictRefutes) {
  const ClaimInput c = claim("c", 1, 1, 1);
  RecordedVerdict skeptic = record(c, "skeptic", 0, "INCONCLUSIVE");
  skeptic.record.variants = {variant("cubic", "CONFIRMED"), variant("linear", "BROKEN")};
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "CONFIRMED"), skeptic});
  EXPECT_EQ(s.status, claims::ClaimState::kContested);
  EXPECT_EQ(s.skeptics.refuted, 1);
  EXPECT_EQ(s.skeptics.total, 1);
  ASSERT_EQ(s.jobs.size(), 2u);
  EXPECT_TRUE(s.jobs[1].refutes);
  EXPECT_EQ(
      s.jobs[1].refutations,
      std::vector<std::string>{"variant \"linear\" gives BROKEN against the rebuilds' CONFIRMED"});
}

TEST_F(SynthesisTest, SkepticTopLevelOppositeVerdictRefutes) {
  const ClaimInput c = claim("c", 1, 1, 1);
  const ClaimStatus s =
      only(c, {record(c, "rebuild", 0, "BROKEN"), record(c, "skeptic", 0, "CONFIRMED")});
  EXPECT_EQ(s.status, claims::ClaimState::kContested);
  EXPECT_EQ(s.skeptics.refuted, 1);
}

TEST_F(SynthesisTest, InconclusiveVariantsDoNotRefute) {
  const ClaimInput c = claim("c", 1, 1, 1);
  RecordedVerdict skeptic = record(c, "skeptic", 0, "INCONCLUSIVE");
  skeptic.record.variants = {variant("a", "INCONCLUSIVE"), variant("b", "CONFIRMED")};
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "CONFIRMED"), skeptic});
  EXPECT_EQ(s.status, claims::ClaimState::kConfirmed);
  EXPECT_EQ(s.skeptics.refuted, 0);
}

TEST_F(SynthesisTest, RefutesIfTrueOnAVariantRefutes) {
  const ClaimInput c = claim("c", 1, 1, 1);
  RecordedVerdict skeptic = record(c, "skeptic", 0, "INCONCLUSIVE");
  skeptic.record.variants = {variant("a", "CONFIRMED", false), variant("b", "CONFIRMED", true)};
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "CONFIRMED"), skeptic});
  EXPECT_EQ(s.status, claims::ClaimState::kContested);
  EXPECT_EQ(s.jobs[1].refutations,
            std::vector<std::string>{"its refutes_if holds on variant \"b\""});
}

TEST_F(SynthesisTest, UndefinedRefutesIfDoesNotRefute) {
  const ClaimInput c = claim("c", 1, 1, 1);
  RecordedVerdict skeptic = record(c, "skeptic", 0, "INCONCLUSIVE");
  skeptic.record.refutes_if.reset();
  skeptic.record.variants = {variant("a", "INCONCLUSIVE", std::nullopt)};
  EXPECT_EQ(only(c, {record(c, "rebuild", 0, "CONFIRMED"), skeptic}).status,
            claims::ClaimState::kConfirmed);
}

TEST_F(SynthesisTest, TopLevelRefutesIfTrueRefutesEvenWithoutAConsensus) {
  const ClaimInput c = claim("c", 1, 1, 1);
  RecordedVerdict skeptic = record(c, "skeptic", 0, "INCONCLUSIVE");
  skeptic.record.refutes_if = true;
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "INCONCLUSIVE"), skeptic});
  EXPECT_EQ(s.status, claims::ClaimState::kContested);
  EXPECT_EQ(s.skeptics.refuted, 1);
}

TEST_F(SynthesisTest, ASkepticsFailedCheckRefutes) {
  const ClaimInput c = claim("c", 1, 1, 1);
  RecordedVerdict skeptic = record(c, "skeptic", 0, "CONFIRMED");
  skeptic.record.checks = {{"model equals live model", false, "differs at alpha = 1"}};
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "CONFIRMED"), skeptic});
  EXPECT_EQ(s.status, claims::ClaimState::kContested);
  EXPECT_EQ(s.jobs[1].refutations,
            std::vector<std::string>{"check \"model equals live model\" failed"});
}

TEST_F(SynthesisTest, ARebuildsFailedCheckPreventsItsVerdict) {
  const ClaimInput c = claim("c", 1, 0, 1);
  RecordedVerdict rebuild = record(c, "rebuild", 0, "CONFIRMED");
  rebuild.record.checks = {{"a", true, ""}, {"b", false, "no"}};
  EXPECT_EQ(only(c, {rebuild}).status, claims::ClaimState::kContested);
  rebuild.record.checks = {{"a", true, ""}, {"b", true, ""}};
  EXPECT_EQ(only(c, {rebuild}).status, claims::ClaimState::kConfirmed);
}

TEST_F(SynthesisTest, VerdictsOfAnOlderVersionDoNotCountAndMakeItStale) {
  ClaimInput c = claim("c", 1, 0, 1);
  const RecordedVerdict old = record(c, "rebuild", 0, "CONFIRMED");  // version 1
  c.version = 2;
  c.claim.hash = "hash-of-c-v2";
  const ClaimStatus s = only(c, {old});
  EXPECT_EQ(s.status, claims::ClaimState::kIncomplete);
  EXPECT_EQ(s.version, 2);
  EXPECT_EQ(s.stale_reasons,
            (std::vector<std::string>{
                "rebuilds[0] (rebuild-0) has no verdict for version 2",
                "verdicts were computed under version 1; the claim is now at version 2"}));
}

TEST_F(SynthesisTest, VerdictsOfAnotherClaimAreIgnored) {
  const ClaimInput a = claim("a", 1, 0, 1);
  const ClaimInput b = claim("b", 1, 0, 1);
  const auto statuses = synthesize({a, b}, {record(a, "rebuild", 0, "CONFIRMED")});
  EXPECT_EQ(statuses[0].status, claims::ClaimState::kConfirmed);
  EXPECT_EQ(statuses[1].status, claims::ClaimState::kIncomplete);
}

TEST_F(SynthesisTest, ClaimFileThatDiffersOnDiskIsStale) {
  ClaimInput c = claim("c", 1, 0, 1);
  c.disk_hash = "another-hash";
  const ClaimStatus s = only(c, {record(c, "rebuild", 0, "CONFIRMED")});
  EXPECT_EQ(s.status, claims::ClaimState::kConfirmed);
  EXPECT_EQ(s.stale_reasons,
            std::vector<std::string>{"claim file /claims/c.json differs from registered version 1 "
                                     "(run `proofline amend /claims/c.json --reason TEXT`)"});
  c.disk_hash = c.claim.hash;
  EXPECT_FALSE(only(c, {record(c, "rebuild", 0, "CONFIRMED")}).stale);
}

TEST_F(SynthesisTest, ChangedAgentOrModelHashMakesItStale) {
  ClaimInput c = claim("c", 1, 0, 1);
  RecordedVerdict v = record(c, "rebuild", 0, "CONFIRMED");
  v.record.inputs_key = "key-1";
  v.record.provenance.agent_sha256 = "aaaaaaaaaaaaaaaa";
  v.record.provenance.model_sha256 = "mmmmmmmmmmmmmmmm";
  claims::Job job;
  job.role = claims::Role::kRebuild;
  job.roster_index = 0;
  job.agent_sha256 = "aaaaaaaaaaaaaaaa";
  job.model_sha256 = "mmmmmmmmmmmmmmmm";
  job.inputs_key = "key-1";
  c.planned = {job};
  EXPECT_FALSE(only(c, {v}).stale);

  c.planned[0].agent_sha256 = "bbbbbbbbbbbbbbbb";
  c.planned[0].inputs_key = "key-2";
  EXPECT_EQ(only(c, {v}).stale_reasons,
            std::vector<std::string>{"rebuilds[0] (rebuild-0) agent binary changed since its "
                                     "verdict (sha256 aaaaaaaaaaaa -> bbbbbbbbbbbb)"});

  c.planned[0].agent_sha256 = "aaaaaaaaaaaaaaaa";
  c.planned[0].model_sha256 = "nnnnnnnnnnnnnnnn";
  EXPECT_EQ(only(c, {v}).stale_reasons,
            std::vector<std::string>{"rebuilds[0] (rebuild-0) model changed since its verdict "
                                     "(sha256 mmmmmmmmmmmm -> nnnnnnnnnnnn)"});
}

// A planned rebuild job whose agent resolved to `path` with `sha256` (a built agent
// by name when `by_name`), or that could not be resolved when `path` is empty.
claims::Job planned_agent(const std::string& path, const std::string& sha256, bool by_name) {
  claims::Job job;
  job.role = claims::Role::kRebuild;
  job.roster_index = 0;
  job.agent.agent = by_name ? "rebuild-0" : "./rebuild-0";
  if (!by_name) job.agent.path = path;
  job.executable = path;
  job.agent_sha256 = path.empty() ? "" : sha256;
  if (path.empty()) job.problem = "expected an executable file, found no such file";
  return job;
}

claims::AgentIdentity recorded_agent(const std::string& path, const std::string& sha256,
                                     bool by_name) {
  return *claims::identity_of(planned_agent(path, sha256, by_name));
}

TEST_F(SynthesisTest, AnAgentMatchingItsRecordedIdentityIsFresh) {
  ClaimInput c = claim("c", 1, 0, 1);
  c.check_agents = true;
  c.planned = {planned_agent("/nonexistent/a.sh", std::string(64, 'a'), false)};
  c.registered_agents = std::vector<claims::AgentIdentity>{
      recorded_agent("/nonexistent/a.sh", std::string(64, 'a'), false)};
  RecordedVerdict v = record(c, "rebuild", 0, "CONFIRMED");
  v.record.provenance.agent_sha256 = std::string(64, 'a');
  const ClaimStatus s = only(c, {v});
  EXPECT_FALSE(s.stale_agent);
  EXPECT_FALSE(s.stale) << s.stale_reasons.front();
  ASSERT_EQ(s.agents.size(), 1u);
  EXPECT_EQ(s.agents[0].state, claims::AgentState::kFresh);
}

TEST_F(SynthesisTest, MovedChangedAndMissingAgentsAreStaleWithBothIdentities) {
  ClaimInput c = claim("c", 1, 0, 1);
  c.check_agents = true;
  c.registered_agents = std::vector<claims::AgentIdentity>{
      recorded_agent("/nonexistent/a.sh", std::string(64, 'a'), false)};
  const RecordedVerdict v = record(c, "rebuild", 0, "CONFIRMED");
  const std::string remedy = "; run `proofline amend /claims/c.json --reason TEXT` to re-record it";

  c.planned = {planned_agent("/nonexistent/b.sh", std::string(64, 'a'), false)};
  ClaimStatus s = only(c, {v});
  EXPECT_TRUE(s.stale_agent);
  EXPECT_EQ(s.status, claims::ClaimState::kConfirmed);  // the verdicts still stand
  EXPECT_EQ(s.stale_reasons.back(),
            "rebuilds[0] (./rebuild-0) agent STALE (moved since registration): registered "
            "/nonexistent/a.sh sha256 aaaaaaaaaaaa, found /nonexistent/b.sh sha256 aaaaaaaaaaaa" +
                remedy);

  c.planned = {planned_agent("/nonexistent/a.sh", std::string(64, 'b'), false)};
  s = only(c, {v});
  EXPECT_EQ(s.agents[0].state, claims::AgentState::kChanged);
  EXPECT_EQ(s.stale_reasons.back(),
            "rebuilds[0] (./rebuild-0) agent STALE (changed since registration): registered "
            "/nonexistent/a.sh sha256 aaaaaaaaaaaa, found /nonexistent/a.sh sha256 bbbbbbbbbbbb" +
                remedy);

  c.planned = {planned_agent("", "", false)};
  s = only(c, {v});
  EXPECT_EQ(s.agents[0].state, claims::AgentState::kMissing);
  EXPECT_TRUE(s.stale_agent);
  EXPECT_EQ(s.stale_reasons.back(),
            "rebuilds[0] (./rebuild-0) agent STALE (missing since registration): registered "
            "/nonexistent/a.sh sha256 aaaaaaaaaaaa, found nothing (expected an executable file, "
            "found no such file)" +
                remedy);
}

TEST_F(SynthesisTest, ABuiltAgentFoundElsewhereWithTheSameBytesIsFresh) {
  ClaimInput c = claim("c", 1, 0, 1);
  c.check_agents = true;
  c.registered_agents = std::vector<claims::AgentIdentity>{
      recorded_agent("/checkout-1/build/bin/rebuild-0", std::string(64, 'a'), true)};
  c.planned = {planned_agent("/checkout-2/build/bin/rebuild-0", std::string(64, 'a'), true)};
  EXPECT_EQ(only(c, {}).agents[0].state, claims::AgentState::kFresh);
  c.planned = {planned_agent("/checkout-2/build/bin/rebuild-0", std::string(64, 'c'), true)};
  const ClaimStatus s = only(c, {});
  EXPECT_EQ(s.agents[0].state, claims::AgentState::kChanged);
  EXPECT_TRUE(s.stale_agent);
}

TEST_F(SynthesisTest, AVersionRecordedWithoutIdentitiesIsStaleButNoStaleAgent) {
  ClaimInput c = claim("c", 1, 0, 1);
  c.check_agents = true;
  c.planned = {planned_agent("/nonexistent/a.sh", std::string(64, 'a'), false)};
  RecordedVerdict v = record(c, "rebuild", 0, "CONFIRMED");
  v.record.provenance.agent_sha256 = std::string(64, 'a');
  const ClaimStatus s = only(c, {v});
  EXPECT_TRUE(s.stale);
  EXPECT_FALSE(s.stale_agent);
  EXPECT_EQ(s.agents[0].state, claims::AgentState::kNotRecorded);
  EXPECT_EQ(s.stale_reasons,
            std::vector<std::string>{
                "rebuilds[0] (./rebuild-0) agent identity not recorded at registration, found "
                "/nonexistent/a.sh sha256 aaaaaaaaaaaa; run `proofline amend /claims/c.json "
                "--reason TEXT` to re-record it"});
  EXPECT_EQ(status_json(s)["agents"][0]["registered"], nullptr);
}

TEST_F(SynthesisTest, AncestorsMustHoldToo) {
  const ClaimInput base = claim("base", 1, 0, 1);
  const ClaimInput middle = claim("middle", 1, 0, 1, {"base"});
  const ClaimInput top = claim("top", 1, 0, 1, {"middle"});
  const auto statuses = synthesize({base, middle, top}, {record(base, "rebuild", 0, "BROKEN"),
                                                         record(middle, "rebuild", 0, "CONFIRMED"),
                                                         record(top, "rebuild", 0, "CONFIRMED")});
  EXPECT_TRUE(statuses[0].ancestors_hold);  // no ancestors
  EXPECT_FALSE(statuses[1].ancestors_hold);
  EXPECT_EQ(statuses[1].failing_ancestors, std::vector<std::string>{"base"});
  EXPECT_FALSE(statuses[2].ancestors_hold);  // its parent holds, its grandparent does not
  EXPECT_EQ(statuses[2].failing_ancestors, std::vector<std::string>{"middle"});
  EXPECT_TRUE(statuses[2].holds);
}

TEST_F(SynthesisTest, HoldingAncestorsHold) {
  const ClaimInput base = claim("base", 1, 0, 1);
  const ClaimInput top = claim("top", 1, 0, 1, {"base"});
  const auto statuses = synthesize({base, top}, {record(base, "rebuild", 0, "CONFIRMED"),
                                                 record(top, "rebuild", 0, "CONFIRMED")});
  EXPECT_TRUE(statuses[1].ancestors_hold);
  EXPECT_TRUE(statuses[1].failing_ancestors.empty());
}

TEST_F(SynthesisTest, UnknownAncestorIsReported) {
  const ClaimInput top = claim("top", 1, 0, 1, {"never-registered"});
  const ClaimStatus s = only(top, {record(top, "rebuild", 0, "CONFIRMED")});
  EXPECT_FALSE(s.ancestors_hold);
  EXPECT_EQ(s.unknown_ancestors, std::vector<std::string>{"never-registered"});
}

TEST_F(SynthesisTest, ACycleOfDependenciesDoesNotHold) {
  const ClaimInput a = claim("a", 1, 0, 1, {"b"});
  const ClaimInput b = claim("b", 1, 0, 1, {"a"});
  const auto statuses = synthesize(
      {a, b}, {record(a, "rebuild", 0, "CONFIRMED"), record(b, "rebuild", 0, "CONFIRMED")});
  EXPECT_FALSE(statuses[0].ancestors_hold);
  EXPECT_FALSE(statuses[1].ancestors_hold);
}

TEST_F(SynthesisTest, StatusJsonHasTheDocumentedShape) {
  const ClaimInput c = claim("c", 2, 1, 1);
  const json j = status_json(
      only(c, {record(c, "rebuild", 0, "CONFIRMED"), record(c, "rebuild", 1, "CONFIRMED"),
               record(c, "skeptic", 0, "CONFIRMED")}));
  EXPECT_EQ(j["id"], "c");
  EXPECT_EQ(j["status"], "CONFIRMED");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["rebuilds"], json({{"verdict", "CONFIRMED"}, {"agree", 2}, {"total", 2}}));
  EXPECT_EQ(j["skeptics"], json({{"refuted", 0}, {"total", 1}}));
  EXPECT_EQ(j["stale"], false);
  EXPECT_EQ(j["stale_reasons"], json::array());
}

// The mechanism is shown beside the verdict and never changes it (issue 22 §1): the
// journal's com-cancellation is BROKEN, and so is its stated mechanism.
TEST_F(SynthesisTest, TheStatedMechanismIsShownAndNeverChangesTheVerdict) {
  ClaimInput c = claim("com-cancellation", 1, 0, 1);
  c.claim.explained_by = {"jvbar-ceiling", "never-registered"};
  const ClaimInput m = claim("jvbar-ceiling", 1, 0, 1);
  const std::vector<ClaimStatus> statuses =
      synthesize({c, m}, {record(c, "rebuild", 0, "BROKEN"), record(m, "rebuild", 0, "BROKEN")});
  EXPECT_EQ(statuses[0].status, claims::ClaimState::kBroken);
  ASSERT_EQ(statuses[0].mechanism.size(), 2u);
  EXPECT_EQ(statuses[0].mechanism[0].id, "jvbar-ceiling");
  EXPECT_EQ(statuses[0].mechanism[0].status, claims::ClaimState::kBroken);
  EXPECT_FALSE(statuses[0].mechanism[1].status.has_value());
  EXPECT_EQ(statuses[0].mechanism_text(),
            "stated mechanism: BROKEN (jvbar-ceiling), NOT REGISTERED (never-registered)");
  const json out = status_json(statuses[0]);
  EXPECT_EQ(out["status"], "BROKEN");
  EXPECT_EQ(out["mechanism"][0], json({{"id", "jvbar-ceiling"}, {"status", "BROKEN"}}));
  EXPECT_TRUE(out["mechanism"][1]["status"].is_null());
  // Without explained_by: nothing shown.
  EXPECT_TRUE(statuses[1].mechanism.empty());
  EXPECT_EQ(statuses[1].mechanism_text(), "");

  // A CONFIRMED verdict stays CONFIRMED when its mechanism is BROKEN.
  const std::vector<ClaimStatus> again =
      synthesize({c, m}, {record(c, "rebuild", 0, "CONFIRMED"), record(m, "rebuild", 0, "BROKEN")});
  EXPECT_EQ(again[0].status, claims::ClaimState::kConfirmed);
  EXPECT_EQ(again[0].mechanism_text().rfind("stated mechanism: BROKEN (jvbar-ceiling)", 0), 0u);
}

TEST_F(SynthesisTest, PriorKnowledgeSeparatesConfirmatoryFromExploratory) {
  ClaimInput c = claim("c", 1, 0, 1);
  c.rule_frozen = {1, 5, "2026-12-01T00:00:00Z"};
  // Undeclared.
  EXPECT_EQ(only(c, {record(c, "rebuild", 0, "BROKEN")}).prior.design, Design::kUndeclared);
  // Declared unseen, and the ledger shows no verdict before entry 5: confirmatory.
  c.claim.prior_knowledge = claims::PriorKnowledge{false, ""};
  RecordedVerdict first = record(c, "rebuild", 0, "BROKEN");  // entry 11 or later
  first.time = "2026-12-02T00:00:00Z";
  const ClaimStatus confirmatory = only(c, {first});
  EXPECT_EQ(confirmatory.prior.design, Design::kConfirmatory);
  EXPECT_EQ(confirmatory.prior.first_verdict_seq, first.seq);
  EXPECT_EQ(confirmatory.prior.first_verdict_time, "2026-12-02T00:00:00Z");
  EXPECT_FALSE(confirmatory.prior.verdict_before_rule_seq.has_value());
  const json out = status_json(confirmatory)["prior_knowledge"];
  EXPECT_EQ(out["design"], "confirmatory");
  EXPECT_EQ(out["declared"], json({{"results_seen", false}, {"what", ""}}));
  EXPECT_EQ(out["ledger"]["rule_frozen_entry"], 5);
  EXPECT_EQ(out["ledger"]["first_verdict_entry"], first.seq);
  // A verdict recorded before the rule was frozen overrules the declaration.
  RecordedVerdict early = record(c, "rebuild", 0, "CONFIRMED");
  early.seq = 3;
  early.record.claim_version = 0;
  const ClaimStatus overruled = only(c, {early, first});
  EXPECT_EQ(overruled.prior.design, Design::kExploratory);
  EXPECT_EQ(overruled.prior.verdict_before_rule_seq, std::optional<std::uint64_t>(3));
  // Declared seen: exploratory.
  c.claim.prior_knowledge = claims::PriorKnowledge{true, "the README table"};
  EXPECT_EQ(only(c, {first}).prior.design, Design::kExploratory);
}

TEST_F(SynthesisTest, AVerdictDecidedWithinResolutionIsNotDecisive) {
  const ClaimInput c = claim("c", 2, 0, 1);
  RecordedVerdict close = record(c, "rebuild", 0, "INCONCLUSIVE");
  close.record.reason = "decided within resolution: the rule gives CONFIRMED (...)";
  close.record.within_resolution = {{"decision", "CONFIRMED"}};
  RecordedVerdict also = record(c, "rebuild", 1, "INCONCLUSIVE");
  also.record.within_resolution = {{"decision", "CONFIRMED"}};
  const ClaimStatus s = only(c, {close, also});
  EXPECT_EQ(s.status, claims::ClaimState::kInconclusive);
  EXPECT_EQ(s.within_resolution, (std::vector<std::string>{"rebuilds[0]", "rebuilds[1]"}));
  EXPECT_EQ(status_json(s)["within_resolution"], json({"rebuilds[0]", "rebuilds[1]"}));
  bool named = false;
  for (const std::string& reason : s.reasons) {
    named =
        named || reason.rfind("rebuilds[0] (rebuild-0) is not decisive: decided within", 0) == 0;
  }
  EXPECT_TRUE(named);
}

}  // namespace
}  // namespace proofline::report
