#include "src/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "src/common/error.h"

namespace proofline {

void write_file_atomically(const std::string& path, std::string_view contents) {
  std::string temporary = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0) throw_os_error(path + ": cannot create", errno);
  auto fail = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    throw_os_error(path + ": " + what, saved);
  };
  try {
    write_all(fd, contents, path);
  } catch (...) {
    ::close(fd);
    ::unlink(temporary.c_str());
    throw;
  }
  if (::fchmod(fd, 0644) != 0) fail("cannot set permissions");
  if (::fsync(fd) != 0) fail("cannot flush");
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temporary.c_str());
    throw_os_error(path + ": cannot close", saved);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temporary.c_str());
    throw_os_error(path + ": cannot rename into place", saved);
  }
}

void write_all(int fd, std::string_view contents, const std::string& path) {
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      throw_os_error(path + ": cannot write", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

bool file_holds_exactly(const std::string& path, std::string_view contents) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return false;
  struct stat info {};
  bool same = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode) &&
              static_cast<std::uint64_t>(info.st_size) == contents.size();
  char buffer[1 << 16];
  std::size_t at = 0;
  while (same) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      same = got == 0 && at == contents.size();
      break;
    }
    const std::size_t n = static_cast<std::size_t>(got);
    same = at + n <= contents.size() && contents.compare(at, n, std::string_view(buffer, n)) == 0;
    at += n;
  }
  ::close(fd);
  return same;
}

}  // namespace proofline
