#pragma once
// Scratch directories and whole-file reads and writes for the tests. Every
// directory a test makes is removed when the test is done with it, so that a test
// run leaves nothing behind in $TMPDIR.

#include <stdlib.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace proofline::test_support {

/// A fresh directory BASE/PREFIX-XXXXXX, BASE being $TMPDIR (/tmp when TMPDIR is
/// unset or empty) unless given, removed with everything in it when the object
/// goes, even after a test took away its write permission. Throws
/// std::runtime_error when it cannot be created.
class ScratchDirectory {
 public:
  explicit ScratchDirectory(const std::string& prefix = "proofline-test",
                            const std::string& base = "") {
    const char* tmp = std::getenv("TMPDIR");
    const std::string parent = !base.empty() ? base : tmp && *tmp ? tmp : "/tmp";
    std::string pattern = parent + "/" + prefix + "-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error(pattern + ": mkdtemp: " + std::strerror(errno));
    path_ = pattern;
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all,
                                 std::filesystem::perm_options::add, ignored);
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// The file's bytes; empty when it cannot be read.
inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Replaces the file's contents with `text`.
inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace proofline::test_support
