// Ledger throughput: appends batched in one transaction vs one transaction per
// entry (the baseline every caller gets from Append), and Verify of 1e5 and 1e6
// entries against a bare SQLite scan of the same rows (the floor Verify can reach).
//
// Targets (issue 4): >= 50 000 entries/s batched; Verify of 1e6 entries <= 2 s.
// Targets (issue 13), on 1e6 entries: checkpoint <= 20 ms, each proof <= 2 ms,
// export <= 10 s, verify <= 2 s, appends no slower than 108k/s batched (1000 per
// transaction; baselines: schema 1, and the schema-2 fixture src/ledger/schema_v2.sql). The
// baselines are the O(n) head and proofs of before (every leaf hash streamed out
// of SQLite, then merkle::root / inclusion_proof / consistency_proof over them).
// Files go to $PROOFLINE_BENCH_DIR, else $TMPDIR, else /tmp: a real disk, since
// synchronous=FULL makes every commit an fsync.
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/sizes_from_environment.h"
#include "src/claims/verdict_key.h"
#include "src/common/canonical_json.h"
#include "src/common/sha256.h"
#include "src/ledger/checkpoint.h"
#include "src/ledger/job_leases.h"
#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "src/ledger/note.h"
#include "src/ledger/slot.h"
#include "src/ledger/tiles.h"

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
  const Status status = Ledger::open(path, options, &ledger);
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.to_string().c_str());
    std::abort();
  }
  return ledger;
}

std::shared_ptr<const note::Signer> bench_key() {
  static const std::shared_ptr<const note::Signer> key = [] {
    auto signer = std::make_shared<note::Signer>();
    if (!note::generate_signer("bench.invalid/ledger", signer.get()).ok()) std::abort();
    return signer;
  }();
  return key;
}

Options signed_options() {
  Options options;
  options.signer = bench_key();
  return options;
}

// Appends make(0), ..., make(size - 1) to `ledger`, 10 000 to a transaction.
void append_in_batches(Ledger& ledger, std::int64_t size, NewEntry (*make)(std::int64_t)) {
  constexpr std::int64_t kBatch = 10000;
  std::vector<NewEntry> batch;
  for (std::int64_t i = 0; i < size; i += kBatch) {
    batch.clear();
    for (std::int64_t j = i; j < std::min(size, i + kBatch); ++j) batch.push_back(make(j));
    if (!ledger.append_batch(batch, nullptr).ok()) std::abort();
  }
}

// A ledger of `size` entries, built once per size and reused; every batch of
// 10 000 is signed by a checkpoint, as the writer does.
const std::string& ledger_of_size(std::int64_t size) {
  static std::map<std::int64_t, std::string> built;
  auto it = built.find(size);
  if (it != built.end()) return it->second;
  const std::string path = bench_dir() + "/verify-" + std::to_string(size) + ".db";
  append_in_batches(*must_open(path, signed_options()), size, bench_entry);
  return built.emplace(size, path).first->second;
}

void BM_AppendOneTransactionPerEntry(benchmark::State& state) {
  const std::string path = bench_dir() + "/append-single.db";
  auto ledger = must_open(path, Options());
  std::int64_t i = 0;
  for (auto _ : state) {
    if (!ledger->append(bench_entry(i++), nullptr).ok()) state.SkipWithError("append failed");
  }
  state.SetItemsProcessed(state.iterations());
}
// items_per_second is per wall-clock second (UseRealTime): the fsync of each
// commit is time the caller waits without using the CPU.
BENCHMARK(BM_AppendOneTransactionPerEntry)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0)
    ->UseRealTime();

// A batch of `size` entries from *next on; with `jobs` each is a job's verdict (a
// claim_version and a distinct inputs_key), which the schema's unique index
// entries_by_claim_slot constrains (schema 2: verdicts_decisive_once).
std::vector<NewEntry> bench_batch(std::int64_t size, bool jobs, std::int64_t* next) {
  std::vector<NewEntry> batch;
  for (std::int64_t j = 0; j < size; ++j) {
    const std::int64_t i = (*next)++;
    batch.push_back(bench_entry(i));
    if (jobs) {
      batch.back().payload["claim_version"] = 1;
      batch.back().payload["inputs_key"] = "key-" + std::to_string(i + 1);
      batch.back().unique_key = claims::verdict_unique_key(batch.back().payload);
    }
  }
  return batch;
}

