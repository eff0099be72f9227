#pragma once
// C2SP tlog-checkpoint (c2sp.org/tlog-checkpoint): the note text
//   <origin>\n<tree size>\n<base64 root>\n[extension lines]
// signed as a C2SP signed note. The origin is the log key's name.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "src/ledger/ledger.h"
#include "src/ledger/note.h"

namespace proofline::ledger {

struct CheckpointBody {
  std::string origin;
  std::uint64_t size = 0;
  Hash root{};
  std::vector<std::string> extensions;
};

/// The note text of a checkpoint (ends in a newline).
std::string checkpoint_text(const CheckpointBody& body);
/// Parses the note text of a checkpoint; `where` names the file in errors.
Status parse_checkpoint_text(std::string_view text, const std::string& where, CheckpointBody* body);

/// A checkpoint note: the signed note and its parsed body.
struct SignedCheckpoint {
  std::string note_text;  // the whole note, signatures included
  note::Note note;
  CheckpointBody body;
};

Status parse_signed_checkpoint(std::string_view note_text, const std::string& where,
                               SignedCheckpoint* checkpoint);
Status read_checkpoint_file(const std::string& path, SignedCheckpoint* checkpoint);

/// Checks that `key` signed the checkpoint and that its origin is the key's name:
/// InvalidArgument naming `where` when unsigned by it, Corruption when the signature is bad.
Status check_log_signature(const SignedCheckpoint& checkpoint, const note::Verifier& key,
                           const std::string& where);

/// Signs the checkpoint of (size, root) with origin = the signer's name.
std::string sign_checkpoint(const note::Signer& signer, std::uint64_t size, const Hash& root);

/// A proof as `prove` prints it: the base64 of each 32-byte hash, one per line.
std::string format_proof(const std::vector<Hash>& proof);
Status parse_proof(std::string_view text, const std::string& where, std::vector<Hash>* proof);

}  // namespace proofline::ledger
