#include "src/ledger/signing.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/common/host_name.h"
#include "src/ledger/signer_state.h"

namespace proofline::ledger {
namespace {

bool exists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

std::string sanitized(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == '+' || static_cast<unsigned char>(c) >= 0x7f)
      c = '_';
  }
  return text.empty() ? "_" : text;
}

// A new ledger that --key signs, or one without LEDGER.vkey, gets LEDGER.vkey,
// where readers look for its verifier key; another ledger's is left as it is
// (readers then refuse checkpoints it does not verify).
Status publish_verifier_if_new(Ledger& ledger, const note::Signer& signer) {
  std::uint64_t size = 0;
  Status status = ledger.size(&size);
  if (!status.ok() || (size > 0 && exists(ledger.path() + ".vkey"))) return status;
  try {
    write_file_atomically(ledger.path() + ".vkey", signer.verifier().text() + "\n");
  } catch (const Error& error) {
    // Beside the ledger just opened, a file that cannot be written is the system's
    // failure (whatever errno said); any other exception is a bug and goes on.
    return Status::io_error(error.what());
  }
  return Status::success();
}

}  // namespace

std::string key_path_for(const std::string& ledger_path, const std::string& flag,
                         const std::string& environment_key) {
  if (!flag.empty()) return flag;
  if (!environment_key.empty()) return environment_key;
  return ledger_path + ".key";
}

std::string default_key_name(const std::string& ledger_path) {
  const std::size_t slash = ledger_path.find_last_of('/');
  const std::string file = slash == std::string::npos ? ledger_path : ledger_path.substr(slash + 1);
  return "proofline.invalid/" + sanitized(host_name()) + "/" + sanitized(file);
}

Status write_key_files(const note::Signer& signer, const std::string& prefix) {
  // Written whole to a temporary file, then linked into place: link(2) never replaces
  // an existing key, and a concurrent reader sees either no key or the whole of one.
  const std::string key_path = prefix + ".key";
  std::string temporary = key_path + ".tmp-XXXXXX";
  const int fd = ::mkostemp(temporary.data(), O_CLOEXEC);  // mode 0600
  if (fd < 0) {
    return Status::io_error(key_path + ": cannot create the key file: " + std::strerror(errno));
  }
  const std::string text = signer.text() + "\n";
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                       ::fsync(fd) == 0;
  ::close(fd);
  const int linked = written ? ::link(temporary.c_str(), key_path.c_str()) : -1;
  const int link_errno = errno;
  ::unlink(temporary.c_str());
  if (!written) return Status::io_error(key_path + ": cannot write the key file");
  if (linked != 0) {
    const std::string message = key_path +
                                ": cannot create the key file: " + std::strerror(link_errno) +
                                (link_errno == EEXIST ? " (a key is never overwritten)" : "");
    return link_errno == EEXIST ? Status::conflict(message) : Status::io_error(message);
  }
  try {
    write_file_atomically(prefix + ".vkey", signer.verifier().text() + "\n");
  } catch (const Error& error) {
    // Beside the key just linked into place: the system's failure, a full disk too.
    return Status::io_error(error.what());
  }
  return Status::success();
}

Status open_signed(const std::string& ledger_path, const std::string& key_path, Options options,
                   std::unique_ptr<Ledger>* ledger, std::string* generated) {
  if (generated != nullptr) generated->clear();
  const bool default_key = key_path == ledger_path + ".key";
  // Two rounds: a concurrent first writer may create the default key between our look
  // and our own attempt, and then its key is the ledger's.
  for (int round = 0;; ++round) {
    if (exists(key_path) || !default_key || round == 2) {
      auto signer = std::make_shared<note::Signer>();
      Status status = note::read_signer_file(key_path, signer.get());
      if (!status.ok()) return status;
      options.signer = signer;
      options.signer_state = signer_state_path(key_path);
      status = Ledger::open(ledger_path, options, ledger);
      if (status.ok() && !default_key) status = publish_verifier_if_new(**ledger, *signer);
      return status;
    }
    std::unique_ptr<Ledger> unsigned_ledger;
    Status status = Ledger::open(ledger_path, options, &unsigned_ledger);
    if (!status.ok()) return status;
    std::vector<StoredCheckpoint> checkpoints;
    status = unsigned_ledger->stored_checkpoints(&checkpoints);
    if (!status.ok()) return status;
    unsigned_ledger.reset();
    if (!checkpoints.empty()) {
      if (exists(key_path)) continue;
      return Status::invalid_argument(
          ledger_path + ": no signing key: the ledger has signed checkpoints but " + key_path +
          " is missing (give --key or $PROOFLINE_KEY); nothing was appended");
    }
    auto signer = std::make_shared<note::Signer>();
    status = note::generate_signer(default_key_name(ledger_path), signer.get());
    if (status.ok()) status = write_key_files(*signer, ledger_path);
    if (status.is_conflict()) continue;  // another writer's key won: use it
    if (!status.ok()) return status;
    // A record left by an earlier key of this name speaks for that key, not this one.
    if (::unlink(signer_state_path(key_path).c_str()) != 0 && errno != ENOENT) {
      return Status::io_error(signer_state_path(key_path) +
                              ": cannot remove: " + std::strerror(errno));
    }
    if (generated != nullptr) *generated = key_path;
    options.signer = signer;
    options.signer_state = signer_state_path(key_path);
    return Ledger::open(ledger_path, options, ledger);
  }
}

Status resolve_verifier(const std::string& ledger_path, const std::string& vkey_flag,
                        const std::string& key_path,
                        std::shared_ptr<const note::Verifier>* verifier) {
  auto key = std::make_shared<note::Verifier>();
  if (!vkey_flag.empty() || exists(ledger_path + ".vkey")) {
    Status status =
        note::read_verifier_file(vkey_flag.empty() ? ledger_path + ".vkey" : vkey_flag, key.get());
    if (status.ok()) *verifier = key;
    return status;
  }
  if (exists(key_path) && ::access(key_path.c_str(), R_OK) == 0) {
    note::Signer signer;
    Status status = note::read_signer_file(key_path, &signer);
    if (status.ok()) *verifier = std::make_shared<note::Verifier>(signer.verifier());
    return status;
  }
  return Status::not_found(ledger_path + ": no verifier key: expected --key VKEY or " +
                           ledger_path + ".vkey");
}

}  // namespace proofline::ledger
