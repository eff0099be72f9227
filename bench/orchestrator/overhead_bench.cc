// Orchestration overhead per job: spawn + validate + evaluate + append (issue 6:
// ≤ 5 ms; issue 21: confined orchestration ≤ 6 ms a job; issue 24 §2: confined wall
// time per trivial job ≤ 1.5x the bare loop), against the baseline of a bare
// posix_spawn + read + waitpid of the same trivial agent. The overhead is
// BM_RunJobs's time per job minus BM_BareSpawn's; BM_RunJobs/confined:0 is the same
// run with the agents unconfined, so the difference is what confinement costs;
// BM_SpawnConfined against BM_BareSpawn is the confined launch alone, and
// BM_SpawnBubblewrap the same kind of view through Debian's bwrap.
//
//   build/bin/orchestrator_overhead_bench
// BM_RunJobs/jobs:N/confined:C/parallel:J runs N jobs per iteration at --jobs J: its
// time / N is the time per job (also 1 / items_per_second); $PROOFLINE_BENCH_JOBS adds
// other N (register_other_sizes). With J > 1 each iteration also times the bare loop
// run on J threads side by side (bare_side_by_side_ms_per_job): how much this machine
// gains from overlapping launches at all.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "bench/sizes_from_environment.h"
#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "src/claims/verdict_key.h"
#include "src/common/json_file.h"
#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/models/default_model.h"
#include "src/orchestrator/judge.h"
#include "src/orchestrator/process.h"
#include "src/orchestrator/run_plan.h"
#include "src/orchestrator/runner.h"
#include "src/sandbox/job_view.h"
#include "src/sandbox/sandbox.h"

extern char** environ;

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kAgent = std::string(PROOFLINE_BIN_DIR) + "/bench_trivial_agent";

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string scratch_directory() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/proofline-bench-XXXXXX";
  return ::mkdtemp(pattern.data()) ? pattern : std::string("/tmp");
}

// posix_spawn + read until end of file + waitpid: returns the wait status; `out`
// gets what the child printed.
int spawn_and_read(const std::string& path, char* const* argv, std::string* out) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, path.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buffer, sizeof buffer)) > 0) out->append(buffer, n);
  ::close(fds[0]);
  int status = -1;
  if (spawned == 0) ::waitpid(pid, &status, 0);
  return status;
}

// User + system CPU of every child reaped so far, in milliseconds.
double children_cpu_ms() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec / 1e3; };
  return ms(usage.ru_utime) + ms(usage.ru_stime);
}

// Baseline: what any launcher pays for the agent itself.
void BM_BareSpawn(benchmark::State& state) {
  char* argv[] = {const_cast<char*>(kAgent.c_str()), nullptr};
  const double cpu_start = children_cpu_ms();
  for (auto _ : state) {
    std::string out;
    if (spawn_and_read(kAgent, argv, &out) != 0) state.SkipWithError("posix_spawn");
  }
  state.counters["child_cpu_ms"] = (children_cpu_ms() - cpu_start) / state.iterations();
}
BENCHMARK(BM_BareSpawn)->Unit(benchmark::kMillisecond)->UseRealTime();

