// Verify: recompute the ledger from its stored fields and compare it with every
// hash and head it records. Kept apart from sqlite_ledger.cc because it changes
// when the checks change, not when the storage does.
#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "src/ledger/merkle.h"
#include "src/ledger/schema_check.h"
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

// The tree of the fast pass, built on a second thread that checks there every root
// and stored subtree hash the pass expects of it, while the calling thread reads
// and checks the rows: the node hashes of each checkpoint's root are half the work
// at a checkpoint per entry. A failure is only flagged; verify() then decides it
// with the sequential pass, which names it. Items go in blocks through a bounded
// queue, so nothing is allocated per entry.
class TreeWorker {
 public:
  /// `subtree_ok` runs on the worker thread for every subtree a leaf completes.
  explicit TreeWorker(std::function<bool(const merkle::Subtree&)> subtree_ok)
      : subtree_ok_(std::move(subtree_ok)), completed_([this](const merkle::Subtree& subtree) {
          if (!subtree_ok_(subtree)) failed_.store(true, std::memory_order_relaxed);
        }) {
    free_.reserve(kBlocks);
    filled_.reserve(kBlocks);
    for (Block& block : blocks_) free_.push_back(&block);
    filling_ = take_free();
    thread_ = std::thread([this] { run(); });
  }
  TreeWorker(const TreeWorker&) = delete;
  TreeWorker& operator=(const TreeWorker&) = delete;
  ~TreeWorker() { stop(); }

  /// The tree, once the leaves before are added, must have root `root`.
  void expect_root(const Hash& root) { push(Item{root, Kind::kRoot}); }
  void add_leaf(const Hash& leaf) { push(Item{leaf, Kind::kLeaf}); }
  /// Recomputes `entry`'s leaf hash as SqliteLedger::check_leaf does (a failure is
  /// flagged), then adds its stored leaf hash.
  void check_and_add(const Entry& entry) {
    const std::size_t bytes = entry.claim_id.size() + entry.time.size() + entry.payload.size();
    if (bytes > kArenaBytes / 4) {
      // Rare and large: checked here, on the calling thread.
      try {
        const Hash recomputed = merkle::leaf_hash(entry_bytes(entry));
        if (recomputed != entry.leaf_hash) failed_.store(true, std::memory_order_relaxed);
      } catch (const std::invalid_argument&) {
        failed_.store(true, std::memory_order_relaxed);
      }
      add_leaf(entry.leaf_hash);
      return;
    }
    if (filling_->arena_used + bytes > kArenaBytes) next_block();
    Item item{entry.leaf_hash, Kind::kEntry, entry.kind, entry.seq};
    if (entry.claims_map) {
      item.has_map = true;
      item.map = *entry.claims_map;
    }
    item.at = static_cast<std::uint32_t>(filling_->arena_used);
    item.claim_id_size = static_cast<std::uint32_t>(entry.claim_id.size());
    item.time_size = static_cast<std::uint32_t>(entry.time.size());
    item.payload_size = static_cast<std::uint32_t>(entry.payload.size());
    char* out = filling_->arena.get() + filling_->arena_used;
    for (const std::string* text : {&entry.claim_id, &entry.time, &entry.payload}) {
      std::memcpy(out, text->data(), text->size());
      out += text->size();
    }
    filling_->arena_used += bytes;
    push(item);
  }
  /// Whether a check has failed so far (the rest are still pending).
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  /// Waits for every item; false when a check failed, else the tree's size and root.
  bool finish(std::uint64_t* size, Hash* root) {
    stop();
    if (failed()) return false;
    *size = tree_.size();
    *root = tree_.root();
    return true;
  }

 private:
  static constexpr std::size_t kItems = 4096;
  static constexpr std::size_t kBlocks = 8;
  static constexpr std::size_t kArenaBytes = std::size_t{1} << 20;
  // A root to expect, a leaf to add, or an entry whose leaf is to be recomputed
  // from its fields (held in the block's arena) and then added.
  enum class Kind : std::uint8_t { kRoot, kLeaf, kEntry };
  struct Item {
    Hash hash;
    Kind kind;
    EntryKind entry_kind = EntryKind::kVerdict;
    std::uint64_t seq = 0;
    std::uint32_t at = 0;  // claim id, time and payload, one after another in the arena
    std::uint32_t claim_id_size = 0, time_size = 0, payload_size = 0;
    bool has_map = false;  // the leaf carries the claims map root `map`
    Hash map{};
  };
  struct Block {
    std::array<Item, kItems> items;
    std::size_t count = 0;
    std::unique_ptr<char[]> arena{new char[kArenaBytes]};
    std::size_t arena_used = 0;
  };

