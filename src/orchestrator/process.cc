#include "src/orchestrator/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>

extern char** environ;

namespace proofline::orchestrator {
namespace {

using Clock = std::chrono::steady_clock;

// After the leader is reaped and its group killed, pipes still open belong to a
// descendant that left the group; stop waiting for their end after this long.
constexpr std::chrono::milliseconds kDrainLimit{500};
// Without a pidfd the leader's exit is noticed by polling this often.
constexpr std::chrono::milliseconds kReapPollInterval{5};
constexpr std::size_t kReadChunk = 64 * 1024;

void close_fd(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

}  // namespace

const char* to_string(Termination termination) {
  switch (termination) {
    case Termination::kExited:
      return "exited";
    case Termination::kSignaled:
      return "signaled";
    case Termination::kTimedOut:
      return "timed out";
    case Termination::kOutputLimit:
      return "output limit";
    case Termination::kSpawnFailed:
      return "spawn failed";
    case Termination::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

int ProcessResult::exit_status() const {
  if (signal != 0) return 128 + signal;
  return exit_code;
}

struct ProcessSet::Child {
  ProcessSpec spec;
  pid_t pid = -1;
  int out_fd = -1;
  int err_fd = -1;
  int pid_fd = -1;
  int status_fd = -1;  // confined: the agent's own wait status (sandbox.h)
  std::unique_ptr<sandbox::ConfinedChild> confined;
  bool released = false;
  std::string setup_error;  // confined: a setup step or execve failed (sandbox.h)
  bool reaped = false;
  bool term_sent = false;
  std::optional<Termination> forced;  // why we killed it, if we did
  Clock::time_point started;
  std::optional<Clock::time_point> deadline;
  Clock::time_point kill_at;
  Clock::time_point reaped_at;
  ProcessResult result;

  bool done() const { return reaped && out_fd < 0 && err_fd < 0; }

  void kill_group(int sig) {
    if (pid <= 0) return;
    // A reaper just started may not lead its group yet; it is our unreaped child.
    if (::killpg(pid, sig) != 0 && errno == ESRCH && !reaped) ::kill(pid, sig);
  }

  void force(Termination why, int sig) {
    if (!forced) forced = why;
    kill_group(sig);
  }

  void spawn() {
    started = Clock::now();
    result.timeout = spec.timeout;
    result.stdout_limit = spec.stdout_limit;
    result.start_time = std::chrono::system_clock::now();
    int out_pipe[2] = {-1, -1};
    int err_pipe[2] = {-1, -1};
    if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
      fail(std::string("cannot create pipes: ") + std::strerror(errno));
      for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]})
        if (fd >= 0) ::close(fd);
      return;
    }

    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(spec.executable.c_str()));
    for (const std::string& argument : spec.arguments)
      argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    std::vector<char*> envp;
    if (spec.environment) {
      for (const std::string& entry : *spec.environment)
        envp.push_back(const_cast<char*>(entry.c_str()));
      envp.push_back(nullptr);
    }