// The confined launch alone: what spawn_confined() adds to a bare spawn (user, PID,
// mount, IPC and UTS namespaces, the reaper, the allowlisted view assembled on a tmpfs
// with the sealed copy of the agent bound over its path, /proc, the work tmpfs,
// pivot_root, Landlock, seccomp, limits), the system part of the view computed once
// and its /etc held on the host, as a run does.
void BM_SpawnConfined(benchmark::State& state) {
  if (!sandbox::probe().usable()) {
    state.SkipWithError(sandbox::probe().problem.c_str());
    return;
  }
  const std::string directory = scratch_directory();
  fs::create_directories(directory + "/view");
  std::vector<std::string> protect = ledger_protected_paths(directory + "/ledger.db");
  protect.push_back(directory);
  std::vector<sandbox::ViewEntry> system;
  std::string error;
  fs::create_directory(directory + "/etc");
  if (!sandbox::held_on_host(sandbox::system_view(protect), "/etc", directory + "/etc", &system,
                             &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const std::string agent_bytes = read_file_bytes(kAgent);
  const std::string job_text = "{}\n";
  const std::vector<sandbox::ViewEntry> folder = sandbox::agent_folder_view(kAgent, false, protect);
  sandbox::JobView view;
  view.job_directory = directory + "/job";
  view.agent_path = kAgent;
  view.agent_bytes = &agent_bytes;
  view.agent_folder = &folder;
  view.files = {{"job.json", &job_text}};
  sandbox::Policy policy;
  policy.staging = directory + "/view";
  policy.fixed = &system;
  policy.entries = sandbox::job_entries(view);
  policy.work = sandbox::work_of(view);
  sandbox::SpawnRequest request;
  request.executable = kAgent;
  request.exec_file = sandbox::exec_file_of(view);
  request.argv = {kAgent};
  request.environment = sandbox::allowlisted_environment(policy.work);
  request.policy = &policy;
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  char buffer[4096];
  std::chrono::steady_clock::duration teardown{};
  const double cpu_start = children_cpu_ms();
  for (auto _ : state) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) state.SkipWithError("pipe");
    request.stdin_fd = null_fd;
    request.stdout_fd = request.stderr_fd = fds[1];
    int status_fd = -1;
    const pid_t pid = sandbox::spawn_confined(request, &status_fd, &error);
    ::close(fds[1]);
    if (pid < 0) {
      state.SkipWithError(error.c_str());
      break;
    }
    while (::read(fds[0], buffer, sizeof buffer) > 0) {
    }
    ::close(fds[0]);
    // The agent's exit is handed over before the reaper's own exit (the namespaces'
    // teardown), which a run no longer waits for: that part is timed apart.
    struct pollfd handed {
      status_fd, POLLIN, 0
    };
    ::poll(&handed, 1, -1);
    const auto handed_over = std::chrono::steady_clock::now();
    int status = 0;
    ::waitpid(pid, &status, 0);
    teardown += std::chrono::steady_clock::now() - handed_over;
    ::close(status_fd);
  }
  ::close(null_fd);
  std::size_t mounts = 0;
  const std::vector<sandbox::ViewEntry>* parts[] = {&system, &policy.entries};
  for (const std::vector<sandbox::ViewEntry>* part : parts)
    for (const sandbox::ViewEntry& entry : *part)
      mounts += entry.kind == sandbox::ViewEntry::Kind::kBind ||
                entry.kind == sandbox::ViewEntry::Kind::kDevice ||
                entry.kind == sandbox::ViewEntry::Kind::kOver;
  state.counters["child_cpu_ms"] = (children_cpu_ms() - cpu_start) / state.iterations();
  state.counters["view_entries"] = static_cast<double>(system.size() + policy.entries.size());
  state.counters["view_mounts"] = static_cast<double>(mounts);
  state.counters["teardown_ms"] =
      std::chrono::duration<double, std::milli>(teardown).count() / state.iterations();
  fs::remove_all(directory);
}
BENCHMARK(BM_SpawnConfined)->Unit(benchmark::kMillisecond)->UseRealTime();

// Debian's bubblewrap giving the agent the same kind of view (system directories
// read-only, the agent's folder read-only, a fresh /proc and /dev, a work tmpfs, new
// user, PID, IPC and UTS namespaces, no capabilities): the field's tool, as a helper
// process per job. Skipped when bwrap is not installed.
void BM_SpawnBubblewrap(benchmark::State& state) {
  const std::string bwrap = "/usr/bin/bwrap";
  if (::access(bwrap.c_str(), X_OK) != 0) {
    state.SkipWithError("bwrap is not installed (scripts/bootstrap installs it)");
    return;
  }
  const std::string agent = fs::absolute(kAgent).lexically_normal().string();
  const std::string folder = fs::path(agent).parent_path().string();
  std::vector<std::string> args = {bwrap,           "--unshare-user", "--unshare-pid",
                                   "--unshare-ipc", "--unshare-uts",  "--die-with-parent",
                                   "--new-session", "--cap-drop",     "ALL",
                                   "--ro-bind",     "/usr",           "/usr"};
  for (const char* dir : {"/bin", "/sbin", "/lib", "/lib32", "/lib64"}) {
    std::error_code error;
    if (fs::is_symlink(dir, error)) {
      args.insert(args.end(), {"--symlink", fs::read_symlink(dir).string(), dir});
    } else if (fs::exists(dir, error)) {
      args.insert(args.end(), {"--ro-bind", dir, dir});
    }
  }
  for (const char* etc : {"/etc/ld.so.cache", "/etc/passwd", "/etc/group"})
    args.insert(args.end(), {"--ro-bind", etc, etc});
  args.insert(args.end(), {"--ro-bind", folder, folder, "--dev", "/dev", "--proc", "/proc",
                           "--size", "1073741824", "--tmpfs", "/.proofline-work", "--chdir",
                           "/.proofline-work", "--clearenv", agent});
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  for (auto _ : state) {
    std::string out;
    if (spawn_and_read(bwrap, argv.data(), &out) != 0 || out.empty()) {
      state.SkipWithError("bwrap did not run the agent");
      break;
    }
  }
}
BENCHMARK(BM_SpawnBubblewrap)->Unit(benchmark::kMillisecond)->UseRealTime();

