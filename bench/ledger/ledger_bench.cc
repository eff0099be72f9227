// Ledger throughput: appends batched in one transaction vs one transaction per
// entry (the baseline every caller gets from Append), and Verify of 1e5 and 1e6
// entries against a bare SQLite scan of the same rows (the floor Verify can reach).
//
// Targets (issue 4): >= 50 000 entries/s batched; Verify of 1e6 entries <= 2 s.
// Files go to $PROOFLINE_BENCH_DIR, else $TMPDIR, else /tmp: a real disk, since
// synchronous=FULL makes every commit an fsync.
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "ledger/ledger.h"

namespace proofline::ledger {
namespace {

std::string bench_dir() {
  static const std::string dir = [] {
    std::string base = "/tmp";
    for (const char* name : {"PROOFLINE_BENCH_DIR", "TMPDIR"}) {
      if (const char* value = std::getenv(name); value != nullptr && *value != '\0') {
        base = value;
        break;
      }
    }
    std::string pattern = base + "/proofline-ledger-bench-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    return pattern;
  }();
  return dir;
}

NewEntry bench_entry(std::int64_t i) {
  NewEntry entry;
  entry.kind = EntryKind::kVerdict;
  entry.claim_id = "claim-" + std::to_string(i % 97);
  entry.payload = {
      {"verdict", i % 3 == 0 ? "confirmed" : "refuted"},
      {"sigma_min", 1e-3 * static_cast<double>(i % 1000)},
      {"job", {{"alpha", i % 360}, {"seed", i}}},
      {"agent_sha256", "9f2c4e0b1a7d3e5f6a8b9c0d1e2f3a4b5c6d7e8f9a0b1c2d3e4f5a6b7c8d9e0f"}};
  return entry;
}

std::unique_ptr<Ledger> must_open(const std::string& path, const Options& options) {
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::Open(path, options, &ledger);
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.ToString().c_str());
    std::abort();
  }
  return ledger;
}

// A ledger of `size` entries, built once per size and reused.
const std::string& ledger_of_size(std::int64_t size) {
  static std::map<std::int64_t, std::string> built;
  auto it = built.find(size);
  if (it != built.end()) return it->second;
  const std::string path = bench_dir() + "/verify-" + std::to_string(size) + ".db";
  auto ledger = must_open(path, Options());
  constexpr std::int64_t kBatch = 10000;
  std::vector<NewEntry> batch;
  for (std::int64_t i = 0; i < size; i += kBatch) {
    batch.clear();
    for (std::int64_t j = i; j < std::min(size, i + kBatch); ++j) batch.push_back(bench_entry(j));
    if (!ledger->AppendBatch(batch, nullptr).ok()) std::abort();
  }
  return built.emplace(size, path).first->second;
}

void BM_AppendOneTransactionPerEntry(benchmark::State& state) {
  const std::string path = bench_dir() + "/append-single.db";
  auto ledger = must_open(path, Options());
  std::int64_t i = 0;
  for (auto _ : state) {
    if (!ledger->Append(bench_entry(i++), nullptr).ok()) state.SkipWithError("append failed");
  }
  state.SetItemsProcessed(state.iterations());
}
// items_per_second is per wall-clock second (UseRealTime): the fsync of each
// commit is time the caller waits without using the CPU.
BENCHMARK(BM_AppendOneTransactionPerEntry)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0)
    ->UseRealTime();

// Appends batches of state.range(0) entries, one transaction each; with
// state.range(1) = 1 each is a job's verdict (a claim_version and a distinct
// inputs_key), which the schema's verdicts_decisive_once index constrains.
void append_batches(benchmark::State& state, Ledger& ledger) {
  const std::int64_t batch_size = state.range(0);
  static std::int64_t i = 0;  // across calls: the files persist, and keys must stay distinct
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<NewEntry> batch;
    for (std::int64_t j = 0; j < batch_size; ++j) {
      batch.push_back(bench_entry(i++));
      if (state.range(1) == 1) {
        batch.back().payload["claim_version"] = 1;
        batch.back().payload["inputs_key"] = "key-" + std::to_string(i);
      }
    }
    state.ResumeTiming();
    if (!ledger.AppendBatch(batch, nullptr).ok()) {
      state.SkipWithError("append failed");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * batch_size);
}

void BM_AppendBatched(benchmark::State& state) {
  const std::string path = bench_dir() + "/append-batched.db";
  auto ledger = must_open(path, Options());
  append_batches(state, *ledger);
}
BENCHMARK(BM_AppendBatched)
    ->ArgsProduct({{100, 1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The baseline of the schema-2 integrity constraints (ledger/schema.sql, issue 12):
// the same batched appends into a ledger whose unique indexes and version trigger
// were dropped, so the difference to BM_AppendBatched is what they cost.
void BM_AppendBatchedWithoutIntegrityConstraints(benchmark::State& state) {
  const std::string path = bench_dir() + "/append-batched-unconstrained.db";
  must_open(path, Options());
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK ||
      sqlite3_exec(db,
                   "DROP INDEX IF EXISTS claims_registered_once; DROP INDEX IF EXISTS "
                   "claims_version_once; DROP TRIGGER IF EXISTS claims_version_next; DROP INDEX "
                   "IF EXISTS verdicts_decisive_once;",
                   nullptr, nullptr, nullptr) != SQLITE_OK)
    std::abort();
  sqlite3_close(db);
  auto ledger = must_open(path, Options());
  append_batches(state, *ledger);
}
BENCHMARK(BM_AppendBatchedWithoutIntegrityConstraints)
    ->ArgsProduct({{100, 1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Verify(benchmark::State& state) {
  const std::string& path = ledger_of_size(state.range(0));
  Options options;
  options.read_only = true;
  for (auto _ : state) {
    auto ledger = must_open(path, options);
    const VerifyReport report = ledger->Verify();
    if (!report.status.ok()) state.SkipWithError(report.status.ToString().c_str());
    benchmark::DoNotOptimize(report.head.root);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Verify)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// The floor: step through the same rows and touch every column, hashing nothing.
void BM_ScanRowsBaseline(benchmark::State& state) {
  const std::string& path = ledger_of_size(state.range(0));
  for (auto _ : state) {
    sqlite3* db = nullptr;
    sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* rows = nullptr;
    sqlite3_prepare_v2(
        db, "SELECT seq, kind, claim_id, time, payload, leaf_hash FROM entries ORDER BY seq", -1,
        &rows, nullptr);
    std::int64_t bytes = 0;
    while (sqlite3_step(rows) == SQLITE_ROW) {
      for (int column = 0; column < 6; ++column) bytes += sqlite3_column_bytes(rows, column);
    }
    sqlite3_finalize(rows);
    sqlite3_close(db);
    benchmark::DoNotOptimize(bytes);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ScanRowsBaseline)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

}  // namespace
}  // namespace proofline::ledger

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ignored;
  std::filesystem::remove_all(proofline::ledger::bench_dir(), ignored);
  return 0;
}
