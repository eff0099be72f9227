// Bad files and hostile environments, after LevelDB's fault_injection_test: a full
// disk, a read-only file or directory, a file that is not a ledger, a ledger of a
// newer schema. Each gives one clear line naming the file, and nothing is
// half-written.
#include <grp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <iterator>

#include "src/ledger/ledger.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using testing::TempDir;

constexpr uid_t kNobody = 65534;

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void expect_one_line_about(const Status& status, const std::string& path, const std::string& why) {
  EXPECT_EQ(status.message().rfind(path + ": ", 0), 0u) << status.message();
  EXPECT_NE(status.message().find(why), std::string::npos) << status.message();
  EXPECT_EQ(status.message().find('\n'), std::string::npos) << status.message();
}

// Runs `body` in a child process without root's power to ignore file modes, so
// permission tests mean the same as a user and as root (CI containers run as
// root). `body` returns "" on success or what went wrong.
void run_unprivileged(const std::function<std::string()>& body) {
  int pipe_ends[2];
  ASSERT_EQ(::pipe(pipe_ends), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_ends[0]);
    std::string failure;
    if (::geteuid() == 0 &&
        (::setgroups(0, nullptr) != 0 || ::setgid(kNobody) != 0 || ::setuid(kNobody) != 0)) {
      failure = "cannot drop root privileges";
    }
    if (failure.empty()) failure = body();
    if (::write(pipe_ends[1], failure.data(), failure.size()) < 0) ::_exit(2);
    ::_exit(failure.empty() ? 0 : 1);
  }
  ::close(pipe_ends[1]);
  std::string failure;
  char buffer[512];
  ssize_t n;
  while ((n = ::read(pipe_ends[0], buffer, sizeof buffer)) > 0) failure.append(buffer, n);
  ::close(pipe_ends[0]);
  int wait_status = 0;
  ASSERT_EQ(::waitpid(child, &wait_status, 0), child);
  EXPECT_TRUE(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0) << failure;
}

std::string check(bool condition, const std::string& what) { return condition ? "" : what; }

void make_ledger(const std::string& path, int entries) {
  auto ledger = testing::open_ledger(path);
  ASSERT_TRUE(ledger);
  for (int i = 0; i < entries; ++i)
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", i), nullptr));
}

TEST(FaultInjectionTest, FullDiskRefusesTheBatchAndLeavesTheLedgerAsItWas) {
  TempDir dir;
  const std::string path = dir.file("proofline.db");
  make_ledger(path, 5);
  Options capped;
  capped.max_page_count = std::stoll(testing::raw_query(path, "PRAGMA page_count")) + 2;
  auto ledger = testing::open_ledger(path, capped);
  ASSERT_TRUE(ledger);
  std::vector<NewEntry> batch;
  for (int i = 0; i < 300; ++i) {
    NewEntry entry = testing::verdict("big", i);
    entry.payload["padding"] = std::string(400, 'p');
    batch.push_back(std::move(entry));
  }
  const Status status = ledger->append_batch(batch, nullptr);
  EXPECT_TRUE(status.is_io_error()) << status.to_string();
  expect_one_line_about(status, path, "full");
  ledger.reset();

  auto reader = testing::open_reader(path);
  std::uint64_t size = 0;
  ASSERT_LEDGER_OK(reader->size(&size));
  EXPECT_EQ(size, 5u);
  EXPECT_TRUE(reader->verify().status.ok());
  EXPECT_EQ(testing::raw_query(path, "PRAGMA integrity_check"), "ok");
}

TEST(FaultInjectionTest, ReadOnlyFileIsRefusedForWritingAndStillVerifies) {
  TempDir dir;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0777), 0);  // the directory is not the point here
  const std::string path = dir.file("proofline.db");
  make_ledger(path, 3);
  ASSERT_EQ(::chmod(path.c_str(), 0444), 0);
  const std::string before = file_bytes(path);
  run_unprivileged([&]() -> std::string {
    std::unique_ptr<Ledger> ledger;
    Status status = Ledger::open(path, Options(), &ledger);
    std::string failure = check(status.is_io_error(), "writable open: " + status.to_string());
    if (failure.empty()) {
      failure =
          check(status.message() == path + ": cannot write to the ledger: the file is read-only",
                status.message());
    }
    Options read_only;
    read_only.read_only = true;
    status = Ledger::open(path, read_only, &ledger);
    if (failure.empty()) failure = check(status.ok(), "read-only open: " + status.to_string());
    if (failure.empty())
      failure = check(ledger->verify().status.ok(), "verify of a read-only file");
    return failure;
  });
  EXPECT_EQ(file_bytes(path), before);
}