// The process layer alone: own process group, fresh cwd, pidfd poll loop, limits.
void BM_RunProcess(benchmark::State& state) {
  const std::string directory = scratch_directory();
  ProcessSpec spec;
  spec.executable = kAgent;
  spec.arguments = {"--job", directory + "/job.json"};
  spec.working_directory = directory;
  spec.timeout = std::chrono::seconds(10);
  for (auto _ : state) benchmark::DoNotOptimize(run_process(spec));
  fs::remove_all(directory);
}
BENCHMARK(BM_RunProcess)->Unit(benchmark::kMillisecond)->UseRealTime();

// Validate + evaluate only, on the agent's output (no process).
void BM_JudgeToyResult(benchmark::State& state) {
  const rules::MetricDeclarations declared{{"y", rules::MetricKind::kSeries}};
  const rules::Rule rule =
      rules::Rule::compile({{{"gain", "last(y) / first(y)"}}, "gain >= 2", "gain < 2"}, declared);
  JudgeContext context;
  context.rule = &rule;
  context.declared = &declared;
  ProcessResult run;
  run.exit_code = 0;
  run.stdout_text =
      R"({"protocol": 1, "agent": {"name": "toy", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}, "checks": []})";
  for (auto _ : state) benchmark::DoNotOptimize(judge_run(context, run, claims::VerdictRecord()));
}
BENCHMARK(BM_JudgeToyResult)->Unit(benchmark::kMicrosecond);

