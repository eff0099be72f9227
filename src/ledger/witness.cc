#include "src/ledger/witness.h"

#include <sys/stat.h>

#include <filesystem>

#include "src/ledger/merkle.h"
#include "src/ledger/small_file.h"

namespace proofline::ledger::witness {

std::string state_path(const std::string& state_dir, const std::string& origin) {
  return state_dir + "/" + sha256_hex(origin) + ".checkpoint";
}

Status cosign(const Request& request, std::string* cosigned) {
  const std::string& where = request.checkpoint_path;
  SignedCheckpoint incoming;
  Status status = parse_signed_checkpoint(request.checkpoint_note, where, &incoming);
  if (!status.ok()) return status;
  status = check_log_signature(incoming, request.log_key, where);
  if (!status.ok()) return Status::corruption(status.message() + "; not cosigned");

  const std::string state = state_path(request.state_dir, incoming.body.origin);
  // The decision and the write are one step: under an flock of the state
  // directory the last cosigned checkpoint is read, compared and replaced, so two
  // concurrent cosignings of a split view cannot both pass (the second one reads
  // what the first wrote: compare-and-swap on the stored size and root).
  std::error_code created;
  std::filesystem::create_directories(request.state_dir, created);
  DirectoryLock lock;
  status = lock.acquire(request.state_dir);
  if (!status.ok()) return status;
  struct stat info {};
  if (::lstat(state.c_str(), &info) == 0) {
    std::string text;
    status = read_small_file(state, kMaxCheckpointFileBytes,
                             "the last checkpoint this witness cosigned", &text);
    if (!status.ok()) return status;
    SignedCheckpoint last;
    status = parse_signed_checkpoint(text, state, &last);
    if (!status.ok()) return status;
    const std::string before = " (last cosigned: size " + std::to_string(last.body.size) + ")";
    if (incoming.body.size < last.body.size) {
      return Status::corruption(where + ": size " + std::to_string(incoming.body.size) +
                                " is smaller than the last cosigned checkpoint's" + before +
                                ": a log only grows; not cosigned");
    }
    if (incoming.body.size == last.body.size) {
      if (incoming.body.root != last.body.root) {
        return Status::corruption(
            where + ": split view: size " + std::to_string(incoming.body.size) +
            " with another root than the checkpoint cosigned before" + before + "; not cosigned");
      }
    } else {
      if (!request.proof) {
        return Status::corruption(where + ": a consistency proof from size " +
                                  std::to_string(last.body.size) + " is needed (--proof)" + before +
                                  "; not cosigned");
      }
      if (!merkle::verify_consistency(last.body.size, incoming.body.size, last.body.root,
                                      incoming.body.root, *request.proof)) {
        return Status::corruption(where + ": the proof does not show size " +
                                  std::to_string(incoming.body.size) +
                                  " extends the last cosigned checkpoint" + before +
                                  " (a bad proof, or a split view); not cosigned");
      }
    }
  }
  std::string out = request.checkpoint_note;
  const note::Signer& key = request.witness_key;
  out += note::signature_line(key.name, key.id, key.sign_raw(incoming.note.text));
  out += note::cosignature_line(incoming.note.text, key, request.timestamp);
  status = write_private_file_atomically(state, request.checkpoint_note);
  if (!status.ok()) return status;
  *cosigned = std::move(out);
  return Status::success();
}

}  // namespace proofline::ledger::witness
