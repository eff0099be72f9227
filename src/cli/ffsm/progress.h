#pragma once
// A one-line progress indicator on stderr for the long ffsm commands (map, sweep).
// It draws only when stderr is a terminal and --quiet was not given, so a command's
// output (stdout, files) and its stderr in a pipe or a log are the same with or
// without it. Thread-safe: workers call advance(); draw happens at most every 1 %.

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>

namespace proofline::cli {

class Progress {
 public:
  /// `what` labels the line ("ffsm map"); `total` units of work (> 0).
  Progress(std::string what, long long total, bool quiet)
      : what_(std::move(what)),
        total_(total > 0 ? total : 1),
        enabled_(!quiet && isatty(STDERR_FILENO) == 1) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { finish(); }

  /// Adds `units` done; redraws when the percentage changed.
  void advance(long long units = 1) {
    if (!enabled_) return;
    const long long done = done_.fetch_add(units) + units;
    const int percent = static_cast<int>(100 * done / total_);
    int shown = shown_.load();
    if (percent <= shown || !shown_.compare_exchange_strong(shown, percent)) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "\r%s: %3d %% (%lld/%lld)", what_.c_str(), percent, done, total_);
    std::fflush(stderr);
  }

  /// Erases the line (idempotent).
  void finish() {
    if (!enabled_ || finished_.exchange(true)) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }

 private:
  std::string what_;
  long long total_;
  bool enabled_;
  std::atomic<long long> done_{0};
  std::atomic<int> shown_{-1};
  std::atomic<bool> finished_{false};
  std::mutex mutex_;
};

}  // namespace proofline::cli
