#pragma once
// A fresh directory per test, removed afterwards, and small file helpers.

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace proofline::testing {

class TempDirectory {
 public:
  TempDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "proofline-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

  /// Writes `contents` to `name` (creating parent directories) and returns its path.
  std::string write(const std::string& name, const std::string& contents,
                    bool executable = false) const {
    const std::string target = file(name);
    std::filesystem::create_directories(std::filesystem::path(target).parent_path());
    std::ofstream(target, std::ios::binary) << contents;
    if (executable) {
      std::filesystem::permissions(target, std::filesystem::perms::owner_all,
                                   std::filesystem::perm_options::replace);
    }
    return target;
  }

 private:
  std::string path_;
};

}  // namespace proofline::testing
