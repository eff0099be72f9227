#pragma once
// The files one report writes (CLAIMS.md or CLAIMS.html and its plots), made
// durable together: each is written to a temporary beside it, and commit() flushes
// every temporary to disk, renames each over its path (the report itself last) and
// flushes each directory once. A crash or an error leaves every file either as it
// was or whole and new, never half-written; temporaries not committed are removed.
//
// A file that already holds exactly the bytes staged for it is left alone, its
// bytes and modification time unchanged: an unchanged claim's plot is not rewritten.

#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace proofline::report {

class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  /// Removes the temporaries of files not committed.
  ~OutputFiles();

  /// Stages `contents` for `path` (its directory is created when missing), unless
  /// `path` already holds exactly `contents`: then nothing is written and false is
  /// returned. Safe to call from several threads at once. Throws InputError or
  /// EnvironmentError naming the path when it cannot be written.
  bool stage(const std::string& path, std::string_view contents);

  /// The file the report itself is streamed into, renamed over `path` last by commit().
  /// Call once; append with write_main().
  void open_main(const std::string& path);
  void write_main(std::string_view text);

  /// Flushes every staged file and the main file to disk, renames each into place
  /// (the main file last) and flushes each directory. Throws naming the path on failure.
  void commit();

  std::size_t written() const { return staged_.size(); }
  std::size_t unchanged() const { return unchanged_; }

 private:
  struct Staged {
    std::string path;
    std::string temporary;
    int fd = -1;
  };
  Staged create_temporary(const std::string& path);

  std::mutex mutex_;
  std::vector<Staged> staged_;
  std::size_t unchanged_ = 0;
  Staged main_;
  bool has_main_ = false;
};

}  // namespace proofline::report
