#include "src/ledger/witness.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/common/atomic_file.h"
#include "src/common/input_error.h"
#include "src/ledger/merkle.h"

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
  if (!status.ok()) return Status::Corruption(status.message() + "; not cosigned");

  const std::string state = state_path(request.state_dir, incoming.body.origin);
  std::ifstream in(state, std::ios::binary);
  if (in) {
    std::ostringstream buffer;
    buffer << in.rdbuf();
    SignedCheckpoint last;
    status = parse_signed_checkpoint(buffer.str(), state, &last);
    if (!status.ok()) return status;
    const std::string before = " (last cosigned: size " + std::to_string(last.body.size) + ")";
    if (incoming.body.size < last.body.size) {
      return Status::Corruption(where + ": size " + std::to_string(incoming.body.size) +
                                " is smaller than the last cosigned checkpoint's" + before +
                                ": a log only grows; not cosigned");
    }
    if (incoming.body.size == last.body.size) {
      if (incoming.body.root != last.body.root) {
        return Status::Corruption(
            where + ": split view: size " + std::to_string(incoming.body.size) +
            " with another root than the checkpoint cosigned before" + before + "; not cosigned");
      }
    } else {
      if (!request.proof) {
        return Status::InvalidArgument(where + ": a consistency proof from size " +
                                       std::to_string(last.body.size) + " is needed (--proof)" +
                                       before + "; not cosigned");
      }
      if (!merkle::verify_consistency(last.body.size, incoming.body.size, last.body.root,
                                      incoming.body.root, *request.proof)) {
        return Status::Corruption(where + ": the proof does not show size " +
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
  try {
    std::error_code error;
    std::filesystem::create_directories(request.state_dir, error);
    write_file_atomically(state, request.checkpoint_note);
  } catch (const InputError& error) {
    return Status::IoError(error.what());
  }
  *cosigned = std::move(out);
  return Status::OK();
}

}  // namespace proofline::ledger::witness
