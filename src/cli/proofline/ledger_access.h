#pragma once
// How commands open the ledger once it is signed: writers with the
// log's signing key, readers only after the cheap check of its latest checkpoint.

#include <memory>
#include <optional>
#include <string>

#include "src/ledger/checkpoint.h"
#include "src/ledger/ledger.h"

namespace CLI {
class App;
}

namespace proofline::cli {

/// Adds `--key FILE`: the signing key (default: $PROOFLINE_KEY, else LEDGER.key).
void add_signing_key_option(CLI::App& command, std::string* key);

/// Opens the ledger to append, every append signed by its key (src/ledger/signing.h:
/// a new ledger gets LEDGER.key and LEDGER.vkey, which is said on stderr).
/// Throws the Status's error (ledger::throw_error) when it cannot.
std::unique_ptr<ledger::Ledger> open_for_append(const std::string& ledger_path,
                                                const std::string& key_flag,
                                                ledger::Options options);

/// Options of a reader: read-only, never creating the file, every entry read
/// checked against its leaf hash unless `unverified`.
ledger::Options reader_options(bool unverified = false);

/// Opens the existing ledger at `ledger_path` with `options` (default: a reader's),
/// throwing the Status's error when it cannot (ledger::throw_error): no file is bad
/// input, a damaged one exits 1.
std::unique_ptr<ledger::Ledger> open_existing(const std::string& ledger_path,
                                              const ledger::Options& options = reader_options());

/// Adds `--unverified`: read the ledger even if its latest checkpoint, the signer's
/// record or an entry's leaf hash does not check out.
void add_unverified_option(CLI::App& command, bool* unverified);
/// Adds `--unverified` and `--key VKEY` (the log's verifier key, default LEDGER.vkey).
void add_reader_options(CLI::App& command, bool* unverified, std::string* vkey);

/// Opens the ledger read-only after checking its latest signed checkpoint under the
/// log key (`vkey`, else LEDGER.vkey) and the ledger against the signer's record
/// (KEY.state, signer_state.h, where this user can read it); every entry read is
/// then checked against its leaf hash. On failure throws Error(kExitNegative) saying
/// why, unless `unverified` (which also turns the leaf checks off). *checkpoint_note receives
/// the latest checkpoint (empty when none).
std::unique_ptr<ledger::Ledger> open_verified(const std::string& ledger_path, bool unverified,
                                              std::string* checkpoint_note = nullptr,
                                              const std::string& vkey = "");

/// Checks `ledger` against the signer's records (signer_state.h) this user can
/// read: KEY.state beside $PROOFLINE_KEY or LEDGER.key, and beside NAME.key for a
/// `vkey` NAME.vkey. `latest_size` is the size of the ledger's latest stored
/// checkpoint (empty: none). O(log n).
ledger::Status check_signer_records(ledger::Ledger& ledger, const std::string& vkey,
                                    const ledger::note::Verifier& key,
                                    std::optional<std::uint64_t> latest_size);

/// Reads the checkpoint `file` (unreadable or malformed: bad input, exit 2) and
/// checks its signature under `key` (when one is known) and that `ledger`'s tree at
/// its size has its root; otherwise throws a Corruption's error (exit 1) saying why.
ledger::SignedCheckpoint checked_checkpoint(ledger::Ledger& ledger, const std::string& file,
                                            const ledger::note::Verifier* key);

}  // namespace proofline::cli
