#pragma once
// Internal to proofline-confine (launcher_main.cc): the jobs of one Slurm array task,
// run one after another in this one process, each confined on its own (launcher.h)
// and each committed to the spool on its own, in the layout of
// src/orchestrator/spool.h: results/.KEY.SLURMID/ is filled with stdout, stderr,
// exit_status, start_ns, end_ns, host, slurm_job_id, timeout_ms and confinement,
// then renamed to results/KEY. A job's time limit (SIGTERM to its process group,
// SIGKILL kill_grace_ms later; exit status 124 or 137, as coreutils timeout gives)
// and its failure stay that job's; the others still run. One process per task
// instead of one per job: the system part of the views is computed once per task.

#include <cstddef>
#include <string>

namespace proofline::sandbox {

struct BatchTask {
  std::string spool;      // absolute
  std::string manifest;   // one inputs_key per line
  std::size_t first = 1;  // manifest lines first..last (1-based, last clamped to the file)
  std::size_t last = 1;
  long long timeout_ms = 0;  // per job; 0: none
  long long kill_grace_ms = 0;
};

/// Runs the task's jobs. Returns 0 when each got its result (whatever the agents
/// did), 1 with a line on stderr when the manifest or the spool is broken, and 143
/// when this process was signalled (SIGTERM, SIGINT, SIGHUP: scancel): the running
/// agent gets the signal, and nothing is committed for its job or any later one.
int run_batch_task(const BatchTask& task);

}  // namespace proofline::sandbox
