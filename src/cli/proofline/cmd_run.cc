// proofline run [CLAIM...|--all]: run every agent of registered claims, judge what
// they report with the frozen rules and append one verdict per job to the ledger.
// Without claim ids it runs every registered claim, and only jobs with work to do
// run (as `make` or `dvc repro`): a job whose exact inputs have a verdict is skipped.
// `--dry-run` (-n) prints the jobs it would launch and why, and records nothing.
//
// Exit status: 0 when every job has a verdict (CONFIRMED, BROKEN or INCONCLUSIVE
// alike: a BROKEN claim is a result, not a failure); 1 when a job ended in ERROR
// (the claim stays INCOMPLETE until a rerun succeeds); 2 for bad input; 128 + the
// signal number after SIGINT, SIGTERM or SIGHUP.
#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "src/claims/claim_registry.h"
#include "src/claims/plan.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/cli/proofline/run_flags.h"
#include "src/common/error.h"
#include "src/common/nearest_word.h"
#include "src/common/terminal_text.h"
#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "src/orchestrator/run_plan.h"
#include "src/orchestrator/runner.h"
#include "src/orchestrator/slurm_executor.h"
#include "src/report/synthesis_input.h"

namespace proofline::cli {
namespace {

using nlohmann::json;

struct RunArgs {
  std::vector<std::string> claims;
  bool all = false;
  RunFlags flags;
  bool force = false;
  bool allow_stale_agents = false;
  std::string ledger;
  std::string workdir;
  bool json = false;
  bool dry_run = false;
  std::string record_errors = "yes";
  std::string executor = "local";
  std::string partition;
  std::string spool;
  std::vector<std::string> sbatch_args;
  std::size_t jobs_per_task = 1;
};

std::string job_label(const claims::Job& job) {
  return job.claim_id + " v" + std::to_string(job.claim_version) + " " + job.roster_label() + " (" +
         visible_text(job.agent.agent) + ")";
}

// The fields that name a job in --json output.
json job_json(const claims::Job& job) {
  return {{"claim_id", job.claim_id},
          {"claim_version", job.claim_version},
          {"job", job.roster_label()},
          {"agent", job.agent.agent},
          {"inputs_key", job.inputs_key}};
}

std::vector<claims::RegisteredClaim> selected_claims(claims::ClaimRegistry& registry,
                                                     const RunArgs& args) {
  if (args.all || args.claims.empty()) return registry.all();
  std::vector<claims::RegisteredClaim> claims;
  for (const std::string& id : args.claims) {
    auto claim = registry.find(id);
    if (!claim) {
      std::string known;
      for (const auto& registered : registry.all())
        known += (known.empty() ? "" : ", ") + registered.id;
      std::vector<std::string> ids;
      for (const auto& registered : registry.all()) ids.push_back(registered.id);
      throw InputError("run: expected a registered claim id, found \"" + id + "\" (registered: " +
                       (known.empty() ? "none" : known) + ")" + did_you_mean(id, ids));
    }
    claims.push_back(std::move(*claim));
  }
  return claims;
}

// Removes the run directory if planning fails before the runner owns it.
struct RunDirectoryGuard {
  std::string path;
  bool keep;
  bool armed = true;
  ~RunDirectoryGuard() {
    if (armed && !keep) {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  }
};

const char* stop_signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGHUP ? "SIGHUP" : "SIGTERM";
}

// Why a job would run, from the verdicts already recorded for its claim: "new" (none
// for its role and roster place), "stale" (one for other inputs or another version),
// "failed" (only ERRORs for these exact inputs), "forced"; or empty when it is up to
// date (a verdict other than ERROR for these inputs) and would be skipped.
struct DryRunJob {
  std::string why;
  std::string detail;
};

DryRunJob dry_run_job(const claims::Job& job, const std::vector<report::RecordedVerdict>& verdicts,
                      bool force) {
  const report::RecordedVerdict* same_inputs = nullptr;
  const report::RecordedVerdict* measured = nullptr;
  const report::RecordedVerdict* same_place = nullptr;
  for (const report::RecordedVerdict& verdict : verdicts) {
    const claims::VerdictRecord& record = verdict.record;
    if (record.role != job.role || record.roster_index != job.roster_index) continue;
    same_place = &verdict;
    if (record.claim_version != job.claim_version || record.inputs_key != job.inputs_key) continue;
    same_inputs = &verdict;
    if (record.verdict != claims::Verdict::kError) measured = &verdict;
  }
  if (!job.problem.empty()) return {"error", job.problem};
  if (measured) {
    const std::string recorded = std::string(claims::to_string(measured->record.verdict)) +
                                 " (ledger entry " + std::to_string(measured->seq) + ")";
    if (force) return {"forced", "repeats " + recorded};
    return {"", "up to date: " + recorded};
  }
  if (same_inputs) {
    return {"failed", "its last run was an ERROR (ledger entry " +
                          std::to_string(same_inputs->seq) + "): " + same_inputs->record.reason};
  }
  if (same_place) {
    const claims::VerdictRecord& record = same_place->record;
    return {"stale", "its verdict " + std::string(claims::to_string(record.verdict)) +
                         " (ledger entry " + std::to_string(same_place->seq) + ") was for " +
                         (record.claim_version != job.claim_version
                              ? "version " + std::to_string(record.claim_version)
                              : std::string("other inputs (agent, model or params changed)"))};
  }
  return {"new", "no verdict yet"};
}

// --dry-run: plans as `run` does, prints each job and why it would (or would not)
// run, and writes nothing: the ledger is opened read-only and never created.
void dry_run(const RunArgs& args, const std::string& ledger_path) {
  std::unique_ptr<ledger::Ledger> ledger = open_existing(ledger_path);
  claims::ClaimRegistry registry(*ledger);
  const std::vector<claims::RegisteredClaim> registered = selected_claims(registry, args);
  RunDirectoryGuard run_directory{orchestrator::make_run_directory(""), false};
  const orchestrator::PlannedRun planned =
      orchestrator::plan_registered_claims(registered, run_directory.path, /*lenient=*/true);
  const report::LedgerContents contents = report::read_ledger_contents(*ledger);
  json jobs = json::array();
  std::map<std::string, int> counts;
  int up_to_date = 0;
  for (const orchestrator::ClaimJobs& claim : planned.work) {
    const std::vector<report::RecordedVerdict> verdicts =
        report::verdicts_of(contents, claim.claim.id);
    for (const claims::Job& job : claim.jobs) {
      const DryRunJob decision = dry_run_job(job, verdicts, args.force);
      decision.why.empty() ? ++up_to_date : ++counts[decision.why];
      if (args.json) {
        json entry = job_json(job);
        entry["would_run"] = !decision.why.empty();
        entry["why"] = decision.why.empty() ? "up to date" : decision.why;
        entry["detail"] = decision.detail;
        jobs.push_back(std::move(entry));
        continue;
      }
      if (decision.why.empty()) {
        std::cout << "skip " << job_label(job) << ": " << visible_text(decision.detail) << "\n";
      } else {
        std::cout << "would run " << job_label(job) << ": " << decision.why << ", "
                  << visible_text(decision.detail) << "\n";
      }
    }
  }
  for (const auto& stale : planned.stale_agents) {
    std::cout << "would refuse (unless --allow-stale-agents): " << visible_text(stale.message())
              << "\n";
  }
  for (const auto& [id, why] : planned.not_planned)
    std::cout << "not run: " << id << ": " << visible_text(why) << "\n";
  int would_run = 0;
  for (const auto& [why, count] : counts) would_run += count;
  if (args.json) {
    std::cout << json({{"dry_run", true},
                       {"jobs", jobs},
                       {"would_run", would_run},
                       {"up_to_date", up_to_date},
                       {"recorded", 0}})
                     .dump(2)
              << "\n";
    return;
  }
  std::string parts;
  for (const auto& [why, count] : counts)
    parts += (parts.empty() ? "" : ", ") + std::to_string(count) + " " + why;
  std::cout << "dry run: " << count_text(static_cast<std::size_t>(would_run), "job") << " would run"
            << (parts.empty() ? "" : " (" + parts + ")") << ", " << up_to_date
            << " up to date; nothing recorded\n";
}

int run_run(const RunArgs& args) {
  if (args.all && !args.claims.empty())
    throw InputError("run: expected claim ids or --all, not both");
  const LedgerLocation location = locate_ledger(args.ledger);
  if (args.dry_run) {
    dry_run(args, location.path);
    return 0;
  }

  ledger::Options ledger_options;
  ledger_options.create_if_missing = false;
  const std::string& ledger_path = location.path;
  say_which_ledger(location);
  std::unique_ptr<ledger::Ledger> ledger =
      open_for_append(ledger_path, args.flags.key, ledger_options);
  claims::ClaimRegistry registry(*ledger);
  const std::vector<claims::RegisteredClaim> registered = selected_claims(registry, args);
  if (registered.empty()) {
    std::cout << "no claims registered: nothing to run\n";
    return 0;
  }

  const bool on_slurm = args.executor == "slurm";
  orchestrator::SlurmOptions slurm;
  slurm.partition = args.partition;
  slurm.spool_directory = args.spool;
  slurm.sbatch_arguments = args.sbatch_args;
  slurm.jobs_per_task = args.jobs_per_task;
  // Slurm must answer before anything is planned, written or submitted.
  if (on_slurm) orchestrator::check_slurm(slurm.partition);
  // On Slurm the run directory (where the default model is written) must be on the
  // shared file system: it is SPOOL/run, and it is kept.
  RunDirectoryGuard run_directory{on_slurm ? orchestrator::slurm_run_directory(slurm)
                                           : orchestrator::make_run_directory(args.workdir),
                                  on_slurm || !args.workdir.empty()};
  // A job whose agent or model has gone since registration is an ERROR of its own
  // (Job::problem), not the end of everyone's run.
  orchestrator::PlannedRun planned =
      orchestrator::plan_registered_claims(registered, run_directory.path, /*lenient=*/true);
  // An agent moved or changed since registration is refused before anything runs;
  // with --allow-stale-agents its verdicts record the path and hash that really ran.
  if (!planned.stale_agents.empty() && !args.allow_stale_agents)
    throw InputError(orchestrator::stale_agents_refusal(planned.stale_agents));
  for (const auto& stale : planned.stale_agents)
    std::cerr << "proofline: running a stale agent (--allow-stale-agents): " << stale.message()
              << "\n";
  for (const auto& unrecorded : planned.unrecorded_agents)
    std::cerr << "proofline: " << unrecorded.message() << "\n";
  for (const auto& [id, why] : planned.not_planned)
    std::cerr << "proofline: " << id << ": not run: " << why << "\n";
  const bool claim_skipped = !planned.not_planned.empty();
  const std::vector<orchestrator::ClaimJobs>& work = planned.work;

  orchestrator::RunOptions options;
  // The signing key, wherever --key or $PROOFLINE_KEY puts it, is out of every agent's reach.
  apply_run_flags(args.flags, ledger_path, &options);
  options.force = args.force;
  options.record_errors = args.record_errors == "yes";
  options.run_directory = run_directory.path;
  options.keep_run_directory = run_directory.keep;
  options.progress = !args.json && stderr_is_terminal();
  json job_list = json::array();
  options.on_job = [&](const claims::Job& job, const claims::VerdictRecord& record, bool skipped) {
    if (args.json) {
      json entry = job_json(job);
      entry["skipped"] = skipped;
      entry["verdict"] = claims::to_string(record.verdict);
      entry["reason"] = record.reason;
      job_list.push_back(std::move(entry));
      return;
    }
    if (skipped) {
      std::cout << job_label(job) << ": skipped, " << claims::to_string(record.verdict) << " "
                << visible_text(record.reason) << "\n";
    } else {
      const bool unrecorded = record.verdict == claims::Verdict::kError && !options.record_errors;
      std::cout << job_label(job) << ": " << claims::to_string(record.verdict)
                << (unrecorded ? " (not recorded: --record-errors=no)" : "") << ": "
                << visible_text(record.reason) << "\n";
    }
    std::cout.flush();
  };
  run_directory.armed = false;  // the runner removes it now
  const orchestrator::RunSummary summary =
      on_slurm ? orchestrator::run_jobs_on_slurm(work, *ledger, options, slurm)
               : orchestrator::run_jobs(work, *ledger, options);
  const double seconds = std::chrono::duration<double>(summary.elapsed).count();

  if (args.json) {
    std::cout << json({{"jobs", job_list},
                       {"planned", summary.planned},
                       {"skipped", summary.skipped},
                       {"recorded", summary.recorded},
                       {"errors", summary.errors},
                       {"unrecorded_errors", summary.unrecorded_errors},
                       {"not_run", summary.not_run},
                       {"interrupted", summary.interrupted},
                       {"elapsed_seconds", seconds}})
                     .dump(2)
              << "\n";
  } else {
    std::cout << "ran " << summary.recorded << " job" << (summary.recorded == 1 ? "" : "s") << " ("
              << summary.errors << " ERROR"
              << (summary.unrecorded_errors
                      ? ", " + std::to_string(summary.unrecorded_errors) + " not recorded"
                      : "")
              << "), skipped " << summary.skipped << ", in " << seconds_text(seconds) << "\n";
  }
  if (summary.interrupted && on_slurm) {
    std::cerr << "proofline: run interrupted by " << stop_signal_name(summary.signal) << ": "
              << summary.not_run << " batch jobs keep running in Slurm; the " << summary.recorded
              << " verdicts recorded stay, and running the same command again ingests the "
                 "results they leave in the spool\n";
    return 128 + summary.signal;
  }
  if (summary.interrupted) {
    std::cerr << "proofline: run interrupted by " << stop_signal_name(summary.signal)
              << ": running agents killed, " << summary.not_run << " jobs not recorded; the "
              << summary.recorded
              << " verdicts recorded stay, and running the same command again completes the rest\n";
    return 128 + summary.signal;
  }
  return summary.errors > 0 || claim_skipped ? kExitNegative : 0;
}

void add_run(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* command = app.add_subcommand(
      "run",
      "Run the agents of registered claims that have work to do and record one verdict per job "
      "(exit 1 if a job ended in ERROR)");
  command->add_option("CLAIM", args->claims,
                      "Ids of registered claims (latest version; default: every claim)");
  command->add_flag("--all", args->all, "Run every registered claim (the default)");
  command->add_flag("-n,--dry-run", args->dry_run,
                    "Print the jobs that would run and why (new, stale, failed, forced); run "
                    "and record nothing");
  command
      ->add_option("--record-errors", args->record_errors,
                   "yes (default): an agent failure is recorded as an ERROR verdict; no: it is "
                   "only printed, for a development loop")
      ->transform(CLI::IsMember({"yes", "no"}, CLI::ignore_case));
  add_run_flags(*command, &args->flags);
  command->add_flag("--force", args->force, "Run jobs whose exact inputs already have a verdict");
  command->add_flag("--allow-stale-agents", args->allow_stale_agents,
                    "Run agents moved, changed or missing since registration (refused otherwise; "
                    "each verdict records the agent path and SHA-256 that ran)");
  add_ledger_option(*command, &args->ledger);
  command->add_option("--workdir", args->workdir,
                      "Keep the job directories under this directory (default: a temporary "
                      "directory, removed after the run)");
  command->add_flag("--json", args->json, "Machine-readable output");
  command
      ->add_option("--executor", args->executor,
                   "Where agents run: local (a process pool, default) or slurm (sbatch)")
      ->check(CLI::IsMember({"local", "slurm"}));
  command->add_option("--partition", args->partition,
                      "Slurm partition (default: the cluster's default)");
  command->add_option("--spool", args->spool,
                      "Slurm spool directory, on a file system the compute nodes share "
                      "(default: ./proofline-spool)");
  command
      ->add_option("--sbatch-arg", args->sbatch_args,
                   "Extra sbatch option, repeatable; write --sbatch-arg=--account=NAME")
      ->allow_extra_args(false);
  command
      ->add_option("--jobs-per-task", args->jobs_per_task,
                   "Slurm: jobs one array task runs one after another, each confined and "
                   "judged on its own (default 1); for many cheap jobs")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  set_run(*command, [args] { return run_run(*args); });
}

const CommandRegistration kRegistration("proofline", 30, add_run);

}  // namespace
}  // namespace proofline::cli
