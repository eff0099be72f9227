#include "src/orchestrator/stop_signals.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <string>

#include "src/common/error.h"

namespace proofline::orchestrator {
namespace {

int g_signal_pipe_write = -1;

extern "C" void proofline_on_stop_signal(int sig) {
  const int saved = errno;
  const unsigned char byte = static_cast<unsigned char>(sig);
  if (g_signal_pipe_write >= 0) {
    [[maybe_unused]] const ssize_t written = ::write(g_signal_pipe_write, &byte, 1);
  }
  errno = saved;
}

}  // namespace

StopSignals::StopSignals() {
  if (::pipe2(fds_, O_CLOEXEC | O_NONBLOCK) != 0) throw_os_error("cannot create a pipe", errno);
  g_signal_pipe_write = fds_[1];
  struct sigaction action {};
  action.sa_handler = proofline_on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, &old_int_);
  ::sigaction(SIGTERM, &action, &old_term_);
  // A closed terminal or a dropped ssh session: stop like SIGTERM, agents included.
  ::sigaction(SIGHUP, &action, &old_hup_);
}

StopSignals::~StopSignals() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
  ::sigaction(SIGHUP, &old_hup_, nullptr);
  g_signal_pipe_write = -1;
  ::close(fds_[0]);
  ::close(fds_[1]);
}

int StopSignals::received() {
  unsigned char byte = 0;
  while (::read(fds_[0], &byte, 1) == 1)
    if (first_ == 0) first_ = byte;
  return first_;
}

}  // namespace proofline::orchestrator
