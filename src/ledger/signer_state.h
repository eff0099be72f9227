#pragma once
// The signer's own record of the last checkpoint it signed, kept outside the
// ledger file: KEY.state beside the signing key (mode 0600, the signed note
// itself). Whoever can write the ledger file but not the key's directory can then
// delete checkpoints, truncate the file or put an older copy back, and the next
// append (and `status`) still knows which tree the key last vouched for.
//
// The record only grows: a writer records a checkpoint (after its commit, in
// place, not flushed: the commit's fsync is the durable one) unless the record
// already holds a larger one (concurrent writers with one key finish in any order). A
// deliberate restore from a backup replaces it (`proofline checkpoint
// --accept-rollback`), which first says what is given up.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "src/ledger/checkpoint.h"
#include "src/ledger/ledger.h"

namespace proofline::ledger {

/// KEY.state.
std::string signer_state_path(const std::string& key_path);

/// Reads the record at `path`; *state is empty (and OK) when there is none, or when
/// it is not a checkpoint note at all (torn by a crash or a racing rewrite; an older
/// record only lags): the ledger's own latest checkpoint is then trusted, as before
/// the first record. A record with a
/// bad signature is a Corruption; one not signed by `key` (another key's), or not a
/// regular file within the small-file bound, InvalidArgument; a failing read
/// IoError. A record whose bytes are `trusted_note` (one this process signed) is
/// not verified again.
Status read_signer_state(const std::string& path, const note::Verifier& key,
                         std::optional<SignedCheckpoint>* state,
                         const std::string& trusted_note = "");

/// Records `checkpoint` at `path` (mode 0600) unless the record holds a larger
/// size (or `replace`): rewritten in place under an flock of the file, not flushed.
/// A reader that races the rewrite, or a crash during it, sees a torn record,
/// which read_signer_state counts as none.
Status record_signer_state(const std::string& path, const SignedCheckpoint& checkpoint,
                           bool replace = false);

/// What the ledger has given up against the record: an empty string when its tree
/// extends the recorded checkpoint (at least that many entries, the same root at
/// that size, and a stored checkpoint at least that large), else one sentence
/// saying which (entries lost, a different history, checkpoints deleted).
/// `head_at(size, root)` gives the ledger's root at a size; `latest_size` the
/// size of its latest stored checkpoint (empty: none).
std::string disagreement_with_state(const SignedCheckpoint& state, const std::string& state_path,
                                    std::uint64_t size,
                                    const std::function<Status(std::uint64_t, Hash*)>& root_at,
                                    std::optional<std::uint64_t> latest_size);

/// The sentence every refusal on a rollback ends with.
std::string rollback_remedy();

/// A reader's O(log n) check of `ledger`, whose latest stored checkpoint has
/// `latest_size` entries (empty: none), against the record at `path` (none: OK):
/// Corruption naming the record and what the ledger lost.
Status check_signer_state(Ledger& ledger, const std::string& path, const note::Verifier& key,
                          std::optional<std::uint64_t> latest_size);

}  // namespace proofline::ledger