    std::string spawn_error;
    if (spec.confinement != nullptr) {
      spawn_error = spawn_confined_child(out_pipe[1], err_pipe[1]);
    } else {
      spawn_error = posix_spawn_child(out_pipe[1], err_pipe[1], argv.data(),
                                      spec.environment ? envp.data() : environ);
    }
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
    if (!spawn_error.empty()) {
      pid = -1;
      ::close(out_pipe[0]);
      ::close(err_pipe[0]);
      fail(std::move(spawn_error));
      return;
    }
    out_fd = out_pipe[0];
    err_fd = err_pipe[0];
    ::fcntl(out_fd, F_SETFL, ::fcntl(out_fd, F_GETFL) | O_NONBLOCK);
    ::fcntl(err_fd, F_SETFL, ::fcntl(err_fd, F_GETFL) | O_NONBLOCK);
    // glibc 2.36's <sys/pidfd.h> lacks C linkage for C++, so call the kernel directly;
    // -1 on kernels before 5.3: the leader's exit is then found by polling.
    pid_fd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
    if (!spec.held || confined == nullptr) release();
  }

  // The agent starts (confined: the reaper has its view ready, or soon) and its time
  // limit counts from now.
  void release() {
    if (released || reaped) return;
    released = true;
    started = Clock::now();
    result.start_time = std::chrono::system_clock::now();
    if (spec.timeout.count() > 0) deadline = started + spec.timeout;
    std::string error;
    if (confined != nullptr && !confined->release(&error)) setup_error = error;
  }

  // Confined: what the reaper said of the setup, without blocking. Once the reaper has
  // exited or handed over the agent's exit, it has said everything.
  void settle() {
    if (confined == nullptr) return;
    std::string error;
    if (confined->setup(&error) == sandbox::ConfinedChild::Setup::kFailed) setup_error = error;
  }

  // Returns "" on success, else the error; sets pid.
  std::string posix_spawn_child(int out_write, int err_write, char* const* argv,
                                char* const* envp) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, out_write, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, err_write, STDERR_FILENO);
    posix_spawn_file_actions_addchdir_np(&actions, spec.working_directory.c_str());

    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    // Own process group (pgid = pid) so a timeout can kill every descendant, and
    // a terminal's Ctrl-C reaches only us; default signal state whatever ours is.
    sigset_t empty_mask;
    sigemptyset(&empty_mask);
    sigset_t default_signals;
    sigemptyset(&default_signals);
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGCHLD, SIGUSR1, SIGUSR2})
      sigaddset(&default_signals, sig);
    posix_spawnattr_setpgroup(&attributes, 0);
    posix_spawnattr_setsigmask(&attributes, &empty_mask);
    posix_spawnattr_setsigdefault(&attributes, &default_signals);
    posix_spawnattr_setflags(
        &attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    const int status =
        ::posix_spawn(&pid, spec.executable.c_str(), &actions, &attributes, argv, envp);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (status == 0) return "";
    return "cannot execute " + spec.executable + " in " + spec.working_directory + ": " +
           std::strerror(status);
  }

  std::string spawn_confined_child(int out_write, int err_write) {
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (null_fd < 0) return std::string("cannot open /dev/null: ") + std::strerror(errno);
    sandbox::SpawnRequest request;
    request.executable = spec.executable;
    request.exec_file = spec.exec_file;
    request.argv.push_back(spec.executable);
    request.argv.insert(request.argv.end(), spec.arguments.begin(), spec.arguments.end());
    request.environment = spec.environment ? *spec.environment : std::vector<std::string>{};
    request.stdin_fd = null_fd;
    request.stdout_fd = out_write;
    request.stderr_fd = err_write;
    request.policy = spec.confinement;
    std::string error;
    confined = sandbox::ConfinedChild::prepare(request, &error);
    ::close(null_fd);
    if (confined == nullptr) return error;
    pid = confined->pid();
    status_fd = confined->take_status_fd();
    return "";
  }

  void fail(std::string message) {
    result.termination = Termination::kSpawnFailed;
    result.error = std::move(message);
    reaped = true;
    finish();
  }

  void finish() {
    result.end_time = std::chrono::system_clock::now();
    result.wall_time = Clock::now() - started;
    if (result.stderr_tail.size() > spec.stderr_tail_limit)
      result.stderr_tail.erase(0, result.stderr_tail.size() - spec.stderr_tail_limit);
  }

  // Reads what is available on one pipe; closes it at end of file.
  void drain(int* fd, bool is_stdout) {
    char buffer[kReadChunk];
    for (;;) {
      const ssize_t n = ::read(*fd, buffer, sizeof buffer);
      if (n > 0) {
        if (is_stdout) {
          take_stdout(buffer, static_cast<std::size_t>(n));
        } else {
          result.stderr_tail.append(buffer, static_cast<std::size_t>(n));
          if (result.stderr_tail.size() > 2 * spec.stderr_tail_limit)
            result.stderr_tail.erase(0, result.stderr_tail.size() - spec.stderr_tail_limit);
        }
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      close_fd(fd);  // end of file or a read error: nothing more will come
      return;
    }
  }

  void take_stdout(const char* data, std::size_t n) {
    if (forced == Termination::kOutputLimit) return;  // discard the rest
    const std::size_t room = spec.stdout_limit - result.stdout_text.size();
    if (n > room) {
      result.stdout_text.append(data, room);
      force(Termination::kOutputLimit, SIGKILL);
      return;
    }
    result.stdout_text.append(data, n);
  }

  // The leader has exited (or is about to be collected): kill what is left of its
  // group while its pid still names the group (it is a zombie until reaped), then
  // reap it.
  void reap(bool blocking) {
    if (reaped || pid <= 0) return;
    if (!blocking) {
      siginfo_t info;
      info.si_pid = 0;
      if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
          info.si_pid == 0)
        return;
    }
    kill_group(SIGKILL);
    int status = 0;
    pid_t got;
    do {
      got = ::waitpid(pid, &status, 0);
    } while (got < 0 && errno == EINTR);
    // Confined, pid is the namespace's reaper; the agent's own status comes from it
    // (none when the reaper itself was killed: then its SIGKILL is the status).
    settle();
    sandbox::AgentExit exit;
    if (got == pid && status_fd >= 0 && sandbox::read_agent_status(status_fd, &exit)) {
      status = exit.wait_status;
      result.disk_full = exit.disk_full;
    }
    ended(got == pid, status);
  }

  // Confined: the reaper handed over the agent's exit, so nothing of the job runs any
  // more. The reaper's own exit (the namespaces' teardown) is left to reap later:
  // returns true when this ended the child, whose pid the caller then owns.
  bool take_agent_status() {
    sandbox::AgentExit exit;
    if (sandbox::read_agent_status(status_fd, &exit)) {
      settle();
      result.disk_full = exit.disk_full;
      ended(true, exit.wait_status);
      return true;
    }
    char byte;
    const ssize_t n = ::read(status_fd, &byte, 1);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) close_fd(&status_fd);  // killed
    return false;
  }

  void ended(bool known, int status) {
    reaped = true;
    reaped_at = Clock::now();
    close_fd(&pid_fd);
    close_fd(&status_fd);
    if (known) {
      if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
    }
    if (!setup_error.empty() && forced != Termination::kCancelled) {
      // It never ran: the reaper's or the agent's own report of what failed.
      result.termination = Termination::kSpawnFailed;
      result.error = setup_error;
      result.exit_code = -1;
      result.signal = 0;
    } else if (forced) {
      result.termination = *forced;
    } else {
      result.termination = result.signal != 0 ? Termination::kSignaled : Termination::kExited;
    }
  }

  // Time-based transitions; returns the next instant this child needs attention.
  std::optional<Clock::time_point> tick(Clock::time_point now) {
    if (done()) return std::nullopt;
    if (reaped) {
      if (now - reaped_at >= kDrainLimit) {
        close_fd(&out_fd);
        close_fd(&err_fd);
        finish();
        return std::nullopt;
      }
      return reaped_at + kDrainLimit;
    }
    if (term_sent && now >= kill_at) {
      kill_group(SIGKILL);
      return now + kReapPollInterval;
    }
    if (!term_sent && deadline && now >= *deadline) {
      force(Termination::kTimedOut, SIGTERM);
      term_sent = true;
      kill_at = now + spec.kill_grace;
    }
    std::optional<Clock::time_point> next;
    if (term_sent)
      next = kill_at;
    else if (deadline)
      next = *deadline;
    if (pid_fd < 0) {
      const auto poll_at = now + kReapPollInterval;
      if (!next || poll_at < *next) next = poll_at;
    }
    return next;
  }
};