  void push(const Item& item) {
    filling_->items[filling_->count++] = item;
    if (filling_->count == kItems) next_block();
  }
  void next_block() {
    hand_over(filling_);
    filling_ = take_free();
  }
  void check_entry(const Item& item) {
    claim_id_.assign(arena_text(item, 0, item.claim_id_size));
    time_.assign(arena_text(item, item.claim_id_size, item.time_size));
    payload_.assign(arena_text(item, item.claim_id_size + item.time_size, item.payload_size));
    const Hash recomputed = merkle::leaf_hash(entry_bytes(
        item.seq, item.entry_kind, claim_id_, time_, payload_, item.has_map ? &item.map : nullptr));
    if (recomputed != item.hash) failed_.store(true, std::memory_order_relaxed);
    tree_.add(item.hash, completed_);
  }
  std::string_view arena_text(const Item& item, std::size_t offset, std::size_t size) const {
    return {processing_->arena.get() + item.at + offset, size};
  }
  void hand_over(Block* block) {
    std::lock_guard<std::mutex> lock(mutex_);
    filled_.push_back(block);
    changed_.notify_all();
  }
  Block* take_free() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !free_.empty(); });
    Block* block = free_.back();
    free_.pop_back();
    block->count = 0;
    block->arena_used = 0;
    return block;
  }
  void stop() {
    if (!thread_.joinable()) return;
    hand_over(filling_);
    filling_ = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
      changed_.notify_all();
    }
    thread_.join();
  }
  void run() {
    for (;;) {
      Block* block = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return !filled_.empty() || done_; });
        if (filled_.empty()) return;
        block = filled_.front();
        filled_.erase(filled_.begin());
      }
      if (!failed()) process(*block);
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(block);
      changed_.notify_all();
    }
  }
  void process(const Block& block) {
    processing_ = &block;
    try {
      for (std::size_t i = 0; i < block.count; ++i) {
        const Item& item = block.items[i];
        if (item.kind != Kind::kRoot) {
          if (item.kind == Kind::kEntry) {
            check_entry(item);
          } else {
            tree_.add(item.hash, completed_);
          }
          have_root_ = false;
          continue;
        }
        if (!have_root_) {
          root_ = tree_.root();
          have_root_ = true;
        }
        if (root_ != item.hash) failed_.store(true, std::memory_order_relaxed);
      }
    } catch (const std::exception&) {
      // Fields that are not valid UTF-8 (std::invalid_argument), or OpenSSL
      // failed: the sequential pass meets it again and reports it.
      failed_.store(true, std::memory_order_relaxed);
    }
  }

  const std::function<bool(const merkle::Subtree&)> subtree_ok_;
  const std::function<void(const merkle::Subtree&)> completed_;
  std::array<Block, kBlocks> blocks_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Block*> free_;    // under mutex_
  std::vector<Block*> filled_;  // under mutex_, oldest first
  bool done_ = false;           // under mutex_
  Block* filling_ = nullptr;    // the calling thread's
  std::atomic<bool> failed_{false};
  merkle::Frontier tree_;  // the worker's until stop()
  const Block* processing_ = nullptr;
  std::string claim_id_, time_, payload_;  // the worker's, reused
  Hash root_{};
  bool have_root_ = false;
  std::thread thread_;
};

}  // namespace

VerifyReport SqliteLedger::verify(const std::optional<TreeHead>& expected) {
  // One read transaction: the entries and the heads are the same snapshot even
  // while other processes append.
  Status status = connection_.exec("BEGIN", "cannot read");
  if (!status.ok()) {
    VerifyReport report;
    report.status = status;
    return report;
  }
  struct EndRead {
    SqliteLedger* ledger;
    ~EndRead() { ledger->connection_.rollback(); }
  } end_read{this};
  // The fast pass reads the signed checkpoints in id order, which needs no sort of
  // every row and is the size order when sizes never decrease with id, and builds
  // the tree on a second thread (TreeWorker). It makes every check the sequential
  // pass makes, so a fast pass that succeeds is a sequential one that does. Any
  // failure (a decreasing size is one) is decided by the sequential pass in size
  // order over the same snapshot, which names the first error in that order.
  VerifyReport report = verify_pass(expected, /*fast=*/true);
  if (!report.status.ok()) report = verify_pass(expected, /*fast=*/false);
  return report;
}

