#include "src/report/report_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <set>

#include "src/common/atomic_file.h"
#include "src/common/error.h"

namespace proofline::report {
namespace {

namespace fs = std::filesystem;

void sync_path(const std::string& path, int flags, const std::string& what) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw_os_error(what + ": cannot open to flush", errno);
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    throw_os_error(what + ": cannot flush", saved);
  }
  ::close(fd);
}

// syncfs once on each file system holding one of `directories`.
void sync_file_systems(const std::set<std::string>& directories) {
  std::set<dev_t> done;
  for (const std::string& directory : directories) {
    const std::string path = directory.empty() ? "." : directory;
    const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) throw_os_error(path + ": cannot open to flush", errno);
    struct stat info {};
    if (::fstat(fd, &info) == 0 && !done.insert(info.st_dev).second) {
      ::close(fd);
      continue;
    }
    if (::syncfs(fd) != 0) {
      const int saved = errno;
      ::close(fd);
      throw_os_error(path + ": cannot flush", saved);
    }
    ::close(fd);
  }
}

}  // namespace

OutputFiles::~OutputFiles() {
  for (const Staged& staged : staged_) ::unlink(staged.temporary.c_str());
  if (has_main_) {
    if (main_.fd >= 0) ::close(main_.fd);
    ::unlink(main_.temporary.c_str());
  }
}

OutputFiles::Staged OutputFiles::create_temporary(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code error;
    fs::create_directories(parent, error);
    if (error) throw_os_error(parent.string() + ": cannot create", error.value());
  }
  Staged staged{path, path + ".tmp.XXXXXX", -1};
  staged.fd = ::mkstemp(staged.temporary.data());
  if (staged.fd < 0) throw_os_error(path + ": cannot create", errno);
  if (::fchmod(staged.fd, 0644) != 0) {
    const int saved = errno;
    ::close(staged.fd);
    ::unlink(staged.temporary.c_str());
    throw_os_error(path + ": cannot set permissions", saved);
  }
  return staged;
}

bool OutputFiles::stage(const std::string& path, std::string_view contents) {
  if (file_holds_exactly(path, contents)) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++unchanged_;
    return false;
  }
  Staged staged = create_temporary(path);
  try {
    write_all(staged.fd, contents, path);
  } catch (...) {
    ::close(staged.fd);
    ::unlink(staged.temporary.c_str());
    throw;
  }
  const int closed = ::close(staged.fd);
  staged.fd = -1;
  if (closed != 0) {
    const int saved = errno;
    ::unlink(staged.temporary.c_str());
    throw_os_error(path + ": cannot close", saved);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  staged_.push_back(std::move(staged));
  return true;
}

void OutputFiles::open_main(const std::string& path) {
  main_ = create_temporary(path);
  has_main_ = true;
}

void OutputFiles::write_main(std::string_view text) { write_all(main_.fd, text, main_.path); }

void OutputFiles::commit() {
  // Every file's bytes on disk before any name changes: a crash before the renames
  // leaves only temporaries, after them only whole files. One syncfs of their file
  // system flushes them all with one journal commit; an fsync per file cost a commit
  // each, which made writing 10^4 plots ten times slower than writing them.
  std::set<std::string> directories;
  for (const Staged& staged : staged_)
    directories.insert(fs::path(staged.path).parent_path().string());
  sync_file_systems(directories);
  if (has_main_) {
    if (::fsync(main_.fd) != 0) throw_os_error(main_.path + ": cannot flush", errno);
    const int closed = ::close(main_.fd);
    main_.fd = -1;
    if (closed != 0) throw_os_error(main_.path + ": cannot close", errno);
  }
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    if (::rename(staged_[i].temporary.c_str(), staged_[i].path.c_str()) != 0) {
      throw_os_error(staged_[i].path + ": cannot rename into place", errno);
    }
  }
  const std::vector<Staged> renamed = std::move(staged_);
  staged_.clear();
  // The plots' names are durable before the report that links them is renamed in.
  for (const std::string& directory : directories)
    sync_path(directory.empty() ? "." : directory, O_RDONLY | O_DIRECTORY, directory);
  if (!has_main_) return;
  if (::rename(main_.temporary.c_str(), main_.path.c_str()) != 0)
    throw_os_error(main_.path + ": cannot rename into place", errno);
  has_main_ = false;
  const std::string directory = fs::path(main_.path).parent_path().string();
  sync_path(directory.empty() ? "." : directory, O_RDONLY | O_DIRECTORY, main_.path);
}

}  // namespace proofline::report
