#include "src/sandbox/batch_task.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <vector>

#include "src/common/host_name.h"
#include "src/sandbox/launcher.h"

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kLauncherFailed = 125;
constexpr int kTimedOut = 124;  // coreutils timeout's status after its SIGTERM
constexpr int kSignalled = 143;

volatile sig_atomic_t g_cancelled = 0;
volatile sig_atomic_t g_agent_group = 0;

void on_signal(int sig) {
  g_cancelled = 1;
  if (g_agent_group > 0) ::kill(-g_agent_group, sig);
}

std::int64_t epoch_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool is_inputs_key(const std::string& key) {
  return !key.empty() && key.find_first_not_of("0123456789abcdef") == std::string::npos;
}

// A whole small file, or nothing when it cannot be read.
std::optional<std::string> read_small_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) return std::nullopt;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return bytes;
}

std::vector<std::string> split_nul(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\0', start);
    out.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

class ResultFiles {
 public:
  explicit ResultFiles(std::string directory) : directory_(std::move(directory)) {}
  int open(const std::string& name) {
    const int fd = ::open((directory_ + "/" + name).c_str(),
                          O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd >= 0) fds_.push_back(fd);
    return fd;
  }
  bool write(const std::string& name, const std::string& text) {
    const int fd = open(name);
    if (fd < 0) return false;
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  // Every file on disk before the rename that commits them (the first fsync commits
  // the journal for all of them; the others find nothing left to write).
  bool sync_and_close() {
    bool ok = true;
    for (int fd : fds_) {
      ok = ::fsync(fd) == 0 && ok;
      ::close(fd);
    }
    fds_.clear();
    return ok;
  }
  ~ResultFiles() {
    for (int fd : fds_) ::close(fd);
  }

 private:
  std::string directory_;
  std::vector<int> fds_;
};

// Waits for the reaper, enforcing the time limit; the shell's status convention.
int wait_for_job(pid_t reaper, int status_fd, long long timeout_ms, long long grace_ms,
                 bool* disk_full) {
  const int pid_fd = static_cast<int>(::syscall(SYS_pidfd_open, reaper, 0));
  const Clock::time_point started = Clock::now();
  std::optional<Clock::time_point> deadline;
  if (timeout_ms > 0) deadline = started + std::chrono::milliseconds(timeout_ms);
  std::optional<Clock::time_point> kill_at;
  bool term_sent = false, kill_sent = false;
  for (;;) {
    const Clock::time_point now = Clock::now();
    if (deadline && !term_sent && now >= *deadline) {
      ::kill(-reaper, SIGTERM);
      term_sent = true;
      kill_at = now + std::chrono::milliseconds(std::max(0LL, grace_ms));
    }
    if (kill_at && !kill_sent && now >= *kill_at) {
      ::kill(-reaper, SIGKILL);
      kill_sent = true;
    }
    int wait_ms = -1;
    const std::optional<Clock::time_point> next = kill_sent   ? std::nullopt
                                                  : term_sent ? kill_at
                                                              : deadline;
    if (next)
      wait_ms = static_cast<int>(std::max<long long>(
          0, std::chrono::duration_cast<std::chrono::milliseconds>(*next - now).count() + 1));
    if (pid_fd < 0 && (wait_ms < 0 || wait_ms > 5)) wait_ms = 5;  // no pidfd: poll the reaper
    struct pollfd fd {
      pid_fd, POLLIN, 0
    };
    const int ready = ::poll(&fd, pid_fd >= 0 ? 1 : 0, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    int status = 0;
    const pid_t got = ::waitpid(reaper, &status, WNOHANG);
    if (got != reaper) continue;
    if (pid_fd >= 0) ::close(pid_fd);
    AgentExit exit;
    const bool known = read_agent_status(status_fd, &exit);
    if (known) {
      status = exit.wait_status;
      *disk_full = exit.disk_full;
    }
    if (term_sent) return kill_sent ? 128 + SIGKILL : kTimedOut;
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return WIFEXITED(status) ? WEXITSTATUS(status) : kLauncherFailed;
  }
}

class TaskRunner {
 public:
  TaskRunner(const BatchTask& task, std::string staging, std::string job_id, std::string host)
      : task_(task),
        launcher_(staging),
        job_id_(std::move(job_id)),
        host_(std::move(host)),
        null_fd_(::open("/dev/null", O_RDONLY | O_CLOEXEC)) {}
  ~TaskRunner() {
    if (null_fd_ >= 0) ::close(null_fd_);
  }

  // One job, committed unless this process was signalled (then kSignalled).
  int run(const std::string& key) {
    const std::string jobs = task_.spool + "/jobs/" + key;
    const std::string staging = task_.spool + "/results/." + key + "." + job_id_;
    std::error_code error;
    fs::remove_all(staging, error);
    if (!fs::create_directories(staging, error) || error) {
      std::cerr << "proofline-batch: " << staging << ": cannot create: " << error.message() << "\n";
      return 1;
    }
    ResultFiles files(staging);
    const int out = files.open("stdout");
    const int err = files.open("stderr");
    bool written = out >= 0 && err >= 0 && files.write("slurm_job_id", job_id_ + "\n") &&
                   files.write("host", host_ + "\n") &&
                   files.write("timeout_ms", std::to_string(task_.timeout_ms) + "\n");
    const std::int64_t start_ns = epoch_ns();
    int status = kLauncherFailed;
    std::string failure;
    PreparedJob job;
    const std::optional<std::string> agent = read_small_file(jobs + "/agent");
    const std::optional<std::string> launch = read_small_file(jobs + "/launch");
    LaunchOptions options;
    if (!agent || agent->empty()) {
      failure = jobs + "/agent: cannot read the agent's path";
    } else if (!launch) {
      failure = jobs + "/launch: cannot read the confinement options";
    } else if (!parse_launch_options(split_nul(*launch), &options, &failure)) {
      failure = jobs + "/launch: " + failure;
    } else if (launcher_.prepare(options, split_nul(*agent).front(), jobs + "/job.json",
                                 {task_.spool}, &job, &failure)) {
      written =
          written && files.write("confinement", describe(probe(), options.limits).dump() + "\n");
      int status_fd = -1;
      const pid_t reaper = launcher_.start(job, null_fd_, out, err, &status_fd, &failure);
      if (reaper > 0) {
        g_agent_group = reaper;
        bool disk_full = false;
        status = wait_for_job(reaper, status_fd, task_.timeout_ms, task_.kill_grace_ms, &disk_full);
        g_agent_group = 0;
        ::close(status_fd);
        if (disk_full) {
          const std::uint64_t limit = options.limits.disk_bytes == 0 ? Limits::kDefaultDiskBytes
                                                                     : options.limits.disk_bytes;
          failure = "the agent filled its work directory (--disk-limit " + std::to_string(limit) +
                    " bytes)";
          status = kLauncherFailed;
        }
      }
    }
    if (!failure.empty() && err >= 0) {
      const std::string line = "proofline-confine: " + failure + "\n";
      written =
          ::write(err, line.data(), line.size()) == static_cast<ssize_t>(line.size()) && written;
    }
    written = files.write("end_ns", std::to_string(epoch_ns()) + "\n") &&
              files.write("start_ns", std::to_string(start_ns) + "\n") && written;
    if (g_cancelled) {
      fs::remove_all(staging, error);
      std::cerr << "proofline-batch: job " << job_id_ << " was signalled; no result committed for "
                << key << "\n";
      return kSignalled;
    }
    written = files.write("exit_status", std::to_string(status) + "\n") && written;
    if (!files.sync_and_close() || !written) {
      fs::remove_all(staging, error);
      std::cerr << "proofline-batch: " << staging << ": cannot write the result\n";
      return 1;
    }
    const std::string result = task_.spool + "/results/" + key;
    if (::rename(staging.c_str(), result.c_str()) != 0) {
      fs::remove_all(staging, error);
      std::cerr << "proofline-batch: " << result
                << " already holds a result; this one is dropped\n";
    }
    return 0;
  }

 private:
  const BatchTask& task_;
  Launcher launcher_;
  std::string job_id_;
  std::string host_;
  int null_fd_;
};

std::string make_staging() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/proofline-confine-XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) return "";
  return pattern;
}

}  // namespace

