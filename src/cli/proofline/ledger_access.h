#pragma once
// How commands open the ledger once it is signed: writers with the
// log's signing key, readers only after the cheap check of its latest checkpoint.

#include <memory>
#include <string>

#include "ledger/ledger.h"

namespace CLI {
class App;
}

namespace proofline::cli {

/// Adds `--key FILE`: the signing key (default: $PROOFLINE_KEY, else LEDGER.key).
void add_signing_key_option(CLI::App& command, std::string* key);

/// Opens the ledger to append, every append signed by its key (ledger/signing.h:
/// a new ledger gets LEDGER.key and LEDGER.vkey, which is said on stderr).
/// Throws InputError on failure.
std::unique_ptr<ledger::Ledger> open_for_append(const std::string& ledger_path,
                                                const std::string& key_flag,
                                                ledger::Options options);

/// Ends a command on a failed status: a Corruption (a negative result: tampering, a
/// bad signature, a refused cosignature) is printed after `prefix` and exits 1;
/// anything else is bad input (InputError, exit 2).
[[noreturn]] void fail(const ledger::Status& status, const std::string& prefix = "");

/// Adds `--unverified`: read the ledger even if its latest checkpoint does not check out.
void add_unverified_option(CLI::App& command, bool* unverified);

/// Opens the ledger read-only after checking its latest signed checkpoint under the
/// log key (LEDGER.vkey); on failure prints why and exits 1, unless `unverified`.
/// *checkpoint_note receives the latest checkpoint (empty when none).
std::unique_ptr<ledger::Ledger> open_verified(const std::string& ledger_path, bool unverified,
                                              std::string* checkpoint_note = nullptr);

}  // namespace proofline::cli
