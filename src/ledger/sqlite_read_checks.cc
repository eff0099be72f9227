// What a reader is given is what the key signed: every entry get() and for_each()
// return is tied to the latest signed checkpoint's root, not only to its own stored
// leaf hash. A co-researcher without the key who edits a payload together with its
// leaf hash (and, if they like, every stored subtree and head) cannot make the
// root come out as the signed one.
//
//   a whole read (for_each of every entry): the root of the leaves read, O(n)
//       hashing once, is the checkpoint's root at its size;
//   a partial read (get, for_each of one claim): an RFC 9162 inclusion proof of
//       each entry in the checkpoint's tree, O(log n) stored hashes each;
//   a read that stops early: an RFC 9162 consistency proof from the tree of the
//       entries read to the checkpoint's tree.
// An entry beyond the checkpoint is one no signature covers: refused when the
// ledger holds a checkpoint or the reader was given a log key.
#include "src/ledger/checkpoint.h"
#include "src/ledger/merkle.h"
#include "src/ledger/sqlite_ledger.h"

namespace proofline::ledger::internal {
namespace {

std::string entries_text(std::uint64_t first, std::uint64_t end) {
  return end - first == 1 ? "entry " + std::to_string(first)
                          : "entries " + std::to_string(first) + ".." + std::to_string(end - 1);
}

}  // namespace

Status SqliteLedger::load_read_anchor(ReadAnchor* anchor) {
  *anchor = ReadAnchor{};
  if (!connection_.options().check_leaves) return Status::success();
  std::optional<StoredCheckpoint> latest;
  Status status = latest_checkpoint(&latest);
  if (!status.ok()) return status;
  if (!latest) {
    // A reader given the log key expects a signed ledger: none of its entries is
    // covered. Without a key, an unsigned ledger has only its leaf hashes.
    if (connection_.options().verifier) {
      anchor->checked = true;
      anchor->name = "a signed checkpoint (the ledger has none)";
    }
    return Status::success();
  }
  anchor->name = "the latest signed checkpoint (size " + std::to_string(latest->size) + ", " +
                 latest->time + ")";
  const std::string where = connection_.path() + ": " + anchor->name;
  SignedCheckpoint parsed;
  status = parse_signed_checkpoint(latest->note, where, &parsed);
  const std::optional<note::Verifier> key = log_key();
  if (status.ok() && key && latest->note != read_trusted_note_) {
    status = check_log_signature(parsed, *key, where);
  }
  if (!status.ok()) return Status::corruption(status.message());
  if (parsed.body.size != latest->size || parsed.body.root != latest->root) {
    return Status::corruption(where + ": its size or root column differs from the signed note");
  }
  if (key) read_trusted_note_ = latest->note;
  anchor->checked = true;
  anchor->size = latest->size;
  anchor->root = latest->root;
  return Status::success();
}

Status SqliteLedger::check_covered(const Entry& entry, const ReadAnchor& anchor) const {
  if (!anchor.checked || entry.seq < anchor.size) return Status::success();
  return Status::corruption(connection_.path() + ": entry " + std::to_string(entry.seq) +
                                " is not covered by a signed checkpoint (" + anchor.name +
                                "): proofline did not write it, or its checkpoints were deleted "
                                "(run proofline verify; --unverified reads it anyway)",
                            entry.seq);
}

Status SqliteLedger::check_included(const Entry& entry, const ReadAnchor& anchor) {
  if (!anchor.checked) return Status::success();
  Status status = check_covered(entry, anchor);
  if (!status.ok()) return status;
  std::vector<Hash> proof;
  Status source_status;
  const bool built =
      merkle::inclusion_proof(entry.seq, anchor.size, tree_.subtrees(&source_status), &proof);
  if (built &&
      merkle::verify_inclusion(entry.seq, anchor.size, entry.leaf_hash, proof, anchor.root)) {
    return Status::success();
  }
  const std::string why = built ? "" : " (" + source_status.message() + ")";
  return Status::corruption(connection_.path() + ": entry " + std::to_string(entry.seq) +
                                ": its leaf hash is not in the tree " + anchor.name +
                                " signed: the entry was rewritten with its leaf hash" + why +
                                " (run proofline verify; --unverified reads it anyway)",
                            entry.seq);
}

Status SqliteLedger::check_read_prefix(const merkle::Frontier& tree, const ReadAnchor& anchor,
                                       bool read_to_the_end) {
  if (!anchor.checked || anchor.size == 0) return Status::success();
  const std::uint64_t read = tree.size();
  if (read_to_the_end && read < anchor.size) {
    return Status::corruption(connection_.path() + ": " + anchor.name + " covers " +
                                  std::to_string(anchor.size) + " entries but the ledger has " +
                                  std::to_string(read) + ": entries were deleted",
                              read);
  }
  bool agrees = false;
  if (read >= anchor.size) {
    agrees = tree.root() == anchor.root;
  } else {
    std::vector<Hash> proof;
    Status source_status;
    agrees = merkle::consistency_proof(read, anchor.size, tree_.subtrees(&source_status), &proof) &&
             merkle::verify_consistency(read, anchor.size, tree.root(), anchor.root, proof);
  }
  return agrees ? Status::success() : locate_rewritten(anchor);
}

Status SqliteLedger::locate_rewritten(const ReadAnchor& anchor) {
  // The older checkpoints (one per job when `run` signs) narrow the blame to the
  // entries between the last one whose root the stored leaves still give and the
  // first one whose root they do not.
  std::uint64_t good = 0;
  std::uint64_t bad = anchor.size;
  {
    Statement sizes;
    if (sizes.prepare(connection_.db(),
                      "SELECT size, root FROM checkpoints WHERE size <= ?1 ORDER BY size") ==
        SQLITE_OK) {
      sizes.bind_int64(1, static_cast<std::int64_t>(anchor.size));
      StatementReset reset_leaves(&select_leaf_range_);
      select_leaf_range_.bind_int64(1, 0);
      select_leaf_range_.bind_int64(2, static_cast<std::int64_t>(anchor.size));
      merkle::Frontier tree;
      bool leaves_left = true;
      while (sizes.step() == SQLITE_ROW) {
        const std::uint64_t size = static_cast<std::uint64_t>(sizes.column_int64(0));
        Hash root{};
        if (!sizes.column_hash(1, &root)) continue;
        while (leaves_left && tree.size() < size) {
          Hash leaf{};
          leaves_left =
              select_leaf_range_.step() == SQLITE_ROW &&
              select_leaf_range_.column_int64(0) == static_cast<std::int64_t>(tree.size()) &&
              select_leaf_range_.column_hash(1, &leaf);
          if (leaves_left) tree.add(leaf);
        }
        if (tree.size() < size) break;
        if (tree.root() != root) {
          bad = size;
          break;
        }
        good = size;
      }
    }
  }
  if (good >= bad) good = 0;
  return Status::corruption(connection_.path() + ": " + entries_text(good, bad) +
                                ": the leaf hashes read do not give the root " + anchor.name +
                                " signed: entries were rewritten with their leaf hashes (run "
                                "proofline verify; --unverified reads them anyway)",
                            good);
}

}  // namespace proofline::ledger::internal
