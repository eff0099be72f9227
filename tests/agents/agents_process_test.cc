// Each agent as a real process: on every job planned from the shipped claims it
// prints a protocol-v1 document that Proofline's own validator accepts, its α = 1
// check passes on the default model, and a bad job is an error with one line.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "src/orchestrator/protocol.h"
#include "tests/agents/agent_runner.h"
#include "tests/support/build_paths.h"

namespace proofline::agents::testing {
namespace {

struct PlannedRun {
  std::string agent;
  claims::Job job;
  AgentRun run;
};

// Plans the claim with the real planner (job_document) and runs every job once.
const std::vector<PlannedRun>& runs_of(const std::string& claim_id) {
  static std::map<std::string, std::vector<PlannedRun>> cache;
  auto it = cache.find(claim_id);
  if (it != cache.end()) return it->second;
  const claims::Claim claim = claims::load_claim_file(
      std::string(proofline::test_paths::source_dir()) + "/claims/" + claim_id + ".json");
  claims::PlanOptions options;
  options.default_model_path = default_model_path();
  options.agent_directories = {proofline::test_paths::bin_dir()};
  options.use_default_agent_directories = false;
  std::vector<PlannedRun> runs;
  for (const claims::Job& job : claims::plan_jobs(claim, 1, options)) {
    runs.push_back(
        {job.agent.agent, job, run_agent_on(job.agent.agent, claims::job_document(job))});
  }
  return cache[claim_id] = runs;
}

claims::Claim shipped_claim(const std::string& claim_id) {
  return claims::load_claim_file(std::string(proofline::test_paths::source_dir()) + "/claims/" +
                                 claim_id + ".json");
}

class ShippedClaim : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedClaim, EveryJobExitsZeroWithADocumentTheValidatorAccepts) {
  const claims::Claim claim = shipped_claim(GetParam());
  // One run per roster entry: a loop over no runs would assert nothing.
  ASSERT_EQ(runs_of(GetParam()).size(), claim.rebuilds.size() + claim.skeptics.size());
  for (const PlannedRun& planned : runs_of(GetParam())) {
    SCOPED_TRACE(planned.agent + " " + planned.job.roster_label() + "\n" + planned.run.err);
    EXPECT_EQ(planned.run.exit_status, 0);
    EXPECT_NO_THROW(orchestrator::parse_result_document(planned.run.out, claim.metrics));
  }
}

TEST_P(ShippedClaim, EveryJobReportsItsOwnAgentNameAndProtocolOne) {
  for (const PlannedRun& planned : runs_of(GetParam())) {
    SCOPED_TRACE(planned.agent);
    ASSERT_TRUE(planned.run.document.is_object());
    EXPECT_EQ(planned.run.document.at("protocol"), 1);
    EXPECT_EQ(planned.run.document.at("agent").at("name"), planned.agent);
  }
}

TEST_P(ShippedClaim, EveryCheckPassesOnTheDefaultModel) {
  ASSERT_FALSE(runs_of(GetParam()).empty());
  for (const PlannedRun& planned : runs_of(GetParam())) {
    SCOPED_TRACE(planned.agent);
    ASSERT_TRUE(planned.run.document.is_object());
    // Every built agent checks its model against the live one at α = 1: a document
    // with no checks (or no "checks" key) must fail here, not pass vacuously.
    ASSERT_TRUE(planned.run.document.contains("checks"));
    const nlohmann::json& checks = planned.run.document.at("checks");
    ASSERT_TRUE(checks.is_array());
    EXPECT_GE(checks.size(), 1u);
    std::size_t passed = 0;
    for (const nlohmann::json& check : checks) {
      EXPECT_TRUE(check.at("passed").get<bool>()) << check.dump();
      passed += check.at("passed").get<bool>() ? 1 : 0;
    }
    EXPECT_EQ(passed, checks.size());
  }
}

TEST_P(ShippedClaim, EveryRebuildReportsEveryDeclaredMetricItMeasures) {
  const claims::Claim claim = shipped_claim(GetParam());
  std::size_t rebuilds = 0;
  for (const PlannedRun& planned : runs_of(GetParam())) {
    if (planned.job.role != claims::Role::kRebuild) continue;
    ++rebuilds;
    SCOPED_TRACE(planned.agent);
    ASSERT_TRUE(planned.run.document.is_object());
    const nlohmann::json& metrics = planned.run.document.at("metrics");
    for (const auto& [name, kind] : claim.metrics) {
      // The skeptic-mechanism metrics of com-cancellation are not a rebuild's.
      if (name == "com_rotation_rows" || name == "jv_bar_ratio" || name == "haircut") continue;
      EXPECT_TRUE(metrics.contains(name)) << name;
    }
  }
  EXPECT_EQ(rebuilds, claim.rebuilds.size());
}

INSTANTIATE_TEST_SUITE_P(Claims, ShippedClaim,
                         ::testing::Values("com-cancellation", "lengthening-never-helps",
                                           "determinant-factorization", "elbow-law",
                                           "neutral-singular", "overfold"));

TEST(SkepticMechanism, ReportsTheThreeMechanismMetricsAtTheTopLevel) {
  int found = 0;  // the agent must be on the roster: a loop that skips all asserts nothing
  for (const PlannedRun& planned : runs_of("com-cancellation")) {
    if (planned.agent != "skeptic-mechanism") continue;
    ++found;
    const nlohmann::json& metrics = planned.run.document.at("metrics");
    EXPECT_TRUE(metrics.at("com_rotation_rows").is_number());
    EXPECT_EQ(series_y(metrics, "jv_bar_ratio").size(), 5u);
    EXPECT_EQ(series_y(metrics, "haircut").size(), 5u);
  }
  EXPECT_EQ(found, 1);
}

TEST(SkepticStandoff, ReportsOneVariantPerStandoffAndLeg) {
  int found = 0;
  for (const PlannedRun& planned : runs_of("com-cancellation")) {
    if (planned.agent != "skeptic-standoff") continue;
    ++found;
    const nlohmann::json& variants = planned.run.document.at("variants");
    ASSERT_EQ(variants.size(), 10u);
    for (const nlohmann::json& variant : variants) {
      EXPECT_TRUE(variant.at("metrics").contains("sigma_arm"));
      EXPECT_TRUE(variant.at("metrics").contains("sigma_gamma"));
    }
  }
  EXPECT_EQ(found, 1);
}

// An unreachable standoff at α = 0.3 (the arm is too short) is a measurement with a
// null point, not an error.
TEST(FixedStandoffLeg, AnIkFailureIsANullPointAndExitZero) {
  nlohmann::json params = {{"mass_law", "linear"},
                           {"standoff", {{"q_ref", {0.0, -1.2, 0.15, -0.9, 1.3, 0.0}}}},
                           {"alpha", {1.0, 0.3}},
                           {"leg", "fixed-bend"}};
  for (const std::string agent : {"rebuild-linear", "rebuild-mujoco"}) {
    SCOPED_TRACE(agent);
    const AgentRun run = run_agent_on(agent, job_with(params));
    EXPECT_EQ(run.exit_status, 0) << run.err;
    ASSERT_TRUE(run.document.is_object()) << run.out;
    const std::vector<double> y = series_y(run.document.at("metrics"), "standoff_sigma_arm");
    ASSERT_EQ(y.size(), 2u);
    EXPECT_TRUE(std::isfinite(y[0]));
    EXPECT_TRUE(std::isnan(y[1]));
    EXPECT_TRUE(run.document.at("notes").contains("warning"));
  }
}

// Bad jobs: a non-zero exit and one line on stderr that says what is wrong.

bool one_line(const std::string& text) {
  return !text.empty() && text.find('\n') == text.size() - 1;
}

TEST(BadJob, AMissingJobFileExitsTwoNamingTheFile) {
  const AgentRun run = run_agent_args("rebuild-mujoco", {"--job", "/nonexistent/job.json"});
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_TRUE(one_line(run.err)) << run.err;
  EXPECT_NE(run.err.find("/nonexistent/job.json"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty());
}

TEST(BadJob, AJobThatIsNotJsonNamesLineAndColumn) {
  const std::string path = std::string(::testing::TempDir()) + "/not_json_job.json";
  std::ofstream(path) << "{\"protocol\": 1,\n  oops}";
  const AgentRun run = run_agent_args("rebuild-linear", {"--job", path});
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_TRUE(one_line(run.err)) << run.err;
  EXPECT_NE(run.err.find(path + ":2:"), std::string::npos) << run.err;
}

TEST(BadJob, AMissingModelExitsTwoNamingModelPath) {
  nlohmann::json job = job_with(shipped_params("com-cancellation", "rebuilds", 2));
  job["model_path"] = "/nonexistent/model.xml";
  for (const std::string agent : {"rebuild-mujoco", "rebuild-linear", "ffsm-study"}) {
    const AgentRun run = run_agent_on(agent, job);
    EXPECT_EQ(run.exit_status, 2) << agent;
    EXPECT_TRUE(one_line(run.err)) << run.err;
    EXPECT_NE(run.err.find("$.model_path"), std::string::npos) << run.err;
  }
}

TEST(BadJob, AnUnknownMassLawExitsTwoNamingTheParameter) {
  nlohmann::json params = shipped_params("com-cancellation", "rebuilds", 2);
  params["mass_law"] = "quadratic";
  const AgentRun run = run_agent_on("rebuild-mujoco", job_with(params));
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_TRUE(one_line(run.err)) << run.err;
  EXPECT_NE(run.err.find("$.params.mass_law"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("quadratic"), std::string::npos) << run.err;
}

TEST(BadJob, AnUnknownStudyExitsTwoNamingTheParameter) {
  nlohmann::json params = shipped_params("neutral-singular", "rebuilds", 0);
  params["study"] = "astrology";
  const AgentRun run = run_agent_on("ffsm-study", job_with(params));
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_TRUE(one_line(run.err)) << run.err;
  EXPECT_NE(run.err.find("$.params.study"), std::string::npos) << run.err;
}

TEST(BadJob, RebuildLinearRefusesAnotherMassLaw) {
  nlohmann::json params = shipped_params("com-cancellation", "rebuilds", 0);
  params["mass_law"] = "cubic";
  const AgentRun run = run_agent_on("rebuild-linear", job_with(params));
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.err.find("assumes the linear mass law"), std::string::npos) << run.err;
}

TEST(BadJob, AStandoffWithFiveAnglesNamesThePath) {
  nlohmann::json params = shipped_params("com-cancellation", "rebuilds", 0);
  params["standoff"]["q_ref"] = {0.0, 1.0, 2.0, 3.0, 4.0};
  const AgentRun run = run_agent_on("rebuild-linear", job_with(params));
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.err.find("$.params.standoff.q_ref"), std::string::npos) << run.err;
}

TEST(CommandLine, NoArgumentsIsAUsageErrorWithOneLine) {
  const AgentRun run = run_agent_args("skeptic-standoff", {});
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_TRUE(one_line(run.err)) << run.err;
}

TEST(CommandLine, HelpExitsZeroAndMentionsJob) {
  const AgentRun run = run_agent_args("skeptic-mechanism", {"--help"});
  EXPECT_EQ(run.exit_status, 0);
  EXPECT_NE(run.out.find("--job"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace proofline::agents::testing
