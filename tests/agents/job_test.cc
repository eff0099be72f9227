// The job document as agents read it: every bad value is refused with the job
// file, the JSON path (JsonReader's one spelling) and what was expected.

#include "agents/common/job.h"

#include <gtest/gtest.h>

#include <string>

#include "src/common/error.h"
#include "tests/support/scratch_directory.h"

namespace proofline::agents {
namespace {

using nlohmann::json;

class JobTest : public ::testing::Test {
 protected:
  JobTest() {
    model_ = scratch_.path() + "/model.xml";
    test_support::write_file(model_, "<mujoco/>\n");
  }

  json job_with(json params) const {
    return {{"protocol", 1}, {"params", std::move(params)}, {"model_path", model_}, {"seed", 7}};
  }

  // The message of the InputError `read` throws, or "no error".
  template <typename Read>
  static std::string error_of(Read read) {
    try {
      read();
    } catch (const InputError& error) {
      return error.what();
    }
    return "no error";
  }

  test_support::ScratchDirectory scratch_;
  std::string model_;
};

TEST_F(JobTest, ReadsTheTypedParameters) {
  const Job job = Job::from_json(
      job_with({{"alpha", {1.0, 1.5}}, {"name", "x"}, {"walks", 3}, {"q", {0, 1, 2, 3, 4, 5}}}),
      "job.json");
  EXPECT_EQ(job.seed(), 7u);
  EXPECT_EQ(job.model_path(), model_);
  EXPECT_EQ(job.positive_list_param("alpha"), (std::vector<double>{1.0, 1.5}));
  EXPECT_EQ(job.string_param("name"), "x");
  EXPECT_EQ(job.string_param("absent", "fallback"), "fallback");
  EXPECT_EQ(job.positive_int_param("walks", 9), 3);
  EXPECT_EQ(job.positive_int_param("absent", 9), 9);
  EXPECT_EQ(job.joint_angles_param("q"), (JointAngles{0, 1, 2, 3, 4, 5}));
}

TEST_F(JobTest, MissingParameterNamesParamsAndTheKey) {
  const Job job = Job::from_json(job_with(json::object()), "job.json");
  EXPECT_EQ(error_of([&] { job.number_param("floor"); }),
            "job.json: $.params: expected the key \"floor\", found no such key");
}

TEST_F(JobTest, IllTypedElementNamesItsIndex) {
  const Job job = Job::from_json(job_with({{"alpha", {1.0, "two"}}, {"m", {1.0, -2.0}}}), "j.json");
  EXPECT_EQ(error_of([&] { job.number_list_param("alpha"); }),
            "j.json: $.params.alpha[1]: expected a finite number, found a string");
  EXPECT_EQ(error_of([&] { job.positive_list_param("m"); }),
            "j.json: $.params.m[1]: expected a positive number, found a number");
}

TEST_F(JobTest, StandoffWithoutQRefNamesTheStandoff) {
  const Job job = Job::from_json(
      job_with(json::parse(R"({"standoffs": [{"q_ref": [0, 0, 0, 0, 0, 0]}, {}]})")), "j.json");
  EXPECT_EQ(error_of([&] { job.standoff_list_param("standoffs"); }),
            "j.json: $.params.standoffs[1]: expected the key \"q_ref\", found no such key");
}

TEST_F(JobTest, SeedOutsideThirtyTwoBitsIsRefused) {
  json document = job_with(json::object());
  document["seed"] = 4294967296ull;
  EXPECT_EQ(error_of([&] { Job::from_json(document, "j.json"); }),
            "j.json: $.seed: expected an integer in [0, 2^32), found 4294967296");
  document["seed"] = -1;
  EXPECT_EQ(error_of([&] { Job::from_json(document, "j.json"); }),
            "j.json: $.seed: expected an integer in [0, 2^32), found -1");
}

TEST_F(JobTest, OtherProtocolIsRefused) {
  json document = job_with(json::object());
  document["protocol"] = 2;
  EXPECT_EQ(error_of([&] { Job::from_json(document, "j.json"); }),
            "j.json: $.protocol: expected the protocol version 1, found 2");
}

TEST_F(JobTest, UnreadableModelIsNamed) {
  json document = job_with(json::object());
  document["model_path"] = scratch_.path() + "/absent.xml";
  EXPECT_EQ(error_of([&] { Job::from_json(document, "j.json"); }),
            "j.json: $.model_path: cannot read the model file " + scratch_.path() + "/absent.xml");
}

TEST_F(JobTest, MassLawAndLegErrorsNameTheParameterPath) {
  const Job job = Job::from_json(job_with(json::object()), "j.json");
  EXPECT_EQ(error_of([&] {
              check_mass_law_name("quadratic", job.origin(), job.param_path("mass_laws").index(2));
            }),
            "j.json: $.params.mass_laws[2]: expected a mass law (\"fixed\", \"linear\" or "
            "\"cubic\"), found \"quadratic\"");
  EXPECT_EQ(error_of([&] { parse_leg("sideways", job.origin(), job.param_path("leg")); }),
            "j.json: $.params.leg: expected a leg (\"fixed-bend\" or \"fixed-standoff\"), found "
            "\"sideways\"");
  EXPECT_EQ(error_of([&] { check_mass_law_name("cubic", job.origin(), job.param_path("x")); }),
            "no error");
}

}  // namespace
}  // namespace proofline::agents
