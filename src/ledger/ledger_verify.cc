// Verify: recompute the ledger from its stored fields and compare it with every
// hash and head it records. Kept apart from sqlite_ledger.cc because it changes
// when the checks change, not when the storage does.
#include <algorithm>
#include <stdexcept>

#include "src/ledger/merkle.h"
#include "src/ledger/sqlite_ledger.h"
#include "src/ledger/utc_time.h"

namespace proofline::ledger::internal {
namespace {

// A head the recomputed tree must reproduce when it reaches `head.size` leaves.
struct Checkpoint {
  TreeHead head;
  std::string name;  // how the message refers to it
};

std::string head_text(const TreeHead& head) {
  return std::to_string(head.size) + ":" + to_hex(head.root);
}

}  // namespace

VerifyReport SqliteLedger::verify(const std::optional<TreeHead>& expected) {
  // One read transaction: the entries and the heads are the same snapshot even
  // while other processes append.
  Status status = exec("BEGIN", "cannot read");
  if (!status.ok()) {
    VerifyReport report;
    report.status = status;
    return report;
  }
  struct EndRead {
    SqliteLedger* ledger;
    ~EndRead() { ledger->rollback(); }
  } end_read{this};
  // The signed checkpoints are checked in size order. Read in id order they need no
  // sort of every row; when sizes never decrease with id that is the same order, so
  // a pass that succeeds is the size-order pass. Any failure (a decreasing size is
  // one) is decided by a second pass in size order over the same snapshot, so that
  // the error named is the one the size order meets first.
  VerifyReport report = verify_pass(expected, /*checkpoints_in_id_order=*/true);
  if (!report.status.ok()) report = verify_pass(expected, /*checkpoints_in_id_order=*/false);
  return report;
}

VerifyReport SqliteLedger::verify_pass(const std::optional<TreeHead>& expected,
                                       bool checkpoints_in_id_order) {
  VerifyReport report;
  const std::string& file = path_;
  Status status;
  std::vector<TreeHead> stored;
  status = stored_heads(&stored);
  if (!status.ok()) {
    report.status = status;
    return report;
  }
  std::vector<Checkpoint> checkpoints;
  for (const TreeHead& head : stored) {
    checkpoints.push_back({head, "stored head " + head_text(head) + " (" + head.time + ")"});
  }
  if (expected) {
    checkpoints.push_back({*expected, "the given head " + head_text(*expected)});
  }
  // Signed checkpoints, streamed in size order beside the entries: each one's
  // root against the tree at its size, the signatures of those sampled_signatures
  // picks (every one with Options::verify_all_signatures).
  SignedCheckpointScan signed_checkpoints;
  status = start_checkpoint_scan(&signed_checkpoints, &report, checkpoints_in_id_order);
  if (!status.ok()) {
    report.status = status;
    return report;
  }
  // The stored subtree hashes, each compared below with the one the leaves give.
  std::vector<std::vector<Hash>> stored_subtrees;
  status = load_stored_subtrees(&stored_subtrees);
  if (!status.ok()) {
    report.status = status;
    return report;
  }
  Status subtree_status;
  const std::function<void(const merkle::Subtree&)> check_subtree =
      [&](const merkle::Subtree& subtree) {
        if (subtree.height < merkle::kStoredMinHeight || !subtree_status.ok()) return;
        const auto& level = stored_subtrees[static_cast<std::size_t>(subtree.height)];
        // Past the last signed checkpoint a missing subtree is an unsigned entry,
        // which the coverage check below names.
        if (subtree.index >= level.size() && signed_checkpoints.count > 0 &&
            ((subtree.index + 1) << subtree.height) > signed_checkpoints.latest_size) {
          return;
        }
        if (subtree.index >= level.size() || level[subtree.index] != subtree.hash) {
          const std::uint64_t first = subtree.index << subtree.height;
          subtree_status = Status::corruption(
              file + ": stored subtree hash (height " + std::to_string(subtree.height) +
                  ", entries " + std::to_string(first) + ".." +
                  std::to_string(first + (std::uint64_t{1} << subtree.height) - 1) +
                  (subtree.index >= level.size() ? ") is missing"
                                                 : ") does not match the entries") +
                  ": entries were added or subtree hashes rewritten without the ledger's writer",
              first);
        }
      };
  std::stable_sort(
      checkpoints.begin(), checkpoints.end(),
      [](const Checkpoint& a, const Checkpoint& b) { return a.head.size < b.head.size; });
  std::size_t next_checkpoint = 0;

  merkle::Frontier tree;
  // Checks every checkpoint of the size the tree has now reached.
  auto check_checkpoints = [&]() -> Status {
    while (next_checkpoint < checkpoints.size() &&
           checkpoints[next_checkpoint].head.size == tree.size()) {
      const Checkpoint& checkpoint = checkpoints[next_checkpoint++];
      const Hash root = tree.root();
      if (root != checkpoint.head.root) {
        return Status::corruption(file + ": " + checkpoint.name + " does not match entries 0.." +
                                  std::to_string(tree.size()) + " (their root is " + to_hex(root) +
                                  "): the head or earlier entries were rewritten");
      }
      ++report.heads_checked;
    }
    return check_checkpoints_at(tree, &signed_checkpoints);
  };

  Statement& rows = select_all_;
  StatementReset reset(&rows);
  Entry entry;
  int rc;
  while ((rc = rows.step()) == SQLITE_ROW) {
    const std::uint64_t seq = tree.size();
    status = check_checkpoints();
    if (!status.ok()) break;
    const std::int64_t stored_seq = rows.column_int64(0);
    if (stored_seq != static_cast<std::int64_t>(seq)) {
      status = Status::corruption(file + ": entry " + std::to_string(seq) +
                                      " is missing (the next stored entry is " +
                                      std::to_string(stored_seq) + "): entries were deleted",
                                  seq);
      break;
    }
    status = read_entry_row(rows, &entry, /*verify_leaf=*/true);
    if (!status.ok()) break;
    auto where = [&file, seq] { return file + ": entry " + std::to_string(seq); };
    if (entry.kind == EntryKind::kTreeHead) {
      // A tree_head entry records the head of the entries before it.
      nlohmann::json recorded = nlohmann::json::parse(entry.payload, nullptr, false);
      Hash recorded_root{};
      const bool well_formed = recorded.is_object() && recorded.contains("size") &&
                               recorded["size"].is_number_unsigned() && recorded.contains("root") &&
                               recorded["root"].is_string() &&
                               from_hex(recorded["root"].get<std::string>(), &recorded_root);
      if (!well_formed || recorded["size"].get<std::uint64_t>() != seq) {
        status = Status::corruption(
            where() + ": tree_head payload is not {size: " + std::to_string(seq) + ", root: HEX}",
            seq);
        break;
      }
      const Hash root = tree.root();
      if (root != recorded_root) {
        status = Status::corruption(where() + ": tree_head records root " + to_hex(recorded_root) +
                                        " but entries 0.." + std::to_string(seq) + " give " +
                                        to_hex(root) + ": earlier entries were rewritten",
                                    seq);
        break;
      }
      ++report.heads_checked;
    }
    tree.add(entry.leaf_hash, check_subtree);
    if (!subtree_status.ok()) {
      status = subtree_status;
      break;
    }
  }
  if (status.ok() && rc != SQLITE_DONE) {
    const std::uint64_t seq = tree.size();
    status = Status::corruption(file + ": entry " + std::to_string(seq) +
                                    ": cannot be read: " + sqlite3_errmsg(db_.get()) +
                                    " (the file is damaged or truncated)",
                                seq);
  }
  report.entries_checked = tree.size();
  if (status.ok()) status = check_checkpoints();
  if (status.ok() && signed_checkpoints.has_row) {
    status = Status::corruption(
        file + ": signed checkpoint " + std::to_string(signed_checkpoints.row.id) + " covers " +
            std::to_string(signed_checkpoints.row.size) + " entries but the ledger has " +
            std::to_string(tree.size()) + ": entries from " + std::to_string(tree.size()) +
            " on were deleted or the file was truncated",
        tree.size());
  }
  if (status.ok() && next_checkpoint < checkpoints.size()) {
    const Checkpoint& beyond = checkpoints[next_checkpoint];
    status = Status::corruption(
        file + ": " + beyond.name + " covers " + std::to_string(beyond.head.size) +
            " entries but the ledger has " + std::to_string(tree.size()) + ": entries from " +
            std::to_string(tree.size()) + " on were deleted or the file was truncated",
        tree.size());
  }
  if (status.ok())
    status = check_coverage(tree.size(), stored_subtrees, signed_checkpoints, &report);
  // Everything the hashes cover is intact; an altered constraint or trigger is
  // still tampering.
  if (status.ok()) status = check_schema_text();
  report.status = status;
  if (status.ok()) {
    report.head.size = tree.size();
    report.head.root = tree.root();
    report.head.time = utc_now_iso8601();
  }
  return report;
}

}  // namespace proofline::ledger::internal
