// Job planning: roster order, params, models, seeds, inputs keys and the job document.
#include "src/claims/plan.h"

#include <gtest/gtest.h>

#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/sha256.h"
#include "tests/claims/temp_directory.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

class PlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    agent_ = directory_.write("agents/my-agent.sh", "#!/bin/sh\necho agent\n", true);
    built_ = directory_.write("bin/skeptic-y", "#!/bin/sh\necho skeptic\n", true);
    model_ = directory_.write("default.xml", "<mujoco/>");
    own_model_ = directory_.write("models/own.xml", "<mujoco model=\"own\"/>");
    document_ = json::parse(R"({
      "id": "c", "title": "T", "statement": "S",
      "study": {"alpha": [1, 2], "mass_law": "fixed"},
      "metrics": {"y": "series"},
      "rule": {"confirmed": "last(y) > 1", "broken": "last(y) <= 1"},
      "rebuilds": [{"agent": "./agents/my-agent.sh", "params": {"mass_law": "cubic"}},
                   {"agent": "./agents/my-agent.sh", "params": {"model": "models/own.xml"}}],
      "skeptics": [{"agent": "skeptic-y"}],
      "quorum": 1})");
    options_.default_model_path = model_;
    options_.agent_directories = {directory_.file("bin")};
    options_.use_default_agent_directories = false;
  }

  Claim claim() const {
    Claim c = claim_from_document(document_, directory_.file("c.json"), directory_.path());
    return c;
  }

  testing::TempDirectory directory_;
  std::string agent_, built_, model_, own_model_;
  json document_;
  PlanOptions options_;
};

TEST_F(PlanTest, RebuildsComeBeforeSkepticsInRosterOrder) {
  const auto jobs = plan_jobs(claim(), 3, options_);
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].role, Role::kRebuild);
  EXPECT_EQ(jobs[0].roster_index, 0);
  EXPECT_EQ(jobs[1].role, Role::kRebuild);
  EXPECT_EQ(jobs[1].roster_index, 1);
  EXPECT_EQ(jobs[2].role, Role::kSkeptic);
  EXPECT_EQ(jobs[2].roster_index, 0);
  for (const Job& job : jobs) {
    EXPECT_EQ(job.claim_version, 3);
    EXPECT_EQ(job.claim_id, "c");
    EXPECT_EQ(job.claim_hash, claim().hash);
  }
  EXPECT_EQ(jobs[2].roster_label(), "skeptics[0]");
}

TEST_F(PlanTest, AgentParamsOverrideTheStudyKeyByKey) {
  const auto jobs = plan_jobs(claim(), 1, options_);
  EXPECT_EQ(jobs[0].params, json({{"alpha", {1, 2}}, {"mass_law", "cubic"}}));
  EXPECT_EQ(jobs[2].params, json({{"alpha", {1, 2}}, {"mass_law", "fixed"}}));
}

TEST_F(PlanTest, AgentsResolveToExecutablesWithTheirHashes) {
  const auto jobs = plan_jobs(claim(), 1, options_);
  EXPECT_EQ(jobs[0].executable, agent_);
  EXPECT_EQ(jobs[0].agent_sha256, sha256_hex("#!/bin/sh\necho agent\n"));
  EXPECT_EQ(jobs[2].executable, built_);
  EXPECT_EQ(jobs[2].agent_sha256, sha256_hex("#!/bin/sh\necho skeptic\n"));
}

TEST_F(PlanTest, ModelParamIsResolvedAgainstTheClaimFile) {
  const auto jobs = plan_jobs(claim(), 1, options_);
  EXPECT_EQ(jobs[1].model_path, own_model_);
  EXPECT_EQ(jobs[1].model_sha256, sha256_hex("<mujoco model=\"own\"/>"));
}

TEST_F(PlanTest, WithoutAModelParamTheDefaultModelIsUsed) {
  const auto jobs = plan_jobs(claim(), 1, options_);
  EXPECT_EQ(jobs[0].model_path, model_);
  EXPECT_EQ(jobs[0].model_sha256, sha256_hex("<mujoco/>"));
}

TEST_F(PlanTest, InputsKeyIsTheHashOfTheCanonicalInputs) {
  const auto jobs = plan_jobs(claim(), 1, options_);
  const Job& job = jobs[0];
  // The definition, spelt out independently of the planner.
  const std::string expected = sha256_hex(
      "{\"agent_sha256\":\"" + sha256_hex("#!/bin/sh\necho agent\n") + "\",\"claim_hash\":\"" +
      claim().hash + "\",\"model_sha256\":\"" + sha256_hex("<mujoco/>") +
      "\",\"params\":{\"alpha\":[1,2],\"mass_law\":\"cubic\"},\"role\":\"rebuild\","
      "\"roster_index\":0}");
  EXPECT_EQ(job.inputs_key, expected);
}

