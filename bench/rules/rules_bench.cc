// Parse + check + evaluate of the journal rule on 5-point series (target ≤ 5 µs),
// with its parts and, as the baseline, the same decision hand-written in C++.

#include <benchmark/benchmark.h>

#include <cmath>

#include "src/rules/rule.h"

namespace proofline::rules {
namespace {

RuleText journal_text() {
  return {{{"arm_gain", "last(sigma_arm) / first(sigma_arm)"},
           {"gamma_gain", "last(sigma_gamma) / first(sigma_gamma)"}},
          "arm_gain >= 1.2 && abs(gamma_gain - 1) <= 0.1",
          "arm_gain >= 1.2 && gamma_gain >= 1.2"};
}

const MetricDeclarations kDeclared = {{"sigma_arm", MetricKind::kSeries},
                                      {"sigma_gamma", MetricKind::kSeries}};

MetricSet journal_metrics() {
  const std::vector<double> alpha = {1.0, 1.25, 1.5, 1.75, 2.0};
  return {{"sigma_arm", Series{"alpha", alpha, {0.0268, 0.034, 0.042, 0.049, 0.0563}}},
          {"sigma_gamma", Series{"alpha", alpha, {0.0262, 0.033, 0.040, 0.046, 0.0519}}}};
}

void BM_JournalRuleCompileAndEvaluate(benchmark::State& state) {
  const RuleText text = journal_text();
  const MetricSet metrics = journal_metrics();
  for (auto _ : state) {
    const Rule rule = Rule::compile(text, kDeclared);
    RuleVerdict verdict = rule.evaluate(metrics);
    benchmark::DoNotOptimize(verdict);
  }
}
BENCHMARK(BM_JournalRuleCompileAndEvaluate);

void BM_JournalRuleCompile(benchmark::State& state) {
  const RuleText text = journal_text();
  for (auto _ : state) {
    Rule rule = Rule::compile(text, kDeclared);
    benchmark::DoNotOptimize(rule);
  }
}
BENCHMARK(BM_JournalRuleCompile);

void BM_JournalRuleEvaluate(benchmark::State& state) {
  const Rule rule = Rule::compile(journal_text(), kDeclared);
  const MetricSet metrics = journal_metrics();
  for (auto _ : state) {
    RuleVerdict verdict = rule.evaluate(metrics);
    benchmark::DoNotOptimize(verdict);
  }
}
BENCHMARK(BM_JournalRuleEvaluate);

// Baseline: the same decision written directly in C++ (no language at all),
// including the checks the evaluator makes (finite values, non-zero first value).
void BM_JournalRuleHandWritten(benchmark::State& state) {
  const MetricSet metrics = journal_metrics();
  for (auto _ : state) {
    RuleVerdict verdict;
    const Series& arm = std::get<Series>(metrics.at("sigma_arm"));
    const Series& gamma = std::get<Series>(metrics.at("sigma_gamma"));
    bool finite = true;
    for (const Series* s : {&arm, &gamma}) {
      for (double v : s->y) finite = finite && std::isfinite(v);
    }
    if (finite && arm.y.front() != 0 && gamma.y.front() != 0) {
      const double arm_gain = arm.y.back() / arm.y.front();
      const double gamma_gain = gamma.y.back() / gamma.y.front();
      verdict.lets["arm_gain"] = arm_gain;
      verdict.lets["gamma_gain"] = gamma_gain;
      const bool confirmed = arm_gain >= 1.2 && std::fabs(gamma_gain - 1) <= 0.1;
      const bool broken = arm_gain >= 1.2 && gamma_gain >= 1.2;
      verdict.decision = confirmed && !broken   ? Decision::kConfirmed
                         : broken && !confirmed ? Decision::kBroken
                                                : Decision::kInconclusive;
    }
    benchmark::DoNotOptimize(verdict);
  }
}
BENCHMARK(BM_JournalRuleHandWritten);

}  // namespace
}  // namespace proofline::rules

BENCHMARK_MAIN();
