// The claims map on the append and one-claim read paths, and verify's check of it
// (claims_map.h for what it is, claims_map_store.h for its tables).
//
//   append: the root the previous transaction's last leaf carries is trusted
//       only through that leaf (its fields hash to it, and it is the last leaf of
//       the tree verify_before_signing checked against the signed checkpoint);
//       every bucket and path the transaction updates is checked against it
//       first, so edited map tables are refused, never signed.
//   read of one claim: the root the last leaf under the signed checkpoint
//       carries (that leaf proved included) proves the claim's record or its
//       absence; the entries the claim index gives, all of them in seq order,
//       must fold to that record.
#include <map>

#include "src/ledger/merkle.h"
#include "src/ledger/sqlite_ledger.h"

namespace proofline::ledger::internal {
namespace {

constexpr char kRefusing[] = "; refusing to sign, nothing was appended (run proofline verify)";

std::string quoted(const std::string& claim_id) { return "'" + claim_id + "'"; }

}  // namespace

Status SqliteLedger::trusted_claims_map_root(const merkle::Frontier& tree, Hash* root) {
  const std::string& path = connection_.path();
  const std::uint64_t size = tree.size();
  if (committed_map_ && committed_map_->size == size && committed_map_->tree_root == tree.root()) {
    *root = committed_map_->map_root;
    return Status::success();
  }
  if (size > 0) {
    Entry last;
    {
      StatementReset reset(&select_entry_);
      select_entry_.bind_int64(1, static_cast<std::int64_t>(size - 1));
      const int rc = select_entry_.step();
      if (rc != SQLITE_ROW)
        return connection_.error("cannot read entry " + std::to_string(size - 1), rc);
      Status status = read_entry_row(select_entry_, &last, /*verify_leaf=*/true);
      if (!status.ok()) return Status::corruption(status.message() + kRefusing, status.bad_seq());
    }
    std::vector<Hash> proof;
    Status source_status;
    const bool built =
        merkle::inclusion_proof(size - 1, size, tree_.subtrees(&source_status), &proof);
    if (!built || !merkle::verify_inclusion(size - 1, size, last.leaf_hash, proof, tree.root())) {
      return Status::corruption(path + ": entry " + std::to_string(size - 1) +
                                    ": its leaf hash is not the last leaf of the signed tree" +
                                    kRefusing,
                                size - 1);
    }
    if (last.claims_map) {
      *root = *last.claims_map;
      return Status::success();
    }
  }
  // No leaf carries a root yet: the map is rebuilt from the entries, each leaf
  // checked against its fields and all of them against the verified tree.
  claims_map::Builder built;
  merkle::Frontier rebuilt;
  {
    StatementReset reset(&select_range_);
    select_range_.bind_int64(1, 0);
    select_range_.bind_int64(2, static_cast<std::int64_t>(size));
    Entry entry;
    int rc;
    while ((rc = select_range_.step()) == SQLITE_ROW) {
      Status status = read_entry_row(select_range_, &entry, /*verify_leaf=*/true);
      if (status.ok() && entry.seq != rebuilt.size()) {
        status = Status::corruption(
            path + ": entry " + std::to_string(rebuilt.size()) + " is missing", rebuilt.size());
      }
      if (!status.ok()) return Status::corruption(status.message() + kRefusing, status.bad_seq());
      rebuilt.add(entry.leaf_hash);
      built.add(entry.claim_id, entry.kind, claims_map::base_leaf_hash(entry));
    }
    if (rc != SQLITE_DONE) return connection_.error("cannot read the entries", rc);
  }
  if (rebuilt.size() != size || rebuilt.root() != tree.root()) {
    return Status::corruption(path + ": the entries do not give the signed tree's root" +
                              kRefusing);
  }
  built.finish();
  std::string difference;
  Status status = claims_map_.compare(built, &difference);
  if (!status.ok()) return status;
  if (!difference.empty()) {
    return Status::corruption(path + ": " + difference + ": the claims map was edited" + kRefusing);
  }
  *root = built.root();
  return Status::success();
}

Status SqliteLedger::advance_claims_map(const merkle::Frontier& tree,
                                        const std::vector<MapInput>& inputs, Hash* root,
                                        Status* relabelled) {
  const std::string& path = connection_.path();
  Status status = trusted_claims_map_root(tree, root);
  if (!status.ok()) return status;
  // The claims in order of their first entry, each with its entries in seq order.
  std::vector<const std::string*> order;
  std::map<std::string, std::vector<const MapInput*>> by_claim;
  for (const MapInput& input : inputs) {
    if (input.claim_id->empty()) continue;
    auto [it, inserted] = by_claim.try_emplace(*input.claim_id);
    if (inserted) order.push_back(input.claim_id);
    it->second.push_back(&input);
  }
  const std::string signed_root = "the claims map root the last entry carries";
  for (const std::string* claim_id : order) {
    claims_map::Proof proof;
    status = claims_map_.proof_of(*claim_id, &proof);
    if (!status.ok()) return status;
    if (proof.root() != *root) {
      return Status::corruption(path + ": the claims map's bucket " + std::to_string(proof.bucket) +
                                " (claim " + quoted(*claim_id) + ") and its path do not give " +
                                signed_root + ": the map was edited" + kRefusing);
    }
    auto at = proof.records.begin();
    while (at != proof.records.end() && at->claim_id < *claim_id) ++at;
    if (at == proof.records.end() || at->claim_id != *claim_id) {
      at = proof.records.insert(at, claims_map::Record{});
      at->claim_id = *claim_id;
    }
    for (const MapInput* input : by_claim[*claim_id]) {
      // The schema's index and trigger refuse a second version 1 or a version out of
      // order among the rows the claim index holds; the map also counts the rows a
      // forger took out of the claim.
      const bool registration = input->kind == EntryKind::kClaimRegistered;
      if ((registration || input->kind == EntryKind::kClaimAmended) &&
          at->claim_entries != static_cast<std::uint64_t>(input->version - 1) && relabelled->ok()) {
        *relabelled = Status::corruption(
            path + ": claim " + quoted(*claim_id) + ": the signed claims map records " +
            std::to_string(at->claim_entries) + " versions of it, so version " +
            std::to_string(input->version) + " cannot be " +
            (registration ? "registered" : "appended") +
            ": an entry of it was removed from the claim or relabelled" + kRefusing);
      }
      claims_map::add_entry(&*at, input->kind, input->base_leaf);
    }
    status = claims_map_.store_record(proof, *at, root);
    if (!status.ok()) return status;
  }
  return Status::success();
}

Status SqliteLedger::load_claim_map(const ReadAnchor& anchor, const std::string& claim_id,
                                    ClaimMapCheck* check) {
  *check = ClaimMapCheck{};
  if (!anchor.checked || anchor.size == 0 || connection_.schema_version() < 5) {
    return Status::success();
  }
  Entry last;
  {
    StatementReset reset(&select_entry_);
    select_entry_.bind_int64(1, static_cast<std::int64_t>(anchor.size - 1));
    const int rc = select_entry_.step();
    if (rc == SQLITE_DONE) {
      return Status::corruption(connection_.path() + ": entry " + std::to_string(anchor.size - 1) +
                                    ", the last one " + anchor.name + " covers, is missing",
                                anchor.size - 1);
    }
    if (rc != SQLITE_ROW) {
      return connection_.error("cannot read entry " + std::to_string(anchor.size - 1), rc);
    }
    Status status = read_entry_row(select_entry_, &last, /*verify_leaf=*/true);
    if (status.ok()) status = check_included(last, anchor);
    if (!status.ok()) return status;
  }
  if (!last.claims_map) return Status::success();  // a file migrated and not yet appended to
  claims_map::Proof proof;
  Status status = claims_map_.proof_of(claim_id, &proof);
  if (!status.ok()) return status;
  if (proof.root() != *last.claims_map) {
    return Status::corruption(connection_.path() + ": claim " + quoted(claim_id) +
                                  ": the claims map's bucket " + std::to_string(proof.bucket) +
                                  " and its path do not give the root entry " +
                                  std::to_string(last.seq) + " carries under " + anchor.name +
                                  ": the map was edited (run proofline verify; --unverified "
                                  "reads it anyway)",
                              last.seq);
  }
  check->active = true;
  check->claim_id = claim_id;
  check->root_seq = last.seq;
  check->found.claim_id = claim_id;
  if (const claims_map::Record* record = proof.find(claim_id)) check->record = *record;
  return Status::success();
}

Status SqliteLedger::finish_claim_map(const ClaimMapCheck& check) const {
  if (!check.active) return Status::success();
  const std::uint64_t recorded = check.record ? check.record->entries : 0;
  if (check.record ? *check.record == check.found : check.found.entries == 0) {
    return Status::success();
  }
  std::string said = check.record ? "records " + std::to_string(recorded) + " entries of it"
                                  : "proves it has no entries";
  return Status::corruption(
      connection_.path() + ": claim " + quoted(check.claim_id) +
          ": the signed claims map (root in entry " + std::to_string(check.root_seq) + ") " + said +
          ", but the claim index gives " + std::to_string(check.found.entries) +
          " that do not fold to its record: an entry of it was removed or relabelled (run "
          "proofline verify; --unverified reads it anyway)",
      check.root_seq);
}

Status SqliteLedger::check_claims_map(
    const claims_map::Builder& built,
    const std::optional<std::pair<std::uint64_t, Hash>>& last_root, std::uint64_t size) {
  const std::string& path = connection_.path();
  if (connection_.schema_version() < 5) return Status::success();
  if (last_root) {
    if (last_root->first + 1 != size) {
      return Status::corruption(
          path + ": entry " + std::to_string(size - 1) + " carries no claims map root, but entry " +
              std::to_string(last_root->first) + " does: every append transaction ends with one",
          size - 1);
    }
    if (last_root->second != built.root()) {
      return Status::corruption(path + ": entry " + std::to_string(last_root->first) +
                                    " carries the claims map root " + to_hex(last_root->second) +
                                    " but the entries give " + to_hex(built.root()) +
                                    ": an entry was rewritten, or moved from one claim to another",
                                last_root->first);
    }
  }
  std::string difference;
  Status status = claims_map_.compare(built, &difference);
  if (!status.ok()) return status;
  if (!difference.empty()) {
    return Status::corruption(path + ": " + difference + ": the claims map tables were edited");
  }
  return Status::success();
}

}  // namespace proofline::ledger::internal
