#include "src/orchestrator/judge.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>

namespace proofline::orchestrator {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

// The docs/design.md §4 toy rule: y at least doubles over the sweep.
class JudgeTest : public ::testing::Test {
 protected:
  JudgeTest()
      : declared_{{"y", rules::MetricKind::kSeries}},
        rule_(rules::Rule::compile({{{"gain", "last(y) / first(y)"}}, "gain >= 2", "gain < 2"},
                                   declared_)),
        refutes_if_(rules::Condition::compile("gain < 1.5", "skeptics[0].refutes_if", declared_,
                                              {"gain"})) {}

  JudgeContext context(bool skeptic = false) const {
    JudgeContext c;
    c.rule = &rule_;
    c.declared = &declared_;
    c.refutes_if = skeptic ? &refutes_if_ : nullptr;
    return c;
  }

  static std::string series(double first, const std::string& last) {
    return R"({"x_name": "alpha", "x": [1, 2], "y": [)" + std::to_string(first) + ", " + last +
           "]}";
  }
  static std::string document(const std::string& metrics, const std::string& extra = "") {
    return R"({"protocol": 1, "agent": {"name": "t", "version": "7"}, "metrics": )" + metrics +
           extra + "}";
  }

  ProcessResult exited(const std::string& stdout_text, int code = 0) const {
    ProcessResult run;
    run.termination = Termination::kExited;
    run.exit_code = code;
    run.stdout_text = stdout_text;
    run.timeout = 1s;
    run.stdout_limit = 1024;
    return run;
  }

