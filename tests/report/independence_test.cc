// What each pair of a claim's rebuilds shares (docs/design.md §5 "Independence"),
// on hand-built verdict records whose sharing is known by construction.
#include "src/report/independence.h"

#include <gtest/gtest.h>

namespace proofline::report {
namespace {

using nlohmann::json;

JobStatus rebuild(int index, const std::string& agent_sha, const json& path,
                  const std::string& model_sha = "model") {
  JobStatus job;
  job.role = claims::Role::kRebuild;
  job.roster_index = index;
  job.agent = "agent-" + std::to_string(index);
  RecordedVerdict verdict;
  verdict.record.provenance.agent_sha256 = agent_sha;
  verdict.record.provenance.model_sha256 = model_sha;
  verdict.record.provenance.computing_path = path;
  job.verdict = verdict;
  return job;
}

const Aspect& aspect(const RebuildPair& pair, const std::string& name) {
  for (const Aspect& a : pair.aspects) {
    if (a.name == name) return a;
  }
  throw std::out_of_range(name);
}

const json kGrid = {{"engine", "src/ffsm"},
                    {"sampling", "alpha grid of 13"},
                    {"aggregation", "max"},
                    {"sources", {"src/ffsm/studies.cc", "src/ffsm/ik.cc"}}};

TEST(Independence, TwoLabelsOfOneComputationAreWarnedAbout) {
  // Two builds (different bytes) declaring the same path on the same model.
  const Independence same =
      independence_of({rebuild(0, "sha-a", kGrid), rebuild(1, "sha-b", kGrid)});
  ASSERT_EQ(same.pairs.size(), 1u);
  EXPECT_TRUE(same.pairs[0].label_only);
  EXPECT_EQ(aspect(same.pairs[0], "executable").sharing, Sharing::kDifferent);
  EXPECT_EQ(aspect(same.pairs[0], "engine").sharing, Sharing::kShared);
  EXPECT_EQ(aspect(same.pairs[0], "sources").detail, "the same 2 files");
  EXPECT_EQ(aspect(same.pairs[0], "mass_law").sharing, Sharing::kUndeclared);
  ASSERT_EQ(same.warnings.size(), 1u);
  EXPECT_EQ(same.warnings[0],
            "rebuilds[0] (agent-0) and rebuilds[1] (agent-1) share everything but a label (the "
            "same declared computing path on the same model): they count as two rebuilds but "
            "are one measurement");
  const json out = independence_json(same);
  EXPECT_EQ(out["warning"], true);
  EXPECT_EQ(out["pairs"][0]["label_only"], true);

  // Undeclared, the same executable on the same model: one measurement too.
  const Independence undeclared =
      independence_of({rebuild(0, "sha-a", nullptr), rebuild(1, "sha-a", nullptr)});
  EXPECT_TRUE(undeclared.pairs[0].label_only);
  EXPECT_EQ(aspect(undeclared.pairs[0], "executable").sharing, Sharing::kShared);
  EXPECT_EQ(aspect(undeclared.pairs[0], "params").sharing, Sharing::kShared);

  // One executable run with different params (ffsm-study's engine) may take two
  // paths: not a label-only pair, and the differing key is named.
  JobStatus ffsm = rebuild(0, "sha-a", nullptr), mujoco = rebuild(1, "sha-a", nullptr);
  ffsm.verdict->record.params = {{"engine", "ffsm"}, {"study", "elbow"}};
  mujoco.verdict->record.params = {{"engine", "mujoco"}, {"study", "elbow"}};
  const Independence engines = independence_of({ffsm, mujoco});
  EXPECT_FALSE(engines.pairs[0].label_only);
  EXPECT_TRUE(engines.warnings.empty());
  EXPECT_EQ(aspect(engines.pairs[0], "params").sharing, Sharing::kDifferent);
  EXPECT_EQ(aspect(engines.pairs[0], "params").detail, "engine \"ffsm\" / \"mujoco\"");
}

TEST(Independence, ADifferentEngineOrModelIsIndependentAndSharedFilesAreListed) {
  json mujoco = kGrid;
  mujoco["engine"] = "mujoco";
  mujoco["sources"] = {"src/ffsm/studies.cc", "agents/common/mujoco_path.cc"};
  mujoco["other"] = {{"ik", "analytic"}};
  const Independence pair =
      independence_of({rebuild(0, "sha-a", kGrid), rebuild(1, "sha-a", mujoco)});
  EXPECT_FALSE(pair.pairs[0].label_only);
  EXPECT_TRUE(pair.warnings.empty());
  EXPECT_EQ(aspect(pair.pairs[0], "engine").sharing, Sharing::kDifferent);
  EXPECT_EQ(aspect(pair.pairs[0], "engine").detail, "src/ffsm / mujoco");
  EXPECT_EQ(aspect(pair.pairs[0], "sampling").sharing, Sharing::kShared);
  EXPECT_EQ(aspect(pair.pairs[0], "sources").sharing, Sharing::kDifferent);
  EXPECT_EQ(aspect(pair.pairs[0], "sources").detail, "1 of 3 shared: src/ffsm/studies.cc");
  EXPECT_EQ(aspect(pair.pairs[0], "other.ik").sharing, Sharing::kUndeclared);

  // The same declared path on another model measures another robot.
  EXPECT_FALSE(independence_of({rebuild(0, "a", kGrid), rebuild(1, "b", kGrid, "other-model")})
                   .pairs[0]
                   .label_only);
  // One declares, the other does not: nothing can be said, no warning.
  EXPECT_FALSE(
      independence_of({rebuild(0, "a", kGrid), rebuild(1, "a", nullptr)}).pairs[0].label_only);
}

TEST(Independence, EveryPairOfRebuildsIsComparedAndSkepticsAreNot) {
  std::vector<JobStatus> jobs = {rebuild(0, "a", nullptr), rebuild(1, "b", nullptr),
                                 rebuild(2, "c", nullptr)};
  JobStatus skeptic = rebuild(0, "a", nullptr);
  skeptic.role = claims::Role::kSkeptic;
  jobs.push_back(skeptic);
  JobStatus unjudged;
  unjudged.roster_index = 3;
  jobs.push_back(unjudged);
  const Independence independence = independence_of(jobs);
  ASSERT_EQ(independence.pairs.size(), 3u);  // 3 choose 2
  EXPECT_EQ(independence.pairs[2].first, "rebuilds[1] (agent-1)");
  EXPECT_EQ(independence.pairs[2].second, "rebuilds[2] (agent-2)");
}

}  // namespace
}  // namespace proofline::report
