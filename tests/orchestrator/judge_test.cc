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
  EXPECT_EQ(record.variants[0].verdict, claims::Verdict::kConfirmed);    // 3.0 >= 2
  EXPECT_EQ(record.variants[0].refutes_if, std::optional<bool>(false));  // 3.0 < 1.5 is false
  EXPECT_EQ(record.variants[1].verdict, claims::Verdict::kBroken);       // 1.2 < 2
  EXPECT_EQ(record.variants[1].refutes_if, std::optional<bool>(true));   // 1.2 < 1.5
  EXPECT_FALSE(record.refutes_if.has_value());                           // no top-level metrics
  ASSERT_EQ(record.checks.size(), 1u);
  EXPECT_FALSE(record.checks[0].passed);
}

TEST_F(JudgeTest, SkepticTopLevelMetricsGetRuleAndRefutesIf) {
  const claims::VerdictRecord record =
      judge_run(context(true), exited(document(R"({"y": )" + series(1.0, "1.4") + "}")), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kBroken);
  EXPECT_EQ(record.refutes_if, std::optional<bool>(true));  // 1.4 < 1.5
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

TEST_F(JudgeTest, ErrorReasonKeepsTheAgentsWholeLastLine) {
  // A 300-byte explanation (longer than the 200 bytes reasons were once cut to) ends
  // the reason whole, its last word included.
  std::string why;
  while (why.size() < 300) why += "the inverse kinematics diverged at alpha 1.7 ";
  why += "finally";
  ProcessResult run = exited("{}", 2);
  run.stderr_tail = "progress\n" + why + "\n";
  const claims::VerdictRecord record = judge_run(context(), run, {});
  EXPECT_EQ(record.verdict, claims::Verdict::kError);
  EXPECT_EQ(record.reason, "exited with status 2; stderr: " + why);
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

// Decided within resolution (docs/design.md §5): a peak located in a band, as the
// overfold-peak-position claim does, with the margin to the band's edge computed
// here by hand and compared with the stated tolerance.
class ResolutionTest : public ::testing::Test {
 protected:
  ResolutionTest()
      : declared_{{"peak", rules::MetricKind::kScalar}, {"s", rules::MetricKind::kSeries}},
        scalar_rule_(rules::Rule::compile(
            {{}, "peak >= 1.2 && peak <= 1.4", "peak < 1.2 || peak > 1.4"}, declared_)),
        series_rule_(rules::Rule::compile({{{"where", "argmax(s)"}},
                                           "where >= 1.2 && where <= 1.4",
                                           "where < 1.2 || where > 1.4"},
                                          declared_)),
        refutes_(scalar_rule_.compile_condition("peak > 1.39", "skeptics[0].refutes_if")) {}

  claims::VerdictRecord judge(const rules::Rule& rule, const std::string& metrics,
                              bool skeptic = false) const {
    JudgeContext context;
    context.rule = &rule;
    context.declared = &declared_;
    context.refutes_if = skeptic ? &refutes_ : nullptr;
    const std::string text =
        R"({"protocol": 1, "agent": {"name": "t", "version": "1"}, "metrics": )" + metrics + "}";
    return judge_result(context, parse_result_document(text, declared_), {});
  }

  rules::MetricDeclarations declared_;
  rules::Rule scalar_rule_;
  rules::Rule series_rule_;
  rules::Condition refutes_;
};

TEST_F(ResolutionTest, AMarginBelowTheToleranceIsNotDecisive) {
  // 1.4 − 1.39995 = 5e-5 < 1e-4: the peak may lie beyond the band's edge.
  const claims::VerdictRecord close =
      judge(scalar_rule_, R"({"peak": {"value": 1.39995, "tolerance": 1e-4}})");
  EXPECT_EQ(close.verdict, claims::Verdict::kInconclusive) << close.reason;
  EXPECT_EQ(close.reason.rfind("decided within resolution: the rule gives CONFIRMED", 0), 0u)
      << close.reason;
  EXPECT_EQ(close.within_resolution["decision"], "CONFIRMED");
  EXPECT_EQ(close.within_resolution["perturbation"], "peak + 0.0001 (tolerance)");
  EXPECT_EQ(close.within_resolution["outcome"].get<std::string>().rfind("BROKEN", 0), 0u);

  // 1.4 − 1.3 = 0.1 > 1e-4 either way: decisive.
  const claims::VerdictRecord clear =
      judge(scalar_rule_, R"({"peak": {"value": 1.3, "tolerance": 1e-4}})");
  EXPECT_EQ(clear.verdict, claims::Verdict::kConfirmed) << clear.reason;
  EXPECT_TRUE(clear.within_resolution.is_null());
  // The same value without a tolerance is taken as exact, as before.
  EXPECT_EQ(judge(scalar_rule_, R"({"peak": 1.39995})").verdict, claims::Verdict::kConfirmed);
  // A BROKEN verdict by less than the tolerance: 1.2 − 1.19999 = 1e-5 < 1e-4.
  const claims::VerdictRecord broken =
      judge(scalar_rule_, R"({"peak": {"value": 1.19999, "tolerance": 1e-4}})");
  EXPECT_EQ(broken.verdict, claims::Verdict::kInconclusive);
  EXPECT_EQ(broken.within_resolution["decision"], "BROKEN");
  EXPECT_EQ(broken.within_resolution["perturbation"], "peak + 0.0001 (tolerance)");
}

TEST_F(ResolutionTest, AGridPeakOnTheBandsEdgeIsDecidedWithinTheGridsResolution) {
  // argmax on the grid is 1.4, the band's upper edge; the grid spacing says the
  // peak is known to ±0.1, so it may lie at 1.5, outside the band.
  const std::string on_edge = R"({"s": {"x_name": "alpha", "x": [1.0, 1.2, 1.4, 1.6],
      "y": [0.1, 0.5, 0.9, 0.2], "resolution": {"x": 0.1}}})";
  const claims::VerdictRecord edge = judge(series_rule_, on_edge);
  EXPECT_EQ(edge.verdict, claims::Verdict::kInconclusive) << edge.reason;
  EXPECT_EQ(edge.within_resolution["perturbation"], "s.x + 0.1 (x resolution)");
  // A refined grid puts the peak at 1.3, 0.1 from either edge, and its spacing 0.05
  // keeps it inside.
  const std::string refined = R"({"s": {"x_name": "alpha", "x": [1.2, 1.25, 1.3, 1.35, 1.4],
      "y": [0.5, 0.8, 0.9, 0.8, 0.5], "resolution": {"x": 0.05}}})";
  EXPECT_EQ(judge(series_rule_, refined).verdict, claims::Verdict::kConfirmed);
}

