// CLAIMS.md over many synthetic claims (target: 1000 claims in <= 1 s). Baseline:
// serialising the same verdict records to JSON, the least any report must do. The
// whole command on a real ledger of 10^4 claims: bench/report/scale_bench.sh.
#include <benchmark/benchmark.h>

#include "src/report/html_markup.h"
#include "tests/support/report_fixture.h"

namespace proofline::report {
namespace {

void BM_RenderReportWithPlots(benchmark::State& state) {
  const ReportInput input = many_claims(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    RenderedReport report = render_claims_report(input);
    benchmark::DoNotOptimize(report.markdown.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RenderReportWithPlots)->Arg(1000)->Unit(benchmark::kMillisecond);

// The same on 1 and 2 threads, 100 and 10 000 claims: the small size is the baseline
// the growth is read against, the one thread the baseline of the parallel speed-up.
void BM_RenderReportThreads(benchmark::State& state) {
  const ReportInput input = many_claims(static_cast<int>(state.range(0)));
  ReportOptions options;
  options.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    RenderedReport report = render_claims_report(input, options);
    benchmark::DoNotOptimize(report.markdown.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RenderReportThreads)
    ->ArgsProduct({{100, 10000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RenderReportWithoutPlots(benchmark::State& state) {
  const ReportInput input = many_claims(static_cast<int>(state.range(0)));
  ReportOptions options;
  options.plots = false;
  for (auto _ : state) {
    RenderedReport report = render_claims_report(input, options);
    benchmark::DoNotOptimize(report.markdown.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RenderReportWithoutPlots)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_BaselineSerialiseRecords(benchmark::State& state) {
  const ReportInput input = many_claims(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    std::size_t bytes = 0;
    for (const ClaimStatus& status : input.statuses) {
      for (const JobStatus& job : status.jobs) {
        if (job.verdict) bytes += nlohmann::json(job.verdict->record).dump().size();
      }
    }
    benchmark::DoNotOptimize(bytes);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BaselineSerialiseRecords)->Arg(1000)->Unit(benchmark::kMillisecond);

// The HTML report's markup over a summary of N rows (one part, a status per row):
// 10^4 rows is the baseline the growth is read against. Linear since the statuses
// are classed in one pass (replacing each in place was quadratic: about 40 s at
// 2*10^5 rows).
void BM_ClassifyStatuses(benchmark::State& state) {
  const std::string row =
      "<tr><td><strong>BROKEN</strong></td><td>" + std::string(80, 'x') + "</td></tr>\n";
  std::string html = "<table>\n";
  for (int i = 0; i < state.range(0); ++i) html += row;
  html += "</table>\n";
  for (auto _ : state) {
    std::string out = wrap_tables(classify_statuses(html));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ClassifyStatuses)->Arg(10000)->Arg(200000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace proofline::report

BENCHMARK_MAIN();
