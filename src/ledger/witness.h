#pragma once
// A witness (after c2sp.org/tlog-witness): it cosigns a log's checkpoint only if
// it is consistent with every checkpoint of that origin it cosigned before.
//
// State: one file per origin in the state directory (named by the SHA-256 of the
// origin), holding the last checkpoint it cosigned. The first checkpoint of an
// origin is cosigned as it is; after that only a checkpoint of the same size and
// root, or a larger one with a consistency proof from the last. A split view (same
// size, another root), a smaller size, a missing or bad proof are refused and
// nothing is written.
//
// The cosigned checkpoint is the log's note with two lines added by the witness
// key: a plain Ed25519 signed-note line (type 0x01, over the note text) and a
// tlog-cosignature/v1 line (type 0x04, timestamped).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "src/ledger/checkpoint.h"
#include "src/ledger/note.h"

namespace proofline::ledger::witness {

struct Request {
  std::string checkpoint_path;
  std::string checkpoint_note;
  note::Verifier log_key;
  note::Signer witness_key;
  std::string state_dir;
  std::optional<std::vector<Hash>> proof;  // consistency proof from the last cosigned
  std::uint64_t timestamp = 0;             // POSIX seconds of the cosignature
};

/// Cosigns or refuses. On success *cosigned is the note with the witness's lines,
/// and the state holds it. A refusal (the checkpoint not signed by the log key, a
/// split view, a smaller size, a missing or bad proof) is a Corruption naming why;
/// a malformed checkpoint or state file InvalidArgument, a failing system IoError;
/// in every case nothing is written. The state is read, compared and replaced
/// under an flock of `state_dir`, so concurrent cosignings are serialised.
Status cosign(const Request& request, std::string* cosigned);

/// The state file of `origin` in `state_dir`.
std::string state_path(const std::string& state_dir, const std::string& origin);

}  // namespace proofline::ledger::witness
