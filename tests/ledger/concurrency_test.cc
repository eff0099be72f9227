// Several processes appending to one ledger at once: 8 writers x 1000 appends,
// each append its own transaction. Nothing is lost, nothing is duplicated, the
// sequence has no gaps, and no writer ever sees SQLITE_BUSY.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <iostream>
#include <set>

#include "src/ledger/ledger.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

constexpr int kWriters = 8;
constexpr int kAppendsPerWriter = 1000;

[[noreturn]] void write_entries(const std::string& path, int writer, int start_gate) {
  char go;
  if (::read(start_gate, &go, 1) < 0) ::_exit(2);  // returns 0 when the parent opens the gate
  std::unique_ptr<Ledger> ledger;
  Status status = Ledger::open(path, Options(), &ledger);
  for (int i = 0; status.ok() && i < kAppendsPerWriter; ++i) {
    NewEntry entry;
    entry.kind = EntryKind::kVerdict;
    entry.claim_id = "writer-" + std::to_string(writer);
    entry.payload = {{"writer", writer}, {"i", i}};
    status = ledger->append(entry, nullptr);
  }
  if (!status.ok()) {
    std::cerr << "writer " << writer << ": " << status.to_string() << "\n";
    ::_exit(1);
  }
  ::_exit(0);
}

TEST(ConcurrencyTest, EightProcessesAppendingAThousandEachLoseAndDuplicateNothing) {
  testing::TempDir dir(/*prefer_memory=*/true);
  const std::string path = dir.file("proofline.db");
  testing::open_ledger(path);
  int gate[2];
  ASSERT_EQ(::pipe(gate), 0);
  std::vector<pid_t> children;
  for (int writer = 0; writer < kWriters; ++writer) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(gate[1]);
      write_entries(path, writer, gate[0]);
    }
    children.push_back(child);
  }
  ::close(gate[0]);
  ::close(gate[1]);  // all writers start together
  for (pid_t child : children) {
    int wait_status = 0;
    ASSERT_EQ(::waitpid(child, &wait_status, 0), child);
    EXPECT_TRUE(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0)
        << "a writer failed (its status is on stderr)";
  }

  auto ledger = testing::open_reader(path);
  const VerifyReport report = ledger->verify();
  ASSERT_TRUE(report.status.ok()) << report.status.to_string();
  EXPECT_EQ(report.entries_checked, std::uint64_t{kWriters} * kAppendsPerWriter);
  std::set<std::pair<int, int>> seen;
  std::vector<int> last_i(kWriters, -1);
  std::uint64_t expected_seq = 0;
  ASSERT_LEDGER_OK(ledger->for_each([&](const Entry& entry) {
    EXPECT_EQ(entry.seq, expected_seq++);
    const nlohmann::json payload = entry.payload_json();
    const int writer = payload["writer"].get<int>();
    const int i = payload["i"].get<int>();
    EXPECT_TRUE(seen.emplace(writer, i).second) << "duplicate " << writer << "/" << i;
    EXPECT_GT(i, last_i[writer]) << "writer " << writer << "'s appends out of order";
    last_i[writer] = i;
    return true;
  }));
  EXPECT_EQ(seen.size(), std::size_t{kWriters} * kAppendsPerWriter);
}

}  // namespace
}  // namespace proofline::ledger