// Appends batches of state.range(0) entries, one transaction each; state.range(1)
// = 1 makes them job verdicts (bench_batch).
void append_batches(benchmark::State& state, Ledger& ledger) {
  const std::int64_t batch_size = state.range(0);
  static std::int64_t i = 0;  // across calls: the files persist, and keys must stay distinct
  for (auto _ : state) {
    state.PauseTiming();
    const std::vector<NewEntry> batch = bench_batch(batch_size, state.range(1) == 1, &i);
    state.ResumeTiming();
    if (!ledger.append_batch(batch, nullptr).ok()) {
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

// The baseline of the integrity constraints (src/ledger/schema.sql): the same batched
// appends into a ledger whose version trigger was dropped and whose CHECK was
// removed through writable_schema (its unique index stays: it is also the claim
// index), so the difference to BM_AppendBatched is what they cost.
void BM_AppendBatchedWithoutIntegrityConstraints(benchmark::State& state) {
  const std::string path = bench_dir() + "/append-batched-unconstrained.db";
  must_open(path, Options());
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK ||
      sqlite3_exec(db,
                   "DROP TRIGGER IF EXISTS claims_version_next; PRAGMA writable_schema = ON; "
                   "UPDATE sqlite_master SET sql = substr(sql, 1, instr(sql, ',' || char(10) || "
                   "'  -- A NULL result') - 1) || char(10) || ')' WHERE name = 'entries' AND "
                   "instr(sql, '-- A NULL result') > 0; PRAGMA writable_schema = OFF;",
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

// The writer's appends: the same batches, each transaction ending with a signed checkpoint.
// Baseline: what an append cost before issue 13, in the same binary: the schema-1
// entries table, the leaf over the whole entry (payload included), no subtree
// hashes, no signature; BEGIN IMMEDIATE ... COMMIT with synchronous=FULL.
void BM_AppendBatchedBaselineSchema1(benchmark::State& state) {
  static int run = 0;  // Google Benchmark calls this once per trial: a new file each
  const std::string path = bench_dir() + "/append-schema1-" + std::to_string(run++) + ".db";
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db,
               "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; CREATE TABLE entries (seq "
               "INTEGER PRIMARY KEY NOT NULL, kind TEXT NOT NULL, claim_id TEXT NOT NULL, time "
               "TEXT NOT NULL, payload TEXT NOT NULL, leaf_hash BLOB NOT NULL);",
               nullptr, nullptr, nullptr);
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO entries VALUES (?1, ?2, ?3, ?4, ?5, ?6)", -1, &insert,
                     nullptr);
  const std::int64_t batch_size = state.range(0);
  std::int64_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<NewEntry> batch;
    for (std::int64_t j = 0; j < batch_size; ++j) batch.push_back(bench_entry(i + j));
    state.ResumeTiming();
    sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    const std::string time = "2026-12-16T00:00:00.000000Z";
    for (const NewEntry& entry : batch) {
      const std::string payload = canonical_json(entry.payload);
      const nlohmann::json whole = {{"seq", i},
                                    {"kind", "verdict"},
                                    {"claim_id", entry.claim_id},
                                    {"time", time},
                                    {"payload", entry.payload}};
      const Hash leaf = merkle::leaf_hash(canonical_json(whole));
      sqlite3_bind_int64(insert, 1, i++);
      sqlite3_bind_text(insert, 2, "verdict", -1, SQLITE_STATIC);
      sqlite3_bind_text(insert, 3, entry.claim_id.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_text(insert, 4, time.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_text(insert, 5, payload.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_blob(insert, 6, leaf.data(), 32, SQLITE_STATIC);
      if (sqlite3_step(insert) != SQLITE_DONE) {
        std::fprintf(stderr, "%s\n", sqlite3_errmsg(db));
        std::abort();
      }
      sqlite3_reset(insert);
    }
    if (sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) std::abort();
  }
  sqlite3_finalize(insert);
  sqlite3_close(db);
  state.SetItemsProcessed(state.iterations() * batch_size);
}
BENCHMARK(BM_AppendBatchedBaselineSchema1)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Baselines: the same batches of the same entries (the same /0 and /1 cases),
// written by plain SQLite into a file of the schema-2 fixture (src/ledger/schema_v2.sql,
// as shipped before schema 3) or of schema.sql, with what every writer must do per
// entry (canonical payload, leaf hash; schema 3, the slot) and nothing else: no
// subtree hashes, no signature. The schema-2 file's constraints parse the payload in
// SQL; the schema-3 file's CHECK parses it to check the slot.
std::string read_source_file(const std::string& relative) {
  std::ifstream in(std::string(PROOFLINE_SOURCE_DIR) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().empty()) std::abort();
  return text.str();
}

void append_batches_raw(benchmark::State& state, const std::string& schema_sql, bool with_slot) {
  static int run = 0;  // a new file for each trial
  const std::string path = bench_dir() + "/append-raw-" + std::to_string(run++) + ".db";
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  const std::string setup =
      "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA "
      "cache_size=-32768; BEGIN;" +
      schema_sql + ";COMMIT;";
  if (sqlite3_exec(db, setup.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) std::abort();
  sqlite3_stmt* insert = nullptr;
  const char* sql = with_slot ? "INSERT INTO entries VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"
                              : "INSERT INTO entries VALUES (?1, ?2, ?3, ?4, ?5, ?6)";
  if (sqlite3_prepare_v2(db, sql, -1, &insert, nullptr) != SQLITE_OK) std::abort();
  const std::int64_t batch_size = state.range(0);
  std::int64_t i = 0;
  std::uint64_t seq = 0;
  const std::string time = "2026-12-16T00:00:00.000000Z";
  for (auto _ : state) {
    state.PauseTiming();
    const std::vector<NewEntry> batch = bench_batch(batch_size, state.range(1) == 1, &i);
    state.ResumeTiming();
    sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    for (const NewEntry& entry : batch) {
      const std::string payload = canonical_json(entry.payload);
      const Hash leaf =
          merkle::leaf_hash(entry_bytes(seq, entry.kind, entry.claim_id, time, payload));
      sqlite3_bind_int64(insert, 1, static_cast<std::int64_t>(seq));
      sqlite3_bind_text(insert, 2, to_string(entry.kind), -1, SQLITE_STATIC);
      sqlite3_bind_text(insert, 3, entry.claim_id.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_text(insert, 4, time.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_text(insert, 5, payload.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_blob(insert, 6, leaf.data(), 32, SQLITE_STATIC);
      internal::Slot slot;
      if (with_slot) {
        slot = internal::slot_of(entry);
        if (slot.type == internal::Slot::Type::kKey) {
          sqlite3_bind_text(insert, 7, slot.key.c_str(), -1, SQLITE_STATIC);
        } else if (slot.type == internal::Slot::Type::kVersion) {
          sqlite3_bind_int64(insert, 7, slot.version);
        } else {
          sqlite3_bind_null(insert, 7);
        }
      }
      if (sqlite3_step(insert) != SQLITE_DONE) {
        std::fprintf(stderr, "%s\n", sqlite3_errmsg(db));
        std::abort();
      }
      sqlite3_reset(insert);
      ++seq;
    }
    if (sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) std::abort();
  }
  sqlite3_finalize(insert);
  sqlite3_close(db);
  state.SetItemsProcessed(state.iterations() * batch_size);
}

void BM_AppendBatchedBaselineSchema2(benchmark::State& state) {
  static const std::string schema = read_source_file("src/ledger/schema_v2.sql");
  append_batches_raw(state, schema, false);
}
BENCHMARK(BM_AppendBatchedBaselineSchema2)
    ->ArgsProduct({{1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Schema 3's CHECK parses the payload to check each verdict's slot; schema 4's
// takes the writer's key as given (these entries have the same slots in both).
void BM_AppendBatchedBaselineSchema3Raw(benchmark::State& state) {
  static const std::string schema = read_source_file("src/ledger/schema_v3.sql");
  append_batches_raw(state, schema, true);
}
BENCHMARK(BM_AppendBatchedBaselineSchema3Raw)
    ->ArgsProduct({{1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_AppendBatchedBaselineSchema4Raw(benchmark::State& state) {
  static const std::string schema = read_source_file("src/ledger/schema_v4.sql");
  append_batches_raw(state, schema, true);
}
BENCHMARK(BM_AppendBatchedBaselineSchema4Raw)
    ->ArgsProduct({{1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_AppendBatchedSigned(benchmark::State& state) {
  auto ledger = must_open(bench_dir() + "/append-batched-signed.db", signed_options());
  append_batches(state, *ledger);
}
BENCHMARK(BM_AppendBatchedSigned)
    ->ArgsProduct({{1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One signed entry a transaction, as `run` appends a job's verdict: the baseline
// (Arg 0) without the signer's record, Arg 1 with it (KEY.state written whole,
// fsync and rename, under an flock, after each commit; signer_state.h).
void BM_AppendOneSigned(benchmark::State& state) {
  const bool record = state.range(0) != 0;
  const std::string path = bench_dir() + "/append-one-signed-" + std::to_string(record) + ".db";
  Options options = signed_options();
  if (record) options.signer_state = path + ".key.state";
  auto ledger = must_open(path, options);
  std::int64_t i = 0;
  for (auto _ : state) {
    if (!ledger->append(bench_entry(i++), nullptr).ok()) state.SkipWithError("append failed");
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AppendOneSigned)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0)
    ->UseRealTime();

// A reader's scan of every entry (status, report): the baseline (Arg 0) without the
// leaf checks, Arg 1 with every entry's leaf hash recomputed (Options::check_leaves).
void BM_ReadAllEntries(benchmark::State& state) {
  const std::string& path = ledger_of_size(100000);
  Options options;
  options.read_only = true;
  options.create_if_missing = false;
  options.check_leaves = state.range(0) != 0;
  auto ledger = must_open(path, options);
  for (auto _ : state) {
    std::uint64_t seen = 0;
    const Status status = ledger->for_each([&](const Entry&) {
      ++seen;
      return true;
    });
    if (!status.ok() || seen != 100000) state.SkipWithError("read failed");
  }
  state.SetItemsProcessed(state.iterations() * 100000);
}
BENCHMARK(BM_ReadAllEntries)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The per-job work `proofline run` does in the ledger (src/orchestrator/runner.cc):
// take the job's lease before the launch, then append its verdict (one signed
// transaction) and give the lease back. The ledger already holds
// state.range(0) verdicts of the same claim, as a long run's does.
NewEntry job_verdict(std::int64_t i) {
  NewEntry entry;
  entry.kind = EntryKind::kVerdict;
  entry.claim_id = "toy-growth";
  const std::string key = sha256_hex("job-" + std::to_string(i));
  entry.payload = {
      {"claim_hash", sha256_hex("claim")},
      {"claim_version", 1},
      {"role", "rebuild"},
      {"agent", "./bench_trivial_agent"},
      {"params", {{"i", i}, {"alpha", {0.5, 1.0, 1.5, 2.0}}, {"mass_law", "cubic"}}},
      {"inputs_key", key},
      {"verdict", "CONFIRMED"},
      {"reason", "sigma_arm rises and sigma_gamma flat"},
      {"metrics", {{"sigma_arm_slope", 0.031 * static_cast<double>(i % 7)}, {"sigma_gamma", 1e-4}}},
      {"provenance",
       {{"agent_path", "/usr/lib/proofline/agents/rebuild"},
        {"agent_sha256", sha256_hex("agent")},
        {"model_path", "/tmp/run/ffsm_default.xml"},
        {"model_sha256", sha256_hex("model")},
        {"project_commit", "060edf5"},
        {"host", "bench"},
        {"start_time", "2026-12-16T04:00:00.000000Z"},
        {"end_time", "2026-12-16T04:00:00.004000Z"},
        {"exit_status", 0},
        {"job_sha256", sha256_hex(key)},
        {"confinement", "unconfined"}}},
      {"rerun_of", nullptr}};
  entry.unique_key = claims::verdict_unique_key(entry.payload);
  return entry;
}

JobKey job_key_of(const NewEntry& verdict) {
  return {verdict.claim_id, verdict.payload["claim_version"].get<int>(),
          verdict.payload["inputs_key"].get<std::string>()};
}

// A signed ledger holding `prior` verdicts of the job claim, built once per size
// and copied for each benchmark (its appends must not change the next one's start).
std::string job_ledger(std::int64_t prior, const std::string& name) {
  static std::map<std::int64_t, std::string> built;
  auto it = built.find(prior);
  if (it == built.end()) {
    const std::string path = bench_dir() + "/jobs-" + std::to_string(prior) + ".db";
    auto ledger = must_open(path, signed_options());
    std::vector<NewEntry> batch;
    for (std::int64_t i = 0; i < prior; ++i) {
      batch.push_back(job_verdict(-1 - i));
      if (batch.size() == 1000 || i + 1 == prior) {
        if (!ledger->append_batch(batch, nullptr).ok()) std::abort();
        batch.clear();
      }
    }
    it = built.emplace(prior, path).first;
  }
  const std::string copy = bench_dir() + "/" + name + "-" + std::to_string(prior) + ".db";
  std::filesystem::copy_file(it->second, copy, std::filesystem::copy_options::overwrite_existing);
  for (const char* suffix : {"-wal", "-shm"}) std::filesystem::remove(copy + suffix);
  return copy;
}

// The lease request of `job`, decided by its decisive verdicts.
LeaseRequest lease_request(const JobKey& job) {
  LeaseRequest request;
  request.decided_key_prefix = claims::decisive_key_prefix(job.claim_version, job.inputs_key);
  return request;
}

std::unique_ptr<JobLeases> must_open_leases(Ledger& ledger) {
  std::unique_ptr<JobLeases> leases;
  if (!JobLeases::open(ledger, &leases).ok()) std::abort();
  return leases;
}

// One job per iteration: JobLeases::take, then either append and release (the
// runner's sequence before append_verdict_releasing) or that one call.
void run_job_cycles(benchmark::State& state, const std::string& name, bool in_one_transaction) {
  auto ledger = must_open(job_ledger(state.range(0), name), signed_options());
  auto leases = must_open_leases(*ledger);
  std::int64_t i = 0;
  for (auto _ : state) {
    const NewEntry verdict = job_verdict(i++);
    const JobKey job = job_key_of(verdict);
    LeaseGrant grant;
    bool done = leases->take(job, lease_request(job), &grant).ok() &&
                grant.outcome == LeaseGrant::Outcome::kTaken;
    if (done && in_one_transaction) {
      done = leases->append_verdict_releasing(job, verdict, nullptr).ok();
    } else if (done) {
      done = ledger->append(verdict, nullptr).ok() && leases->release(job).ok();
    }
    if (!done) {
      state.SkipWithError("job cycle failed");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

// Baseline: three transactions per job (lease; verdict and checkpoint; release).
void BM_JobCycleLeaseAppendRelease(benchmark::State& state) {
  run_job_cycles(state, "cycle-old", false);
}
BENCHMARK(BM_JobCycleLeaseAppendRelease)
    ->Arg(0)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0)
    ->UseRealTime();

// Two: the lease, then the verdict, its signed checkpoint and the release in one.
void BM_JobCycleLeaseThenAppendReleasing(benchmark::State& state) {
  run_job_cycles(state, "cycle-new", true);
}
BENCHMARK(BM_JobCycleLeaseThenAppendReleasing)
    ->Arg(0)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0)
    ->UseRealTime();

// Group commit (issue 24 §2): state.range(0) jobs that finished together, each
// leased first; Arg 1 = 0 records them one by one (append_verdict_releasing:
// a signed transaction and an fsync each), the baseline; 1 in one transaction
// (append_verdicts_releasing: one checkpoint, one fsync). Time per job.
void BM_RecordFinishedJobs(benchmark::State& state) {
  const std::int64_t jobs = state.range(0);
  const bool grouped = state.range(1) != 0;
  auto ledger = must_open(job_ledger(0, grouped ? "group-1" : "group-0"), signed_options());
  auto leases = must_open_leases(*ledger);
  std::int64_t next = 0;
  for (auto _ : state) {
    std::vector<JobVerdict> group;
    for (std::int64_t i = 0; i < jobs; ++i) {
      NewEntry verdict = job_verdict(next++);
      const JobKey job = job_key_of(verdict);
      LeaseGrant grant;
      if (!leases->take(job, lease_request(job), &grant).ok()) std::abort();
      group.push_back({job, std::move(verdict)});
    }
    bool done = true;
    if (grouped) {
      std::vector<std::uint64_t> seqs;
      done = leases->append_verdicts_releasing(group, &seqs).ok();
    } else {
      for (const JobVerdict& finished : group) {
        done =
            done && leases->append_verdict_releasing(finished.job, finished.verdict, nullptr).ok();
      }
    }
    if (!done) {
      state.SkipWithError("recording failed");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * jobs);
}
BENCHMARK(BM_RecordFinishedJobs)
    ->ArgsProduct({{8}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

constexpr std::int64_t kMillion = 1000000;

// What `proofline checkpoint` computes on 1e6 entries: the head from the stored
// subtrees, the check of the last checkpoint's signature, and the new signature.
void BM_CheckpointOfMillion(benchmark::State& state) {
  const std::string& path = ledger_of_size(kMillion);
  Options options = signed_options();
  options.read_only = true;
  auto ledger = must_open(path, options);
  std::vector<StoredCheckpoint> stored;
  if (!ledger->stored_checkpoints(&stored).ok()) std::abort();
  for (auto _ : state) {
    TreeHead head;
    if (!ledger->current_head(&head).ok()) state.SkipWithError("head failed");
    SignedCheckpoint last;
    if (!parse_signed_checkpoint(stored.back().note, "last", &last).ok() ||
        !check_log_signature(last, bench_key()->verifier(), "last").ok()) {
      state.SkipWithError("last checkpoint does not verify");
    }
    benchmark::DoNotOptimize(sign_checkpoint(*bench_key(), head.size, head.root));
  }
}
BENCHMARK(BM_CheckpointOfMillion)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same end to end: one entry appended in its own transaction and signed (fsync included).
void BM_AppendOneSignedOnMillion(benchmark::State& state) {
  const std::string& path = ledger_of_size(kMillion);
  auto ledger = must_open(path, signed_options());
  std::int64_t i = kMillion;
  for (auto _ : state) {
    if (!ledger->append(bench_entry(i++), nullptr).ok()) state.SkipWithError("append failed");
  }
}
BENCHMARK(BM_AppendOneSignedOnMillion)->Unit(benchmark::kMillisecond)->UseRealTime();

// Baseline: the head of before, every leaf hash streamed and hashed (O(n)).
std::vector<Hash> all_leaves(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* rows = nullptr;
  sqlite3_prepare_v2(db, "SELECT leaf_hash FROM entries ORDER BY seq", -1, &rows, nullptr);
  std::vector<Hash> leaves;
  while (sqlite3_step(rows) == SQLITE_ROW) {
    Hash leaf{};
    std::memcpy(leaf.data(), sqlite3_column_blob(rows, 0), leaf.size());
    leaves.push_back(leaf);
  }
  sqlite3_finalize(rows);
  sqlite3_close(db);
  return leaves;
}

void BM_HeadOfMillionBaselineAllLeaves(benchmark::State& state) {
  const std::string& path = ledger_of_size(kMillion);
  for (auto _ : state) benchmark::DoNotOptimize(merkle::root(all_leaves(path)));
}
BENCHMARK(BM_HeadOfMillionBaselineAllLeaves)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

void BM_InclusionProofOfMillion(benchmark::State& state) {
  const std::string& path = ledger_of_size(kMillion);
  Options options;
  options.read_only = true;
  auto ledger = must_open(path, options);
  std::uint64_t index = 12345;
  for (auto _ : state) {
    std::vector<Hash> proof;
    index = (index * 2654435761u + 1) % kMillion;
    if (!ledger->inclusion_proof(index, kMillion - 3, &proof).ok()) state.SkipWithError("failed");
    benchmark::DoNotOptimize(proof);
  }
}
BENCHMARK(BM_InclusionProofOfMillion)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_ConsistencyProofOfMillion(benchmark::State& state) {
  const std::string& path = ledger_of_size(kMillion);
  Options options;
  options.read_only = true;
  auto ledger = must_open(path, options);
  std::uint64_t old_size = 12345;
  for (auto _ : state) {
    std::vector<Hash> proof;
    old_size = (old_size * 2654435761u + 1) % (kMillion - 1) + 1;
    if (!ledger->consistency_proof(old_size, kMillion - 3, &proof).ok())
      state.SkipWithError("failed");
    benchmark::DoNotOptimize(proof);
  }
}
BENCHMARK(BM_ConsistencyProofOfMillion)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_InclusionProofOfMillionBaselineAllLeaves(benchmark::State& state) {
  const std::string& path = ledger_of_size(kMillion);
  for (auto _ : state) {
    const std::vector<Hash> leaves = all_leaves(path);
    benchmark::DoNotOptimize(merkle::inclusion_proof(777777, {leaves.begin(), leaves.end() - 3}));
  }
}
BENCHMARK(BM_InclusionProofOfMillionBaselineAllLeaves)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

void BM_ExportTilesOfMillion(benchmark::State& state) {
  const std::string& path = ledger_of_size(kMillion);
  Options options = signed_options();
  options.read_only = true;
  auto ledger = must_open(path, options);
  std::vector<StoredCheckpoint> stored;
  if (!ledger->stored_checkpoints(&stored).ok()) std::abort();
  SignedCheckpoint checkpoint;
  if (!parse_signed_checkpoint(stored.back().note, "c", &checkpoint).ok()) std::abort();
  int run = 0;
  for (auto _ : state) {
    const std::string dir = bench_dir() + "/tiles-" + std::to_string(run++);
    tiles::ExportReport report;
    const Status status = tiles::export_tiles(*ledger, checkpoint, dir, &report);
    if (!status.ok()) state.SkipWithError(status.to_string().c_str());
    state.PauseTiming();
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ExportTilesOfMillion)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

void BM_Verify(benchmark::State& state) {
  const std::string& path = ledger_of_size(state.range(0));
  Options options;
  options.read_only = true;
  options.verifier = std::make_shared<note::Verifier>(bench_key()->verifier());
  for (auto _ : state) {
    auto ledger = must_open(path, options);
    const VerifyReport report = ledger->verify();
    if (!report.status.ok()) state.SkipWithError(report.status.to_string().c_str());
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

// A ledger of `size` entries with a checkpoint per entry, as `proofline run` signs
// one per job (issue 24 §1: verify grew with the number of checkpoints). The
// entries are appended in batches and the checkpoints signed and stored beside
// them directly, so that building 10^6 costs one signature each and no fsync.
// $PROOFLINE_BENCH_KEEP_DIR=DIR copies each one built to DIR/per-job-SIZE.db with
// its verifier key beside it (.vkey), for `/usr/bin/time -v proofline verify`.
const std::string& ledger_with_checkpoint_per_entry(std::int64_t size) {
  static std::map<std::int64_t, std::string> built;
  auto it = built.find(size);
  if (it != built.end()) return it->second;
  const std::string path = bench_dir() + "/per-job-" + std::to_string(size) + ".db";
  append_in_batches(*must_open(path, Options()), size, job_verdict);
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) std::abort();
  sqlite3_exec(db, "BEGIN", nullptr, nullptr, nullptr);
  sqlite3_stmt* leaves = nullptr;
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db, "SELECT leaf_hash FROM entries ORDER BY seq", -1, &leaves, nullptr);
  sqlite3_prepare_v2(db, "INSERT INTO checkpoints (size, root, note, time) VALUES (?1, ?2, ?3, ?4)",
                     -1, &insert, nullptr);
  merkle::RootBuilder tree;
  while (sqlite3_step(leaves) == SQLITE_ROW) {
    Hash leaf{};
    std::memcpy(leaf.data(), sqlite3_column_blob(leaves, 0), leaf.size());
    tree.add(leaf);
    const Hash root = tree.root();
    const std::string note = sign_checkpoint(*bench_key(), tree.size(), root);
    sqlite3_bind_int64(insert, 1, static_cast<std::int64_t>(tree.size()));
    sqlite3_bind_blob(insert, 2, root.data(), static_cast<int>(root.size()), SQLITE_STATIC);
    sqlite3_bind_text(insert, 3, note.c_str(), static_cast<int>(note.size()), SQLITE_STATIC);
    sqlite3_bind_text(insert, 4, "2026-12-22T00:00:00.000000Z", -1, SQLITE_STATIC);
    if (sqlite3_step(insert) != SQLITE_DONE) std::abort();
    sqlite3_reset(insert);
  }
  sqlite3_finalize(leaves);
  sqlite3_finalize(insert);
  sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  const char* keep = std::getenv("PROOFLINE_BENCH_KEEP_DIR");
  if (keep != nullptr && *keep != '\0') {
    const std::string copy = std::string(keep) + "/per-job-" + std::to_string(size) + ".db";
    std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
    std::ofstream(copy + ".vkey") << bench_key()->verifier().text() << "\n";
  }
  return built.emplace(size, path).first->second;
}

// verify of a ledger with a checkpoint per entry: Arg 1 checks every checkpoint's
// signature (Options::verify_all_signatures: the cost of every verify before), the
// baseline; Arg 0 the latest, the first and a random sample, every root checked
// against the tree either way. Sizes 10^4 and 10^5 show the growth;
// $PROOFLINE_BENCH_LARGE=1 adds 10^6, and $PROOFLINE_BENCH_VERIFY_SIZES=N,M,...
// (each 1..10^8) replaces them all.
void BM_VerifyCheckpointPerEntry(benchmark::State& state) {
  const std::string& path = ledger_with_checkpoint_per_entry(state.range(0));
  Options options;
  options.read_only = true;
  options.create_if_missing = false;
  options.verifier = std::make_shared<note::Verifier>(bench_key()->verifier());
  options.verify_all_signatures = state.range(1) != 0;
  for (auto _ : state) {
    auto ledger = must_open(path, options);
    const VerifyReport report = ledger->verify(std::nullopt);
    if (!report.status.ok() ||
        report.entries_checked != static_cast<std::uint64_t>(state.range(0)) ||
        report.checkpoints_checked != report.entries_checked) {
      state.SkipWithError(report.status.to_string().c_str());
    }
    state.counters["signatures"] = static_cast<double>(report.signatures_verified);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
void verify_sizes(benchmark::internal::Benchmark* benchmark) {
  std::vector<std::int64_t> sizes = {10000, 100000};
  const char* large = std::getenv("PROOFLINE_BENCH_LARGE");
  if (large != nullptr && std::string(large) == "1") sizes.push_back(1000000);
  if (auto listed = bench::sizes_from_environment("PROOFLINE_BENCH_VERIFY_SIZES", 100000000))
    sizes = std::move(*listed);
  for (std::int64_t size : sizes) {
    for (std::int64_t all : {0, 1}) benchmark->Args({size, all});
  }
}
// CPU time is the process's: verify builds the tree on a second thread.
BENCHMARK(BM_VerifyCheckpointPerEntry)
    ->Apply(verify_sizes)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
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
