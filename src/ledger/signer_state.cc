#include "src/ledger/signer_state.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "src/ledger/small_file.h"

namespace proofline::ledger {

std::string signer_state_path(const std::string& key_path) { return key_path + ".state"; }

Status read_signer_state(const std::string& path, const note::Verifier& key,
                         std::optional<SignedCheckpoint>* state, const std::string& trusted_note) {
  state->reset();
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0 && errno == ENOENT) return Status::success();
  std::string text;
  Status status = read_small_file(path, kMaxSmallFileBytes,
                                  "the signer's record of its last checkpoint", &text);
  if (!status.ok()) return status;
  SignedCheckpoint parsed;
  if (!parse_signed_checkpoint(text, path, &parsed).ok()) return Status::success();  // torn
  if (trusted_note.empty() || text != trusted_note) {
    status = check_log_signature(parsed, key, path);
  }
  if (!status.ok()) {
    const std::string message = status.message() +
                                " (the signer's record of its last checkpoint; it is written only "
                                "by proofline beside the signing key)";
    // A bad signature is tampering; a record of another key (or none) is not this log's.
    return status.is_corruption() ? Status::corruption(message) : Status::invalid_argument(message);
  }
  *state = std::move(parsed);
  return Status::success();
}

Status record_signer_state(const std::string& path, const SignedCheckpoint& checkpoint,
                           bool replace) {
  // Rewritten in place under an flock of the file itself: a rename would allocate
  // new blocks, which the ledger's next fsync then has to write too (ext4
  // data=ordered), and costs an append about as much as its own commit.
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0600);
  if (fd < 0) return Status::io_error(path + ": cannot open: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }  // releases the lock
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    return Status::invalid_argument(path + ": expected a regular file (the signer's record)");
  }
  while (::flock(fd, LOCK_EX) != 0) {
    if (errno != EINTR) return Status::io_error(path + ": cannot lock: " + std::strerror(errno));
  }
  if (!replace && ::fstat(fd, &info) == 0 && info.st_size > 0 &&
      static_cast<std::size_t>(info.st_size) <= kMaxSmallFileBytes) {
    std::string text(static_cast<std::size_t>(info.st_size), '\0');
    SignedCheckpoint recorded;
    if (::pread(fd, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size()) &&
        parse_signed_checkpoint(text, path, &recorded).ok() &&
        recorded.body.size >= checkpoint.body.size) {
      return Status::success();  // a concurrent writer with this key recorded a larger tree
    }
  }
  const std::string& note = checkpoint.note_text;
  if (::pwrite(fd, note.data(), note.size(), 0) != static_cast<ssize_t>(note.size()) ||
      ::ftruncate(fd, static_cast<off_t>(note.size())) != 0) {
    return Status::io_error(path + ": cannot write: " + std::strerror(errno));
  }
  return Status::success();
}

std::string rollback_remedy() {
  return "; if an older copy was put back on purpose, `proofline checkpoint --accept-rollback` "
         "accepts it and says what is given up";
}

std::string disagreement_with_state(const SignedCheckpoint& state, const std::string& state_path,
                                    std::uint64_t size,
                                    const std::function<Status(std::uint64_t, Hash*)>& root_at,
                                    std::optional<std::uint64_t> latest_size) {
  const std::uint64_t recorded = state.body.size;
  const std::string record = state_path + " records that this key signed a tree of " +
                             std::to_string(recorded) + " entries";
  if (recorded > size) {
    return record + ", but the ledger holds " + std::to_string(size) + ": entries " +
           std::to_string(size) + ".." + std::to_string(recorded - 1) + " (" +
           std::to_string(recorded - size) +
           ") were removed (the file truncated, or an older copy put back)";
  }
  Hash root{};
  const Status computed = root_at(recorded, &root);
  if (!computed.ok())
    return record + ", but the ledger's tree at that size cannot be read: " + computed.message();
  if (root != state.body.root) {
    return record + " with root " + to_hex(state.body.root) + ", but the ledger's entries 0.." +
           std::to_string(recorded - 1) + " give " + to_hex(root) +
           ": entries or subtree hashes were rewritten, or another history was put in its place";
  }
  if (!latest_size || *latest_size < recorded) {
    return record + ", but the ledger's latest stored checkpoint " +
           (latest_size ? "covers only " + std::to_string(*latest_size) + " entries"
                        : std::string("is missing")) +
           ": signed checkpoints were deleted";
  }
  return "";
}

Status check_signer_state(Ledger& ledger, const std::string& path, const note::Verifier& key,
                          std::optional<std::uint64_t> latest) {
  std::optional<SignedCheckpoint> state;
  Status status = read_signer_state(path, key, &state);
  if (!status.ok() || !state) return status;
  std::uint64_t size = 0;
  status = ledger.size(&size);
  if (!status.ok()) return status;
  const std::string disagreement = disagreement_with_state(
      *state, path, size,
      [&](std::uint64_t at, Hash* root) {
        TreeHead head;
        Status read = ledger.head_at(at, &head);
        *root = head.root;
        return read;
      },
      latest);
  if (disagreement.empty()) return Status::success();
  return Status::corruption(ledger.path() + ": " + disagreement + rollback_remedy(),
                            std::min(size, state->body.size));
}

}  // namespace proofline::ledger
