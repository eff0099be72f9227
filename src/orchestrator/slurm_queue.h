#pragma once
// The states of a run's Slurm array tasks, as squeue and sacct print them
// (slurm_executor.h). Parsing only: the executor runs the programs.
//
// A task is named by its array's job id and its index ("1215_3" in Slurm's own
// notation). squeue --array prints one line per task, pending ones included; sacct
// prints a pending array's unstarted tasks on one line with an index range
// ("1215_[4-9,12%2]"), which is expanded here.

#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace proofline::orchestrator {

/// (array job id, task index).
using TaskId = std::pair<std::int64_t, int>;

/// "1215_3".
std::string task_text(const TaskId& task);

struct TaskState {
  std::string state;   // PENDING, RUNNING, COMPLETED, CANCELLED, NODE_FAIL, ...
  std::string reason;  // squeue %r, sacct Reason ("" when not given)
  std::string name;    // the job name
};
using TaskStates = std::map<TaskId, TaskState>;

/// The squeue arguments whose output parse_squeue() reads: every job of ours Slurm
/// still remembers (finished ones for MinJobAge), one line per array task.
/// (`squeue --jobs` is not used: it fails outright when every id has been purged.)
inline constexpr const char* kSqueueArguments[] = {"--noheader", "--me", "--states=all", "--array",
                                                   "--format=%F|%K|%T|%r|%j"};

/// Parses squeue output in the format above ("ARRAY_ID|INDEX|STATE|REASON|NAME" per
/// line). Lines that are not array tasks (a plain job prints INDEX "N/A") are left
/// out.
TaskStates parse_squeue(const std::string& text);

/// The sacct format parse_sacct() reads, for sacct --noheader --parsable2
/// --allocations --jobs=ID,... --format=THIS.
inline constexpr const char* kSacctFormat = "JobID,State,Reason,JobName";

/// Parses sacct output in that format ("JOBID|STATE|REASON|NAME" per line), where
/// JOBID is "A_I" or "A_[RANGES]" (RANGES: "I" or "I-J", comma-separated, an optional
/// "%N" throttle after them) and STATE may carry a suffix ("CANCELLED by 0": the
/// first word is kept). Lines that are not array tasks are left out.
TaskStates parse_sacct(const std::string& text);

/// Whether a job in `state` may still run or is running.
bool is_active_state(const std::string& state);

/// NODE_FAIL, BOOT_FAIL, PREEMPTED: the job died with its node, not of itself.
bool is_node_failure_state(const std::string& state);

}  // namespace proofline::orchestrator