int run_batch_task(const BatchTask& task) {
  const char* id = std::getenv("SLURM_JOB_ID");
  if (id == nullptr || *id == 0) {
    std::cerr << "proofline-batch: SLURM_JOB_ID is not set (this runs as a Slurm array task)\n";
    return 1;
  }
  std::vector<std::string> keys;
  {
    std::ifstream in(task.manifest);
    if (!in.is_open()) {
      std::cerr << "proofline-batch: " << task.manifest << ": cannot open\n";
      return 1;
    }
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n) {
      if (n < task.first) continue;
      if (n > task.last) break;
      if (!is_inputs_key(line)) {
        std::cerr << "proofline-batch: " << task.manifest << ": line " << n
                  << ": expected an inputs_key, found '" << line << "'\n";
        return 1;
      }
      keys.push_back(line);
    }
  }
  if (keys.empty()) {
    std::cerr << "proofline-batch: " << task.manifest << ": line " << task.first
              << ": expected an inputs_key, found ''\n";
    return 1;
  }
  const Support& support = probe();
  if (!support.usable()) {
    std::cerr << "proofline-confine: cannot confine the agents: " << support.problem << "\n";
    return 1;
  }
  const std::string staging = make_staging();
  if (staging.empty()) {
    std::cerr << "proofline-confine: cannot create the view's mount point: " << std::strerror(errno)
              << "\n";
    return 1;
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) ::sigaction(sig, &action, nullptr);
  int status = 0;
  {
    TaskRunner runner(task, staging, id, host_name());
    for (const std::string& key : keys) {
      const int ran = g_cancelled ? kSignalled : runner.run(key);
      if (ran == kSignalled) {
        status = kSignalled;
        break;
      }
      if (ran != 0) status = 1;  // that job has no result; the others still run
    }
  }
  ::rmdir(staging.c_str());
  return status;
}

}  // namespace proofline::sandbox
