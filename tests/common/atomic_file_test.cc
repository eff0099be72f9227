#include "src/common/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/common/error.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, ReplacesTheWholeFileAndLeavesNoTemporary) {
  const fs::path dir = fs::path(::testing::TempDir()) / "atomic_file_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "CLAIMS.md").string();
  write_file_atomically(path, "old contents that are longer");
  write_file_atomically(path, "new");
  std::ifstream in(path);
  std::stringstream contents;
  contents << in.rdbuf();
  EXPECT_EQ(contents.str(), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, UnwritableDirectoryIsAnInputErrorAndCreatesNothing) {
  EXPECT_THROW(write_file_atomically("/nonexistent/dir/out.csv", "x"), InputError);
  EXPECT_FALSE(fs::exists("/nonexistent/dir"));
}

}  // namespace
}  // namespace proofline