VerifyReport SqliteLedger::verify_pass(const std::optional<TreeHead>& expected, bool fast) {
  VerifyReport report;
  const std::string& file = connection_.path();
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
  status = start_checkpoint_scan(&signed_checkpoints, &report, /*in_id_order=*/fast);
  if (!status.ok()) {
    report.status = status;
    return report;
  }
  // The stored subtree hashes, each compared below with the one the leaves give.
  std::vector<std::vector<Hash>> stored_subtrees;
  status = tree_.load_stored(&stored_subtrees);
  if (!status.ok()) {
    report.status = status;
    return report;
  }
  // Runs on the fast pass's worker thread: reads only what is fixed before it starts.
  const std::uint64_t signed_count = signed_checkpoints.count;
  const std::uint64_t latest_size = signed_checkpoints.latest_size;
  auto subtree_check = [&stored_subtrees, &file, signed_count,
                        latest_size](const merkle::Subtree& subtree) -> Status {
    if (subtree.height < merkle::kStoredMinHeight) return Status::success();
    const auto& level = stored_subtrees[static_cast<std::size_t>(subtree.height)];
    // Past the last signed checkpoint a missing subtree is an unsigned entry,
    // which the coverage check below names.
    if (subtree.index >= level.size() && signed_count > 0 &&
        ((subtree.index + 1) << subtree.height) > latest_size) {
      return Status::success();
    }
    if (subtree.index >= level.size() || level[subtree.index] != subtree.hash) {
      const std::uint64_t first = subtree.index << subtree.height;
      return Status::corruption(
          file + ": stored subtree hash (height " + std::to_string(subtree.height) + ", entries " +
              std::to_string(first) + ".." +
              std::to_string(first + (std::uint64_t{1} << subtree.height) - 1) +
              (subtree.index >= level.size() ? ") is missing" : ") does not match the entries") +
              ": entries were added or subtree hashes rewritten without the ledger's writer",
          first);
    }
    return Status::success();
  };
  Status subtree_status;
  const std::function<void(const merkle::Subtree&)> check_subtree =
      [&](const merkle::Subtree& subtree) {
        if (subtree_status.ok()) subtree_status = subtree_check(subtree);
      };
  std::stable_sort(
      checkpoints.begin(), checkpoints.end(),
      [](const Checkpoint& a, const Checkpoint& b) { return a.head.size < b.head.size; });
  std::size_t next_checkpoint = 0;

  merkle::Frontier tree;  // the sequential pass's
  std::unique_ptr<TreeWorker> worker;
  if (fast) {
    worker = std::make_unique<TreeWorker>(
        [&subtree_check](const merkle::Subtree& subtree) { return subtree_check(subtree).ok(); });
  }
  // Returned by the fast pass when the worker flags a failure, for the sequential
  // pass to name.
  const Status flagged =
      Status::corruption(file + ": a root or subtree hash differs from the entries' tree");
  std::uint64_t size = 0;  // leaves added
  // Checks every checkpoint of the size the tree has now reached.
  auto check_checkpoints = [&]() -> Status {
    while (next_checkpoint < checkpoints.size() && checkpoints[next_checkpoint].head.size == size) {
      const Checkpoint& checkpoint = checkpoints[next_checkpoint++];
      if (worker) {
        worker->expect_root(checkpoint.head.root);
      } else if (const Hash root = tree.root(); root != checkpoint.head.root) {
        return Status::corruption(file + ": " + checkpoint.name + " does not match entries 0.." +
                                  std::to_string(size) + " (their root is " + to_hex(root) +
                                  "): the head or earlier entries were rewritten");
      }
      ++report.heads_checked;
    }
    if (!worker) return check_checkpoints_at(tree, &signed_checkpoints);
    // check_checkpoints_at's loop, the roots compared on the worker.
    while (signed_checkpoints.has_row && signed_checkpoints.row.size <= size) {
      if (signed_checkpoints.row.size < size) return flagged;
      worker->expect_root(signed_checkpoints.row.root);
      Status next = next_checkpoint_row(&signed_checkpoints);
      if (!next.ok()) return next;
    }
    return Status::success();
  };

  // The claims map, recomputed from every entry; the root the last map-carrying
  // leaf holds (claims_map.h).
  claims_map::Builder claims;
  std::optional<std::pair<std::uint64_t, Hash>> last_map_root;

  Statement& rows = select_all_;
  StatementReset reset(&rows);
  Entry entry;
  int rc;
  while ((rc = rows.step()) == SQLITE_ROW) {
    const std::uint64_t seq = size;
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
    // The fast pass recomputes the leaf on the worker (TreeWorker::check_and_add).
    status = read_entry_row(rows, &entry, /*verify_leaf=*/!worker);
    if (!status.ok()) break;
    auto where = [&file, seq] { return file + ": entry " + std::to_string(seq); };
    try {
      claims.add(entry.claim_id, entry.kind, claims_map::base_leaf_hash(entry));
    } catch (const std::invalid_argument&) {
      status = Status::corruption(where() + ": fields are not valid UTF-8 (edited)", seq);
      break;
    }
    if (entry.claims_map) last_map_root.emplace(seq, *entry.claims_map);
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
      if (worker) {
        worker->expect_root(recorded_root);
      } else if (const Hash root = tree.root(); root != recorded_root) {
        status = Status::corruption(where() + ": tree_head records root " + to_hex(recorded_root) +
                                        " but entries 0.." + std::to_string(seq) + " give " +
                                        to_hex(root) + ": earlier entries were rewritten",
                                    seq);
        break;
      }
      ++report.heads_checked;
    }
    ++size;
    if (worker) {
      worker->check_and_add(entry);
      if (size % 4096 == 0 && worker->failed()) {
        status = flagged;
        break;
      }
      continue;
    }
    tree.add(entry.leaf_hash, check_subtree);
    if (!subtree_status.ok()) {
      status = subtree_status;
      break;
    }
  }
  if (status.ok() && rc != SQLITE_DONE) {
    status = Status::corruption(file + ": entry " + std::to_string(size) +
                                    ": cannot be read: " + sqlite3_errmsg(connection_.db()) +
                                    " (the file is damaged or truncated)",
                                size);
  }
  report.entries_checked = size;
  if (status.ok()) status = check_checkpoints();
  Hash root{};
  if (worker) {
    std::uint64_t built = 0;
    if (!worker->finish(&built, &root) || built != size) {
      if (status.ok()) status = flagged;
    }
  } else if (status.ok()) {
    root = tree.root();
  }
  if (status.ok() && signed_checkpoints.has_row) {
    status = Status::corruption(
        file + ": signed checkpoint " + std::to_string(signed_checkpoints.row.id) + " covers " +
            std::to_string(signed_checkpoints.row.size) + " entries but the ledger has " +
            std::to_string(size) + ": entries from " + std::to_string(size) +
            " on were deleted or the file was truncated",
        size);
  }
  if (status.ok() && next_checkpoint < checkpoints.size()) {
    const Checkpoint& beyond = checkpoints[next_checkpoint];
    status = Status::corruption(
        file + ": " + beyond.name + " covers " + std::to_string(beyond.head.size) +
            " entries but the ledger has " + std::to_string(size) + ": entries from " +
            std::to_string(size) + " on were deleted or the file was truncated",
        size);
  }
  if (status.ok()) status = check_coverage(size, stored_subtrees, signed_checkpoints, &report);
  // Everything the tree covers is intact; an altered constraint or trigger is
  // still tampering, and named before the claims map it let through.
  if (status.ok())
    status = check_schema_text(connection_, schema_sql_of(connection_.schema_version()));
  if (status.ok()) {
    claims.finish();
    status = check_claims_map(claims, last_map_root, size);
  }
  report.status = status;
  if (status.ok()) {
    report.head.size = size;
    report.head.root = root;
    report.head.time = utc_now_iso8601();
  }
  return report;
}

}  // namespace proofline::ledger::internal
