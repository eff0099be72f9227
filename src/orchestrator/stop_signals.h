#pragma once
// SIGINT, SIGTERM and SIGHUP during a run, for both executors (runner.h, slurm_executor.h):
// a signal asks the run to stop launching work and return, instead of killing the
// process between a finished job and its verdict entry.

#include <signal.h>

namespace proofline::orchestrator {

/// While alive, SIGINT, SIGTERM and SIGHUP are caught; the previous handlers are restored
/// on destruction. The handler only writes the signal number to a pipe
/// (async-signal-safe), so a poll loop that watches read_fd() wakes at once. At
/// most one StopSignals may be alive at a time.
class StopSignals {
 public:
  /// Throws InputError when the pipe cannot be created.
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Readable once a signal has arrived, until received() drains it.
  int read_fd() const { return fds_[0]; }
  /// The first signal received since construction, or 0.
  int received();

 private:
  int fds_[2] = {-1, -1};
  int first_ = 0;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
  struct sigaction old_hup_ {};
};

}  // namespace proofline::orchestrator
