// view_of() against its definition: nothing shown is protected, an ancestor of a
// protected path or beneath one; everything else beneath the roots is shown; links
// stay links; sockets and FIFOs are left out.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "src/sandbox/sandbox.h"
#include "tests/support/scratch_directory.h"

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;

bool beneath_or_equal(const std::string& path, const std::string& root) {
  return path == root || (path.size() > root.size() && path.compare(0, root.size(), root) == 0 &&
                          path[root.size()] == '/');
}

bool shown(const std::vector<ViewEntry>& view, const std::string& path) {
  return std::any_of(view.begin(), view.end(), [&](const ViewEntry& entry) {
    return entry.kind == ViewEntry::Kind::kBind ? beneath_or_equal(path, entry.path)
                                                : entry.path == path;
  });
}

class ViewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::canonical(dir_.path()).string();
    fs::create_directories(root_ + "/agents/lib");
    fs::create_directories(root_ + "/agents/data/deep");
    for (const char* file :
         {"/agents/agent.sh", "/agents/lib/helper.sh", "/agents/proofline.db",
          "/agents/proofline.db-wal", "/agents/data/deep/x", "/agents/data/y", "/other"})
      test_support::write_file(root_ + file, "x");
    fs::create_symlink("lib/helper.sh", root_ + "/agents/link");
    ::mkfifo((root_ + "/agents/fifo").c_str(), 0600);
  }
  test_support::ScratchDirectory dir_{"proofline-view"};
  std::string root_;
};

TEST_F(ViewTest, AWholeRootWithNothingProtectedBeneathIsOneBind) {
  const auto view = view_of({root_ + "/agents"}, {root_ + "/other"});
  ASSERT_EQ(view.size(), 1u);
  EXPECT_EQ(view[0].kind, ViewEntry::Kind::kBind);
  EXPECT_EQ(view[0].path, root_ + "/agents");
  EXPECT_TRUE(view[0].directory);
}

TEST_F(ViewTest, ProtectedFilesAreLeftOutAndTheirDirectoriesDescended) {
  const std::vector<std::string> protect = {root_ + "/agents/proofline.db",
                                            root_ + "/agents/proofline.db-wal",
                                            root_ + "/agents/data/deep/x"};
  const auto view = view_of({root_ + "/agents"}, protect);
  for (const std::string& p : protect) EXPECT_FALSE(shown(view, p)) << p;
  for (const char* visible : {"/agents/agent.sh", "/agents/lib/helper.sh", "/agents/data/y"})
    EXPECT_TRUE(shown(view, root_ + visible)) << visible;
  // An ancestor of a protected path is never bound whole.
  for (const ViewEntry& entry : view) {
    for (const std::string& p : protect)
      EXPECT_FALSE(beneath_or_equal(p, entry.path)) << entry.path;
  }
  const auto link = std::find_if(view.begin(), view.end(), [&](const ViewEntry& e) {
    return e.path == root_ + "/agents/link";
  });
  ASSERT_NE(link, view.end());
  EXPECT_EQ(link->kind, ViewEntry::Kind::kSymlink);
  EXPECT_EQ(link->source, "lib/helper.sh");
  EXPECT_FALSE(shown(view, root_ + "/agents/fifo"));
}

TEST_F(ViewTest, ARootThatIsProtectedOrBeneathOneOrMissingShowsNothing) {
  EXPECT_TRUE(view_of({root_ + "/agents"}, {root_ + "/agents"}).empty());
  EXPECT_TRUE(view_of({root_ + "/agents/lib"}, {root_ + "/agents"}).empty());
  EXPECT_TRUE(view_of({root_ + "/missing"}, {}).empty());
  // Reached through a link, a protected directory is still protected.
  fs::create_symlink(root_ + "/agents", root_ + "/alias");
  EXPECT_TRUE(view_of({root_ + "/alias/lib"}, {root_ + "/agents"}).empty());
}

TEST_F(ViewTest, TheSystemViewHoldsNoSecretOfEtcAndTheHarmlessDevicesOnly) {
  const auto view = system_view({});
  for (const char* secret : {"/etc/shadow", "/etc/ssh", "/etc/ssl/private", "/root", "/home",
                             "/tmp", "/run", "/var", "/dev/sda", "/dev/shm", "/proc"})
    EXPECT_FALSE(shown(view, secret)) << secret;
  for (const char* needed : {"/usr/bin/env", "/etc/ld.so.cache", "/etc/passwd", "/dev/null"})
    if (fs::exists(needed)) {
      EXPECT_TRUE(shown(view, needed)) << needed;
    }
}

// The files of /etc everyone may read are copies taken once, with the host's mode less
// its write bits; a file of the view is never one the agent may not read on the host.
TEST_F(ViewTest, TheSystemViewCopiesTheFilesOfEtcEveryoneMayRead) {
  const auto view = system_view({});
  std::size_t copies = 0;
  for (const ViewEntry& entry : view) {
    if (entry.kind != ViewEntry::Kind::kFile) continue;
    ++copies;
    ASSERT_NE(entry.bytes, nullptr) << entry.path;
    EXPECT_EQ(entry.path.rfind("/etc/", 0), 0u) << entry.path;
    struct stat info {};
    ASSERT_EQ(::stat(entry.path.c_str(), &info), 0) << entry.path;
    EXPECT_TRUE(info.st_mode & S_IROTH) << entry.path;
    EXPECT_EQ(entry.mode, info.st_mode & 0555) << entry.path;
    EXPECT_EQ(*entry.bytes, test_support::read_file(entry.path)) << entry.path;
  }
  struct stat passwd {};
  if (::lstat("/etc/passwd", &passwd) == 0 && S_ISREG(passwd.st_mode) &&
      (passwd.st_mode & S_IROTH)) {
    EXPECT_GT(copies, 0u);
  }
}

}  // namespace
}  // namespace proofline::sandbox
