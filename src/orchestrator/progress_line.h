#pragma once
// A run's progress, one line on stderr redrawn in place, for both executors
// (runner.h, slurm_executor.h): "[3/18] 2 running, 0 failed, 1.4s elapsed".

#include <chrono>
#include <cstddef>
#include <string>

namespace proofline::orchestrator {

class ProgressLine {
 public:
  /// `active_label` says where the unfinished jobs are ("running", "in Slurm").
  /// A disabled line prints nothing.
  ProgressLine(bool enabled, std::size_t total, std::string active_label);

  /// Redraws the line: `done` of the total recorded, `active` unfinished, `failed`
  /// of them ERROR.
  void update(std::size_t done, std::size_t active, std::size_t failed,
              std::chrono::steady_clock::duration elapsed);
  /// Erases the line if it is shown; call it before anything else writes to stderr
  /// or stdout on the same terminal.
  void clear();

 private:
  bool enabled_;
  std::size_t total_;
  std::string active_label_;
  bool shown_ = false;
};

}  // namespace proofline::orchestrator
