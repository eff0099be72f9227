// The Landlock read grants of a protected set (sandbox.h readable_roots), checked
// against the definition: no grant is protected, an ancestor of a protected path or
// beneath one, and every other existing path lies beneath some grant.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "src/sandbox/sandbox.h"
#include "tests/support/scratch_directory.h"

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;

bool beneath_or_equal(const std::string& path, const std::string& root) {
  if (root == "/") return true;
  return path == root || (path.size() > root.size() && path.compare(0, root.size(), root) == 0 &&
                          path[root.size()] == '/');
}

bool covered(const std::vector<std::string>& grants, const std::string& path) {
  return std::any_of(grants.begin(), grants.end(),
                     [&](const std::string& grant) { return beneath_or_equal(path, grant); });
}

class ReadableRootsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::canonical(dir_.path()).string();
    fs::create_directories(root_ + "/ledger_dir");
    fs::create_directories(root_ + "/other/deep");
    for (const char* file : {"/ledger_dir/proofline.db", "/ledger_dir/agent.sh",
                             "/ledger_dir/claim.json", "/other/deep/x"})
      test_support::write_file(root_ + file, "x");
  }
  test_support::ScratchDirectory dir_{"proofline-roots"};
  std::string root_;
};

TEST_F(ReadableRootsTest, NothingProtectedGrantsTheRoot) {
  EXPECT_EQ(readable_roots({}), std::vector<std::string>{"/"});
}

TEST_F(ReadableRootsTest, ProtectedFileBesideReadableOnesIsLeftOutAlone) {
  const std::string ledger = root_ + "/ledger_dir/proofline.db";
  const std::vector<std::string> grants = readable_roots({ledger});
  EXPECT_FALSE(covered(grants, ledger));
  // Its siblings are granted one by one; its ancestors are not granted whole.
  EXPECT_TRUE(std::count(grants.begin(), grants.end(), root_ + "/ledger_dir/agent.sh"));
  EXPECT_TRUE(std::count(grants.begin(), grants.end(), root_ + "/ledger_dir/claim.json"));
  EXPECT_TRUE(covered(grants, root_ + "/other/deep/x"));
  for (const std::string& grant : grants) {
    EXPECT_FALSE(beneath_or_equal(ledger, grant)) << grant << " would expose the ledger";
  }
  // A file created later beside the ledger (its -wal, a key) is covered by no grant.
  EXPECT_FALSE(covered(grants, root_ + "/ledger_dir/proofline.db-wal"));
  EXPECT_TRUE(std::is_sorted(grants.begin(), grants.end()));
}

TEST_F(ReadableRootsTest, EveryOtherPathUnderTheTreeIsCovered) {
  const std::string ledger = root_ + "/ledger_dir/proofline.db";
  const std::string other = root_ + "/other/deep";
  const std::vector<std::string> grants = readable_roots({ledger, other});
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root_)) {
    const std::string path = entry.path().string();
    const bool is_protected = beneath_or_equal(path, ledger) || beneath_or_equal(path, other);
    const bool is_ancestor = beneath_or_equal(ledger, path) || beneath_or_equal(other, path);
    EXPECT_EQ(covered(grants, path), !is_protected && !is_ancestor) << path;
  }
}

TEST_F(ReadableRootsTest, ProtectedPathThroughASymbolicLinkIsResolved) {
  fs::create_directory_symlink(root_ + "/ledger_dir", root_ + "/link");
  const std::vector<std::string> grants = readable_roots({root_ + "/link/proofline.db"});
  EXPECT_FALSE(covered(grants, root_ + "/ledger_dir/proofline.db"));
  EXPECT_TRUE(covered(grants, root_ + "/ledger_dir/agent.sh"));
}

TEST_F(ReadableRootsTest, ProtectingTheRootGrantsNothing) {
  EXPECT_TRUE(readable_roots({"/"}).empty());
}

}  // namespace
}  // namespace proofline::sandbox
