#include "src/orchestrator/progress_line.h"

#include <cstdio>
#include <utility>

namespace proofline::orchestrator {

ProgressLine::ProgressLine(bool enabled, std::size_t total, std::string active_label)
    : enabled_(enabled), total_(total), active_label_(std::move(active_label)) {}

void ProgressLine::update(std::size_t done, std::size_t active, std::size_t failed,
                          std::chrono::steady_clock::duration elapsed) {
  if (!enabled_) return;
  const double seconds = std::chrono::duration<double>(elapsed).count();
  std::fprintf(stderr, "\r\033[K[%zu/%zu] %zu %s, %zu failed, %.1fs elapsed", done, total_, active,
               active_label_.c_str(), failed, seconds);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::clear() {
  if (!shown_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace proofline::orchestrator
