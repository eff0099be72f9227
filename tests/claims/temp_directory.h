#pragma once
// A fresh directory per test, removed afterwards, that also writes files into itself.

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/scratch_directory.h"

namespace proofline::testing {

class TempDirectory : public test_support::ScratchDirectory {
 public:
  TempDirectory() : ScratchDirectory("proofline") {}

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
};

}  // namespace proofline::testing