ProcessSet::ProcessSet() = default;

ProcessSet::~ProcessSet() {
  kill_all();
  reap_exiting(true);
}

void ProcessSet::reap_exiting(bool blocking) {
  for (auto it = exiting_.begin(); it != exiting_.end();) {
    int status = 0;
    pid_t got;
    do {
      got = ::waitpid(*it, &status, blocking ? 0 : WNOHANG);
    } while (got < 0 && errno == EINTR);
    it = got == 0 ? it + 1 : exiting_.erase(it);
  }
}

ProcessSet::Id ProcessSet::start(const ProcessSpec& spec) {
  auto child = std::make_unique<Child>();
  child->spec = spec;
  child->spawn();
  const Id id = next_id_++;
  children_.emplace(id, std::move(child));
  return id;
}

void ProcessSet::release(Id id) {
  const auto found = children_.find(id);
  if (found != children_.end()) found->second->release();
}

std::size_t ProcessSet::size() const { return children_.size(); }

std::vector<std::pair<ProcessSet::Id, ProcessResult>> ProcessSet::wait(
    std::chrono::milliseconds max_wait, int wake_fd) {
  std::vector<std::pair<Id, ProcessResult>> finished;
  const Clock::time_point wait_until = Clock::now() + max_wait;
  std::vector<pollfd> fds;
  // Which child and which stream (0 out, 1 err, 2 pid, 3 the confined agent's status,
  // 4 its setup).
  std::vector<std::pair<Child*, int>> owners;

  // Moves finished children into `finished`; returns when the next one needs a look.
  auto collect = [&](Clock::time_point now) {
    Clock::time_point wake_at = wait_until;
    for (auto it = children_.begin(); it != children_.end();) {
      Child& child = *it->second;
      if (!child.reaped && child.pid_fd < 0) child.reap(false);
      const auto next = child.tick(now);
      if (child.done()) {
        if (child.result.end_time == std::chrono::system_clock::time_point{}) child.finish();
        finished.emplace_back(it->first, std::move(child.result));
        it = children_.erase(it);
        continue;
      }
      if (next && *next < wake_at) wake_at = *next;
      ++it;
    }
    return wake_at;
  };

  for (;;) {
    const Clock::time_point now = Clock::now();
    const Clock::time_point wake_at = collect(now);
    if (!finished.empty() || now >= wait_until) return finished;

    fds.clear();
    owners.clear();
    if (wake_fd >= 0) {
      fds.push_back({wake_fd, POLLIN, 0});
      owners.emplace_back(nullptr, -1);
    }
    for (auto& [id, child] : children_) {
      const int setup_fd =
          child->reaped || child->confined == nullptr ? -1 : child->confined->setup_fd();
      const int streams[5] = {child->out_fd, child->err_fd, child->reaped ? -1 : child->pid_fd,
                              child->reaped ? -1 : child->status_fd, setup_fd};
      for (int stream = 0; stream < 5; ++stream) {
        if (streams[stream] < 0) continue;
        fds.push_back({streams[stream], POLLIN, 0});
        owners.emplace_back(child.get(), stream);
      }
    }
    const long long remaining =
        std::chrono::duration_cast<std::chrono::milliseconds>(wake_at - now).count() + 1;
    const int timeout_ms = static_cast<int>(std::clamp<long long>(remaining, 0, 1 << 30));
    const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
    if (ready < 0) {
      if (errno == EINTR) return finished;  // a signal: let the caller look at its flags
      continue;
    }
    bool woken = false;
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      auto [child, stream] = owners[i];
      if (child == nullptr) {
        woken = true;
        continue;
      }
      if (stream == 0) child->drain(&child->out_fd, true);
      if (stream == 1) child->drain(&child->err_fd, false);
      if (stream == 2 && !child->reaped) child->reap(true);
      if (stream == 3 && !child->reaped && child->status_fd >= 0 && child->take_agent_status())
        exiting_.push_back(child->pid);
      if (stream == 4 && !child->reaped) child->settle();
    }
    reap_exiting(false);
    if (woken) {
      // Report what finished meanwhile, then let the caller handle the wake-up.
      collect(Clock::now());
      return finished;
    }
  }
}

std::vector<std::pair<ProcessSet::Id, ProcessResult>> ProcessSet::kill_all() {
  for (auto& [id, child] : children_)
    if (!child->reaped) child->force(Termination::kCancelled, SIGKILL);
  std::vector<std::pair<Id, ProcessResult>> results;
  while (!children_.empty()) {
    for (auto& [id, child] : children_) child->reap(true);
    auto batch = wait(std::chrono::milliseconds(100));
    for (auto& entry : batch) results.push_back(std::move(entry));
  }
  return results;
}

ProcessResult run_process(const ProcessSpec& spec) {
  ProcessSet set;
  set.start(spec);
  for (;;) {
    auto finished = set.wait(std::chrono::hours(24));
    if (!finished.empty()) return std::move(finished.front().second);
  }
}

}  // namespace proofline::orchestrator