  rules::MetricDeclarations declared_;
  rules::Rule rule_;
  rules::Condition refutes_if_;
};

TEST_F(JudgeTest, GainOfTwoAndAHalfIsConfirmed) {
  // 2.5 / 1.0 = 2.5 >= 2.
  const claims::VerdictRecord record =
      judge_run(context(), exited(document(R"({"y": )" + series(1.0, "2.5") + "}")), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kConfirmed);
  EXPECT_DOUBLE_EQ(record.lets.at("gain").get<double>(), 2.5);
  EXPECT_EQ(record.provenance.agent_name, "t");
  EXPECT_EQ(record.provenance.agent_version, "7");
  EXPECT_EQ(record.provenance.exit_status, 0);
}

TEST_F(JudgeTest, GainOfOneAndAHalfIsBroken) {
  // 3.0 / 2.0 = 1.5 < 2.
  const claims::VerdictRecord record =
      judge_run(context(), exited(document(R"({"y": )" + series(2.0, "3.0") + "}")), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kBroken);
  EXPECT_DOUBLE_EQ(record.lets.at("gain").get<double>(), 1.5);
}

TEST_F(JudgeTest, NullValueMakesTheJobInconclusive) {
  const claims::VerdictRecord record =
      judge_run(context(), exited(document(R"({"y": )" + series(1.0, "null") + "}")), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kInconclusive) << record.reason;
}

TEST_F(JudgeTest, MissingMetricMakesTheJobInconclusiveAndIsNamed) {
  const claims::VerdictRecord record = judge_run(context(), exited(document("{}")), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kInconclusive);
  EXPECT_NE(record.reason.find("not reported: y"), std::string::npos) << record.reason;
}

TEST_F(JudgeTest, SkepticVariantsAreEachJudgedWithRefutesIf) {
  const std::string variants = R"(, "variants": [{"label": "steep", "metrics": {"y": )" +
                               series(1.0, "3.0") + R"(}}, {"label": "flat", "metrics": {"y": )" +
                               series(1.0, "1.2") +
                               R"(}}], "checks": [{"name": "fidelity", "passed": false}])";
  const claims::VerdictRecord record =
      judge_run(context(true), exited(document("{}", variants)), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kInconclusive);
  EXPECT_EQ(record.reason,
            "no top-level metrics; 2 variants judged: 1 CONFIRMED, 1 BROKEN, 0 "
            "INCONCLUSIVE");
  ASSERT_EQ(record.variants.size(), 2u);
  EXPECT_EQ(record.variants[0].label, "steep");
  EXPECT_EQ(record.variants[0].verdict, claims::Verdict::kConfirmed);  // 3.0 >= 2
  EXPECT_EQ(record.variants[0].refutes_if, false);                     // 3.0 < 1.5 is false
  EXPECT_EQ(record.variants[1].verdict, claims::Verdict::kBroken);     // 1.2 < 2
  EXPECT_EQ(record.variants[1].refutes_if, true);                      // 1.2 < 1.5
  EXPECT_TRUE(record.refutes_if.is_null());                            // no top-level metrics
  ASSERT_EQ(record.checks.size(), 1u);
  EXPECT_FALSE(record.checks[0].passed);
}

TEST_F(JudgeTest, SkepticTopLevelMetricsGetRuleAndRefutesIf) {
  const claims::VerdictRecord record =
      judge_run(context(true), exited(document(R"({"y": )" + series(1.0, "1.4") + "}")), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kBroken);
  EXPECT_EQ(record.refutes_if, true);  // 1.4 < 1.5
}

TEST_F(JudgeTest, NonZeroExitIsAnErrorEvenWithAValidDocument) {
  ProcessResult run = exited(document(R"({"y": )" + series(1.0, "2.5") + "}"), 3);
  run.stderr_tail = "progress\ncould not converge\n";
  const claims::VerdictRecord record = judge_run(context(), run, {});
  EXPECT_EQ(record.verdict, claims::Verdict::kError);
  EXPECT_EQ(record.reason, "exited with status 3; stderr: could not converge");
  EXPECT_TRUE(record.metrics.empty());
  EXPECT_EQ(record.provenance.exit_status, 3);
  EXPECT_EQ(record.provenance.stderr_tail, run.stderr_tail);
}

TEST_F(JudgeTest, TimeoutIsAnErrorNamingTheLimit) {
  ProcessResult run = exited("");
  run.termination = Termination::kTimedOut;
  run.signal = SIGTERM;
  const claims::VerdictRecord record = judge_run(context(), run, {});
  EXPECT_EQ(record.verdict, claims::Verdict::kError);
  EXPECT_EQ(record.reason, "timed out after 1s");
  EXPECT_EQ(record.provenance.exit_status, 128 + SIGTERM);
}

TEST_F(JudgeTest, SignalIsAnErrorNamingTheSignal) {
  ProcessResult run = exited("");
  run.termination = Termination::kSignaled;
  run.signal = SIGSEGV;
  const claims::VerdictRecord record = judge_run(context(), run, {});
  EXPECT_EQ(record.verdict, claims::Verdict::kError);
  EXPECT_EQ(record.reason.rfind("killed by signal SIGSEGV", 0), 0u) << record.reason;
}

TEST_F(JudgeTest, OversizedOutputIsAnError) {
  ProcessResult run = exited(std::string(1024, 'x'));
  run.termination = Termination::kOutputLimit;
  const claims::VerdictRecord record = judge_run(context(), run, {});
  EXPECT_EQ(record.verdict, claims::Verdict::kError);
  EXPECT_EQ(record.reason, "result document exceeds 1024 bytes");
}

TEST_F(JudgeTest, InvalidDocumentIsAnErrorWithItsJsonPath) {
  const claims::VerdictRecord record = judge_run(context(), exited(document(R"({"y": 2})")), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kError);
  EXPECT_EQ(record.reason.rfind("agent stdout: $.metrics.y: ", 0), 0u) << record.reason;
}

TEST_F(JudgeTest, InvalidUtf8OnStderrIsRecordedAsReplacementCharacters) {
  ProcessResult run = exited("", 1);
  run.stderr_tail = "bad \xff byte\n";
  const claims::VerdictRecord record = judge_run(context(), run, {});
  EXPECT_EQ(record.provenance.stderr_tail, "bad \xef\xbf\xbd byte\n");  // U+FFFD
}

}  // namespace
}  // namespace proofline::orchestrator