TEST_F(ResolutionTest, ARefutesIfThatHoldsOnlyWithinResolutionDoesNotHold) {
  // peak > 1.39 with peak = 1.39005 ± 1e-4: at 1.38995 it is false.
  const claims::VerdictRecord record =
      judge(scalar_rule_, R"({"peak": {"value": 1.39005, "tolerance": 1e-4}})", true);
  EXPECT_FALSE(record.refutes_if.has_value());
  EXPECT_EQ(record.refutes_if_within_resolution["perturbation"], "peak − 0.0001 (tolerance)");
  EXPECT_EQ(record.refutes_if_within_resolution["outcome"], "false");
  // Well above the threshold it holds.
  EXPECT_EQ(
      judge(scalar_rule_, R"({"peak": {"value": 1.395, "tolerance": 1e-4}})", true).refutes_if,
      std::optional<bool>(true));
}

TEST_F(ResolutionTest, BeyondEightQuantitiesEachIsMovedAlone) {
  // Nine toleranced scalars; the sum is 9.05 and its threshold 9: moving any one by
  // 0.1 crosses it, which the one-at-a-time search must find.
  rules::MetricDeclarations declared;
  std::string sum, metrics = "{";
  for (int i = 0; i < 9; ++i) {
    const std::string name = "m" + std::to_string(i);
    declared[name] = rules::MetricKind::kScalar;
    sum += (i ? " + " : "") + name;
    metrics += std::string(i ? ", " : "") + "\"" + name +
               "\": {\"value\": " + (i == 0 ? "1.05" : "1") + ", \"tolerance\": 0.1}";
  }
  metrics += "}";
  const rules::Rule rule = rules::Rule::compile({{}, sum + " >= 9", sum + " < 9"}, declared);
  JudgeContext context;
  context.rule = &rule;
  context.declared = &declared;
  const std::string text =
      R"({"protocol": 1, "agent": {"name": "t", "version": "1"}, "metrics": )" + metrics + "}";
  const claims::VerdictRecord record =
      judge_result(context, parse_result_document(text, declared), {});
  EXPECT_EQ(record.verdict, claims::Verdict::kInconclusive) << record.reason;
  EXPECT_EQ(record.within_resolution["perturbation"], "m0 − 0.1 (tolerance)");
}

}  // namespace
}  // namespace proofline::orchestrator