// One verdict entry appended (its own BEGIN IMMEDIATE transaction, synchronous=FULL).
void BM_AppendVerdict(benchmark::State& state) {
  const std::string directory = scratch_directory();
  std::unique_ptr<ledger::Ledger> ledger;
  if (!ledger::Ledger::open(directory + "/ledger.db", ledger::Options(), &ledger).ok())
    state.SkipWithError("cannot open the ledger");
  claims::VerdictRecord record;
  record.verdict = claims::Verdict::kConfirmed;
  record.metrics = json::parse(R"({"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}})");
  ledger::NewEntry entry = claims::verdict_entry("bench", record);
  std::uint64_t seq = 0;
  std::int64_t job = 0;
  for (auto _ : state) {
    // Each a different job: the schema allows one decisive verdict per job.
    entry.payload["inputs_key"] = std::to_string(job++);
    entry.unique_key = claims::verdict_unique_key(entry.payload);
    if (!ledger->append(entry, &seq).ok()) state.SkipWithError("append failed");
  }
  ledger.reset();
  fs::remove_all(directory);
}
BENCHMARK(BM_AppendVerdict)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole job path: job directory and job.json, spawn, validate, evaluate, and
// one ledger append (BEGIN IMMEDIATE, synchronous=FULL) per job; `--jobs 1` so
// the jobs run one after another and the time per job is the latency. Each
// iteration also times a bare posix_spawn loop of as many jobs (outside the
// benchmark's time): ratio_to_bare is the run's wall time over that loop's, under
// the same load (issue 24 §2: <= 1.5 confined). Confined, the run prepares each job's
// view while the previous agent runs (local_executor.h), as `proofline run` does.
void BM_RunJobs(benchmark::State& state) {
  const int jobs_per_run = static_cast<int>(state.range(0));
  const bool confined = state.range(1) != 0;
  const int parallel = static_cast<int>(state.range(2));
  const std::string directory = scratch_directory();
  // The shipped toy claim, its roster replaced by the trivial agent.
  json document = read_json_file(std::string(PROOFLINE_SOURCE_DIR) + "/claims/toy-growth.json");
  document["rebuilds"] = json::array();
  for (int i = 0; i < jobs_per_run; ++i)
    document["rebuilds"].push_back({{"agent", "./bench_trivial_agent"}, {"params", {{"i", i}}}});
  const claims::Claim claim = claims::claim_from_document(
      document, std::string(PROOFLINE_BIN_DIR) + "/bench.json", PROOFLINE_BIN_DIR);
  std::unique_ptr<ledger::Ledger> ledger;
  if (!ledger::Ledger::open(directory + "/ledger.db", ledger::Options(), &ledger).ok())
    state.SkipWithError("cannot open the ledger");
  // Each iteration has its own run directory, so the planned model is this file,
  // which each job copies at launch.
  claims::PlanOptions plan = plan_options_for_run(directory);
  plan.use_default_agent_directories = false;
  const std::vector<ClaimJobs> work{{claim, claims::plan_jobs(claim, 1, plan)}};
  RunOptions options;
  options.jobs = parallel;
  options.force = true;
  options.timeout = std::chrono::seconds(10);
  options.confine = confined;
  options.protected_paths = ledger_protected_paths(directory + "/ledger.db");
  // The baseline in the same iteration, under the same load: a bare posix_spawn loop
  // of as many runs of the same agent (not counted in the benchmark's own time).
  char* argv[] = {const_cast<char*>(kAgent.c_str()), nullptr};
  using Clock = std::chrono::steady_clock;
  Clock::duration bare{}, whole{};
  // CPU of the children (agents, reapers and their namespaces' teardown), which a
  // loaded machine does not inflate the way it does wall time.
  double bare_cpu = 0, whole_cpu = 0;
  // With parallel > 1, a second baseline: the same bare spawns on `parallel` threads
  // at once, which shows how much the machine gains from running launches side by
  // side at all (it is not counted in the ratio the goal is about).
  Clock::duration bare_side_by_side{};
  int serial = 0;
  for (auto _ : state) {
    state.PauseTiming();
    // First, so that the run follows the serial loop as it does at -j 1.
    if (parallel > 1) {
      const Clock::time_point side_start = Clock::now();
      std::atomic<int> failed{0};
      std::vector<std::thread> threads;
      for (int t = 0; t < parallel; ++t)
        threads.emplace_back([&, t]() {
          for (int i = t; i < jobs_per_run; i += parallel) {
            std::string out;
            if (spawn_and_read(kAgent, argv, &out) != 0) ++failed;
          }
        });
      for (std::thread& thread : threads) thread.join();
      bare_side_by_side += Clock::now() - side_start;
      if (failed != 0) state.SkipWithError("posix_spawn");
    }
    const Clock::time_point bare_start = Clock::now();
    const double bare_cpu_start = children_cpu_ms();
    for (int i = 0; i < jobs_per_run; ++i) {
      std::string out;
      if (spawn_and_read(kAgent, argv, &out) != 0) state.SkipWithError("posix_spawn");
    }
    bare += Clock::now() - bare_start;
    bare_cpu += children_cpu_ms() - bare_cpu_start;
    state.ResumeTiming();
    const Clock::time_point start = Clock::now();
    const double cpu_start = children_cpu_ms();
    options.run_directory = directory + "/run" + std::to_string(++serial);
    fs::create_directory(options.run_directory);
    const RunSummary summary = run_jobs(work, *ledger, options);
    whole += Clock::now() - start;
    whole_cpu += children_cpu_ms() - cpu_start;
    if (summary.recorded != static_cast<std::size_t>(jobs_per_run))
      state.SkipWithError("a job was not recorded");
    if (summary.errors != 0) state.SkipWithError("a job ended in ERROR");
  }
  state.SetItemsProcessed(state.iterations() * jobs_per_run);
  const double jobs = static_cast<double>(state.iterations()) * jobs_per_run;
  const auto ms = [](Clock::duration d) {
    return std::chrono::duration<double, std::milli>(d).count();
  };
  state.counters["ms_per_job"] = ms(whole) / jobs;
  state.counters["bare_ms_per_job"] = ms(bare) / jobs;
  state.counters["ratio_to_bare"] = ms(whole) / ms(bare);
  state.counters["child_cpu_ms_per_job"] = whole_cpu / jobs;
  if (parallel > 1) {
    state.counters["bare_side_by_side_ms_per_job"] = ms(bare_side_by_side) / jobs;
    state.counters["ratio_to_side_by_side_bare"] = ms(whole) / ms(bare_side_by_side);
  }
  state.counters["bare_child_cpu_ms_per_job"] = bare_cpu / jobs;
  ledger.reset();
  fs::remove_all(directory);
}
BENCHMARK(BM_RunJobs)
    ->ArgNames({"jobs", "confined", "parallel"})
    ->Args({20, 1, 1})
    ->Args({20, 0, 1})
    ->Args({20, 1, 2})
    ->Args({20, 0, 2})
    ->Args({300, 1, 1})
    ->Args({300, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// $PROOFLINE_BENCH_JOBS, a comma-separated list of job counts (say "1,2000"), adds
// BM_RunJobs rows of those sizes, confined and not, at -j 1 and -j 2.
void register_other_sizes() {
  const auto sizes = bench::sizes_from_environment("PROOFLINE_BENCH_JOBS", 1000000);
  if (!sizes) return;
  for (const std::int64_t jobs : *sizes)
    for (const int confined : {1, 0})
      for (const int parallel : {1, 2})
        benchmark::RegisterBenchmark("BM_RunJobs", BM_RunJobs)
            ->ArgNames({"jobs", "confined", "parallel"})
            ->Args({jobs, confined, parallel})
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
}

}  // namespace
}  // namespace proofline::orchestrator

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  proofline::orchestrator::register_other_sizes();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