TEST(FaultInjectionTest, ReadOnlyDirectoryIsRefusedForWritingAndStillVerifies) {
  TempDir dir;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0755), 0);
  const std::string sealed = dir.file("sealed");
  ASSERT_EQ(::mkdir(sealed.c_str(), 0755), 0);
  const std::string path = sealed + "/proofline.db";
  make_ledger(path, 3);
  ASSERT_EQ(::chmod(path.c_str(), 0666), 0);  // the file itself is writable
  ASSERT_EQ(::chmod(sealed.c_str(), 0555), 0);
  const std::string before = file_bytes(path);
  run_unprivileged([&]() -> std::string {
    std::unique_ptr<Ledger> ledger;
    Status status = Ledger::open(path, Options(), &ledger);
    std::string failure = check(status.is_io_error(), "writable open: " + status.to_string());
    if (failure.empty()) {
      failure = check(
          status.message().find("directory " + sealed + " is not writable") != std::string::npos,
          status.message());
    }
    Options read_only;
    read_only.read_only = true;
    status = Ledger::open(path, read_only, &ledger);
    if (failure.empty()) failure = check(status.ok(), "read-only open: " + status.to_string());
    if (failure.empty()) {
      const VerifyReport report = ledger->verify();
      failure = check(report.status.ok() && report.entries_checked == 3,
                      "verify in a read-only directory: " + report.status.to_string());
    }
    return failure;
  });
  EXPECT_EQ(file_bytes(path), before);
}

TEST(FaultInjectionTest, TextFileIsNotALedgerAndIsLeftUntouched) {
  TempDir dir;
  const std::string path = dir.file("notes.txt");
  { std::ofstream(path) << "these are not the entries you are looking for\n"; }
  const std::string before = file_bytes(path);
  for (bool read_only : {false, true}) {
    Options options;
    options.read_only = read_only;
    std::unique_ptr<Ledger> ledger;
    const Status status = Ledger::open(path, options, &ledger);
    EXPECT_TRUE(status.is_invalid_argument()) << status.to_string();
    expect_one_line_about(status, path, "not a proofline ledger");
  }
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
}

TEST(FaultInjectionTest, OtherSqliteDatabaseIsNotALedgerAndIsLeftUntouched) {
  TempDir dir;
  const std::string path = dir.file("other.db");
  ASSERT_EQ(testing::raw_sql(path, "CREATE TABLE photos (id INTEGER PRIMARY KEY, name TEXT)"), "");
  const std::string before = file_bytes(path);
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::open(path, Options(), &ledger);
  EXPECT_TRUE(status.is_invalid_argument()) << status.to_string();
  expect_one_line_about(status, path, "not a proofline ledger");
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_EQ(testing::raw_query(path, "PRAGMA journal_mode"), "delete");
}

TEST(FaultInjectionTest, DirectoryIsNotALedger) {
  TempDir dir;
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::open(dir.path(), Options(), &ledger);
  EXPECT_TRUE(status.is_invalid_argument()) << status.to_string();
  expect_one_line_about(status, dir.path(), "directory");
}

TEST(FaultInjectionTest, NewerSchemaIsRefusedWithTheVersions) {
  TempDir dir;
  const std::string path = dir.file("proofline.db");
  make_ledger(path, 2);
  const std::string newer = std::to_string(Ledger::kSchemaVersion + 1);
  ASSERT_EQ(testing::raw_sql(
                path, "UPDATE meta SET value = '" + newer + "' WHERE key = 'schema_version'"),
            "");
  for (bool read_only : {false, true}) {
    Options options;
    options.read_only = read_only;
    std::unique_ptr<Ledger> ledger;
    const Status status = Ledger::open(path, options, &ledger);
    EXPECT_TRUE(status.is_not_supported()) << status.to_string();
    expect_one_line_about(status, path,
                          "schema version " + newer + " is newer than this build reads (" +
                              std::to_string(Ledger::kSchemaVersion) + ")");
  }
}

TEST(FaultInjectionTest, MissingFileIsNotCreatedWhenCreationIsOff) {
  TempDir dir;
  const std::string path = dir.file("absent.db");
  for (bool read_only : {false, true}) {
    Options options;
    options.read_only = read_only;
    options.create_if_missing = false;
    std::unique_ptr<Ledger> ledger;
    const Status status = Ledger::open(path, options, &ledger);
    // The caller named a path with no ledger: NotFound, not the system failing.
    EXPECT_TRUE(status.is_not_found()) << status.to_string();
    expect_one_line_about(status, path, "does not exist");
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(FaultInjectionTest, ALedgerInADirectoryThatIsNotThereIsNotFound) {
  TempDir dir;
  const std::string path = dir.file("missing/proofline.db");
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::open(path, Options(), &ledger);
  EXPECT_TRUE(status.is_not_found()) << status.to_string();
  expect_one_line_about(status, path, "no directory " + dir.file("missing"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing")));
}

}  // namespace
}  // namespace proofline::ledger
