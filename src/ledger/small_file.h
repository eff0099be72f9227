#pragma once
// The small files a ledger's users hand it (keys, checkpoints, proofs, the signer's
// and the witness's state): read within a bound and without blocking, written whole.

#include <cstddef>
#include <string>
#include <string_view>

#include "src/ledger/ledger.h"

namespace proofline::ledger {

/// The largest key, proof or state file read: 64 KiB (a key is under 200 bytes, a
/// proof of a tree of 2^64 leaves under 3 KiB).
inline constexpr std::size_t kMaxSmallFileBytes = std::size_t{1} << 16;
/// The largest checkpoint file read: 1 MiB (a note with many cosignatures).
inline constexpr std::size_t kMaxCheckpointFileBytes = std::size_t{1} << 20;

/// Reads a regular file of at most `max_bytes` (json_file.h's read_text_file: opened
/// O_NONBLOCK and checked with fstat, so a FIFO or /dev/zero is refused at once).
/// A missing, irregular or larger file is InvalidArgument naming it (`what` says
/// which file it should have been); a failing system call IoError.
Status read_small_file(const std::string& path, std::size_t max_bytes, const std::string& what,
                       std::string* text);

/// Writes `contents` to a temporary file beside `path` (mode 0600), flushes it and
/// renames it over `path`: a reader sees the old file or the new, never a part.
Status write_private_file_atomically(const std::string& path, std::string_view contents);

/// An exclusive flock(2) on a directory, held until the object is destroyed: the
/// read-decide-write of a state file in it is one step for every process that
/// takes the same lock.
class DirectoryLock {
 public:
  DirectoryLock() = default;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock();
  /// Waits for the lock on `directory` (which must exist).
  [[nodiscard]] Status acquire(const std::string& directory);

 private:
  int fd_ = -1;
};

}  // namespace proofline::ledger