TEST_F(PlanTest, InputsKeyWithDeclaredInputsIsTheHashOfTheCanonicalObject) {
  directory_.write("data/a.txt", "a");
  directory_.write("data/b.txt", "b");
  json document = document_;
  document["inputs"] = {"data/*.txt"};
  // A string that canonical JSON escapes, in the params both keys hash.
  document["study"]["note"] = "tab\there \"quoted\" é";
  const Claim with_inputs =
      claim_from_document(document, directory_.file("c.json"), directory_.path());
  for (const Job& job : plan_jobs(with_inputs, 1, options_)) {
    ASSERT_FALSE(job.extra_inputs.is_null());
    // The definition, as a document given to canonical_json.
    const json inputs = {{"agent_sha256", job.agent_sha256},
                         {"claim_hash", job.claim_hash},
                         {"extra_inputs", job.extra_inputs},
                         {"model_sha256", job.model_sha256},
                         {"params", job.params},
                         {"role", to_string(job.role)},
                         {"roster_index", job.roster_index}};
    EXPECT_EQ(job.inputs_key, sha256_hex(canonical_json(inputs)));
    const Sha256Digest digest = sha256(canonical_json(json{{"claim_hash", job.claim_hash},
                                                           {"params", job.params},
                                                           {"role", to_string(job.role)},
                                                           {"roster_index", job.roster_index}}));
    EXPECT_EQ(job.seed, (std::uint32_t{digest[0]} << 24) | (std::uint32_t{digest[1]} << 16) |
                            (std::uint32_t{digest[2]} << 8) | digest[3]);
  }
}

TEST_F(PlanTest, InputsKeyChangesWhenTheAgentBinaryChanges) {
  const std::string before = plan_jobs(claim(), 1, options_)[0].inputs_key;
  directory_.write("agents/my-agent.sh", "#!/bin/sh\necho agent v2\n", true);
  EXPECT_NE(plan_jobs(claim(), 1, options_)[0].inputs_key, before);
}

TEST_F(PlanTest, SeedIsDeterministicAndIgnoresTheBinary) {
  const auto first = plan_jobs(claim(), 1, options_);
  directory_.write("agents/my-agent.sh", "#!/bin/sh\necho agent v2\n", true);
  const auto second = plan_jobs(claim(), 1, options_);
  EXPECT_EQ(first[0].seed, second[0].seed);
  EXPECT_NE(first[0].seed, first[1].seed);  // different roster index and params
  const Sha256Digest digest =
      sha256("{\"claim_hash\":\"" + claim().hash +
             "\",\"params\":{\"alpha\":[1,2],\"mass_law\":\"cubic\"},\"role\":\"rebuild\","
             "\"roster_index\":0}");
  const std::uint32_t expected = (std::uint32_t{digest[0]} << 24) |
                                 (std::uint32_t{digest[1]} << 16) |
                                 (std::uint32_t{digest[2]} << 8) | digest[3];
  EXPECT_EQ(first[0].seed, expected);
}

TEST_F(PlanTest, MissingModelNamesTheJsonPath) {
  document_["rebuilds"][1]["params"]["model"] = "models/none.xml";
  try {
    plan_jobs(claim(), 1, options_);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              directory_.file("c.json") +
                  ": $.rebuilds[1].params.model: expected a model file at " +
                  directory_.file("models/none.xml") + ", found none");
  }
}

TEST_F(PlanTest, ModelParamMustBeAString) {
  document_["study"]["model"] = 3;
  try {
    plan_jobs(claim(), 1, options_);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(
        std::string(error.what()),
        directory_.file("c.json") +
            ": $.study.model: expected a model file path (a non-empty string), found an integer");
  }
}

TEST_F(PlanTest, MissingAgentThrowsUnlessTolerated) {
  document_["skeptics"][0]["agent"] = "skeptic-missing";
  EXPECT_THROW(plan_jobs(claim(), 1, options_), InputError);
  options_.tolerate_missing = true;
  const auto jobs = plan_jobs(claim(), 1, options_);
  EXPECT_TRUE(jobs[2].agent_sha256.empty());
  EXPECT_NE(jobs[2].problem.find("$.skeptics[0].agent"), std::string::npos);
  EXPECT_TRUE(jobs[0].problem.empty());
}

TEST_F(PlanTest, GivenDefaultModelHashIsUsedWithoutReadingAFile) {
  options_.default_model_path = "";
  options_.default_model_sha256 = std::string(64, 'a');
  EXPECT_EQ(plan_jobs(claim(), 1, options_)[0].model_sha256, std::string(64, 'a'));
}

TEST_F(PlanTest, JobDocumentCarriesTheProtocolFields) {
  const Job job = plan_jobs(claim(), 2, options_)[2];
  const json document = job_document(job);
  EXPECT_EQ(document["protocol"], 1);
  EXPECT_EQ(document["job_id"], job.inputs_key);
  EXPECT_EQ(document["claim_id"], "c");
  EXPECT_EQ(document["claim_hash"], claim().hash);
  EXPECT_EQ(document["claim_version"], 2);
  EXPECT_EQ(document["role"], "skeptic");
  EXPECT_EQ(document["roster_index"], 0);
  EXPECT_EQ(document["params"], job.params);
  EXPECT_EQ(document["model_path"], model_);
  EXPECT_EQ(document["model_sha256"], sha256_hex("<mujoco/>"));
  EXPECT_EQ(document["seed"], job.seed);
  EXPECT_EQ(document.size(), 11u);
}

}  // namespace
}  // namespace proofline::claims
