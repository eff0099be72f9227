#pragma once
// Which key signs a ledger, and which verifies it.
//
// Signing key: `--key`, else $PROOFLINE_KEY, else LEDGER.key beside the ledger; the
// caller resolves which (key_path_for, with the environment its main() read once)
// (LEDGER is the ledger's file name, e.g. proofline.db.key), so that the confined
// agents, who can read no file whose name starts with the ledger's, never see it.
// When the default key is missing: a ledger with no signed checkpoint yet (a new
// one) gets a fresh key, LEDGER.key (mode 0600) and LEDGER.vkey, and its first
// checkpoint vouches for what it holds; a ledger that has signed checkpoints
// refuses to append, in one line, since nothing it appends could be signed.
//
// Verifier key: `--key VKEY`, else LEDGER.vkey, else the verifier of the signing key.

#include <memory>
#include <string>

#include "src/ledger/ledger.h"
#include "src/ledger/note.h"

namespace proofline::ledger {

/// `flag`, else `environment_key` (the value of $PROOFLINE_KEY as the program read it,
/// empty when unset), else LEDGER.key. Reads no environment itself.
std::string key_path_for(const std::string& ledger_path, const std::string& flag,
                         const std::string& environment_key);

/// The name a generated ledger key gets: proofline.invalid/HOST/FILE (no spaces, no '+').
std::string default_key_name(const std::string& ledger_path);

/// Writes PREFIX.key (0600, refused if it exists) and PREFIX.vkey.
Status write_key_files(const note::Signer& signer, const std::string& prefix);

/// Opens `ledger_path` for appending with the signing key at `key_path` (key_path_for)
/// in options.signer, as described above. *generated names a key file it created (else
/// empty).
Status open_signed(const std::string& ledger_path, const std::string& key_path, Options options,
                   std::unique_ptr<Ledger>* ledger, std::string* generated);

/// The log's verifier key as described above, `key_path` (key_path_for) being the
/// signing key whose verifier is the last resort; NotFound when there is none.
Status resolve_verifier(const std::string& ledger_path, const std::string& vkey_flag,
                        const std::string& key_path,
                        std::shared_ptr<const note::Verifier>* verifier);

}  // namespace proofline::ledger
