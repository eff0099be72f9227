#include "src/ledger/small_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "src/common/error.h"
#include "src/common/json_file.h"

namespace proofline::ledger {

Status read_small_file(const std::string& path, std::size_t max_bytes, const std::string& what,
                       std::string* text) {
  try {
    *text = read_text_file(path, max_bytes);
    return Status::success();
  } catch (const InputError& error) {
    return Status::invalid_argument(std::string(error.what()) + " (expected " + what + ")");
  } catch (const EnvironmentError& error) {
    return Status::io_error(error.what());
  }
}

Status write_private_file_atomically(const std::string& path, std::string_view contents) {
  std::string temporary = path + ".tmp-XXXXXX";
  const int fd = ::mkostemp(temporary.data(), O_CLOEXEC);  // mode 0600
  if (fd < 0) return Status::io_error(path + ": cannot create: " + std::strerror(errno));
  std::size_t done = 0;
  bool ok = true;
  while (ok && done < contents.size()) {
    const ssize_t written = ::write(fd, contents.data() + done, contents.size() - done);
    if (written < 0 && errno == EINTR) continue;
    ok = written > 0;
    if (ok) done += static_cast<std::size_t>(written);
  }
  ok = ok && ::fsync(fd) == 0;
  const int saved = errno;
  ok = ::close(fd) == 0 && ok;
  if (ok && ::rename(temporary.c_str(), path.c_str()) == 0) return Status::success();
  const int failed = ok ? errno : saved;
  ::unlink(temporary.c_str());
  return Status::io_error(path + ": cannot write: " + std::strerror(failed));
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the lock
}

Status DirectoryLock::acquire(const std::string& directory) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0)
    return Status::io_error(directory + ": cannot open to lock: " + std::strerror(errno));
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno == EINTR) continue;
    return Status::io_error(directory + ": cannot lock: " + std::strerror(errno));
  }
  return Status::success();
}

}  // namespace proofline::ledger
