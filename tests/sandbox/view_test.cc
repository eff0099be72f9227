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

ViewEntry entry_of(ViewEntry::Kind kind, const std::string& path, const std::string& source = "",
                   bool directory = false) {
  ViewEntry entry;
  entry.kind = kind;
  entry.path = path;
  entry.source = source;
  entry.directory = directory;
  return entry;
}

// A view's /etc held on the host: its files (modes as given, whatever the umask), links
// and mount points written once, one read-only bind in their place, the binds kept after
// it, everything else where it was.
TEST_F(ViewTest, HeldOnHostWritesTheEntriesOnceAndBindsThemInTheirPlace) {
  const std::string bytes = "A\n";
  std::vector<ViewEntry> view{entry_of(ViewEntry::Kind::kBind, "/usr", "/usr", true)};
  view.push_back(entry_of(ViewEntry::Kind::kFile, "/etc/a"));
  view.back().bytes = &bytes;
  view.back().mode = 0444;
  view.push_back(entry_of(ViewEntry::Kind::kSymlink, "/etc/l", "a"));
  view.push_back(entry_of(ViewEntry::Kind::kBind, "/etc/d", root_ + "/agents", true));
  view.push_back(entry_of(ViewEntry::Kind::kFile, "/etc/sub/b"));
  view.back().mode = 0555;
  view.push_back(entry_of(ViewEntry::Kind::kBind, "/etc/sub/f", root_ + "/agents/tool"));
  view.push_back(entry_of(ViewEntry::Kind::kDevice, "/dev/null", "/dev/null"));
  const std::string held = root_ + "/held";
  fs::create_directory(held);
  const mode_t umask_before = ::umask(077);
  std::vector<ViewEntry> out;
  std::string error;
  const bool ok = held_on_host(view, "/etc", held, &out, &error);
  ::umask(umask_before);
  ASSERT_TRUE(ok) << error;
  std::vector<std::string> order;
  for (const ViewEntry& entry : out) order.push_back(entry.path);
  EXPECT_EQ(order, (std::vector<std::string>{"/usr", "/etc", "/etc/d", "/etc/sub/f", "/dev/null"}));
  EXPECT_EQ(out[1].kind, ViewEntry::Kind::kBind);
  EXPECT_EQ(out[1].source, held);
  EXPECT_TRUE(out[1].directory);
  EXPECT_EQ(out[2].source, root_ + "/agents");
  EXPECT_EQ(test_support::read_file(held + "/a"), "A\n");
  EXPECT_EQ(test_support::read_file(held + "/sub/b"), "");
  EXPECT_EQ(fs::read_symlink(held + "/l"), "a");
  EXPECT_TRUE(fs::is_directory(held + "/d") && fs::is_empty(held + "/d"));
  EXPECT_TRUE(fs::is_regular_file(held + "/sub/f") && fs::is_empty(held + "/sub/f"));
  auto mode = [](const std::string& path) {
    struct stat info {};
    EXPECT_EQ(::lstat(path.c_str(), &info), 0) << path;
    return info.st_mode & 07777;
  };
  EXPECT_EQ(mode(held), 0755u);
  EXPECT_EQ(mode(held + "/sub"), 0755u);
  EXPECT_EQ(mode(held + "/d"), 0755u);
  EXPECT_EQ(mode(held + "/a"), 0444u);
  EXPECT_EQ(mode(held + "/sub/b"), 0555u);
  // A view with nothing beneath the root: as it was, and nothing written.
  const std::string unused = root_ + "/unused";
  fs::create_directory(unused);
  std::vector<ViewEntry> unchanged;
  ASSERT_TRUE(held_on_host({view.front(), view.back()}, "/etc", unused, &unchanged, &error))
      << error;
  ASSERT_EQ(unchanged.size(), 2u);
  EXPECT_EQ(unchanged[0].path, "/usr");
  EXPECT_EQ(unchanged[1].path, "/dev/null");
  EXPECT_TRUE(fs::is_empty(unused));
  // A directory it cannot write: the reason names it, and the view is left as it was.
  std::vector<ViewEntry> untouched{view.front()};
  EXPECT_FALSE(held_on_host(view, "/etc", root_ + "/missing", &untouched, &error));
  EXPECT_NE(error.find(root_ + "/missing: cannot hold the view's /etc here"), std::string::npos)
      << error;
  EXPECT_EQ(untouched.size(), 1u);
}

}  // namespace
}  // namespace proofline::sandbox
