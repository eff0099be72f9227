#pragma once
// Flags shared by `proofline run` and `proofline demo`: how many agents at once, their
// time limit, and the confinement they run under (agents/PROTOCOL.md "Threat model").

#include <string>

#include "src/orchestrator/runner.h"

namespace CLI {
class App;
}

namespace proofline::cli {

/// --timeout's range, seconds: from 0.1 s (less is no time to start a process) to
/// 7 days (the time limit must fit the poll loop's millisecond clock many times over).
inline constexpr double kMinTimeoutSeconds = 0.1;
inline constexpr double kMaxTimeoutSeconds = 7 * 24 * 3600;

struct RunFlags {
  int jobs = 0;
  double timeout_seconds = 600;
  bool unconfined = false;
  std::uint64_t memory_limit = orchestrator::RunOptions{}.limits.address_space_bytes;
  std::uint64_t max_processes = orchestrator::RunOptions{}.limits.max_processes;
  std::uint64_t file_size_limit = orchestrator::RunOptions{}.limits.file_size_bytes;
  std::uint64_t disk_limit = orchestrator::RunOptions{}.limits.disk_bytes;
  std::string key;  // --key: the ledger's signing key, protected from the agents like the ledger
};

/// Adds --jobs, --timeout, --unconfined, --memory-limit, --max-processes,
/// --file-size-limit, --disk-limit and --key (ledger_access.h); the values are validated by CLI11
/// (exit 2, one line).
void add_run_flags(CLI::App& command, RunFlags* flags);

/// Sets options' jobs, timeout, confine and limits from the flags, and its protected
/// paths: the ledger's files (ledger_protected_paths), the signing key the flags
/// resolve to and the one $PROOFLINE_KEY names (ledger::resolve_key_path), each
/// with the signer's record beside it (ledger::signer_state_path), and the results a
/// report writes beside the ledger and in the current directory (CLAIMS.md,
/// CLAIMS.html, plots/): an agent whose folder holds them is not shown them.
void apply_run_flags(const RunFlags& flags, const std::string& ledger_path,
                     orchestrator::RunOptions* options);

}  // namespace proofline::cli
