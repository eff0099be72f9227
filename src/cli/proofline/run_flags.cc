#include "src/cli/proofline/run_flags.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/ledger/signer_state.h"
#include "src/ledger/signing.h"

namespace proofline::cli {
namespace {

std::string at_least_one(const std::string& text) {
  try {
    std::size_t used = 0;
    const long long value = std::stoll(text, &used);
    if (used == text.size() && value >= 1) return "";
  } catch (const std::exception&) {
  }
  return "must be >= 1, found " + text;
}

std::string timeout_in_range(const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value) && value >= kMinTimeoutSeconds &&
        value <= kMaxTimeoutSeconds)
      return "";
  } catch (const std::exception&) {
  }
  return "must be between 0.1 and 604800 seconds (7 days), found " + text;
}

}  // namespace

void add_run_flags(CLI::App& command, RunFlags* flags) {
  command.add_option("--jobs,-j", flags->jobs, "Agents running at once (default: cores)")
      ->check(CLI::Validator(at_least_one, "INT>=1"));
  command
      .add_option("--timeout", flags->timeout_seconds,
                  "Wall-clock limit per agent in seconds, 0.1 to 604800 (7 days); default 600")
      ->check(CLI::Validator(timeout_in_range, "SECONDS"));
  command.add_flag("--unconfined", flags->unconfined,
                   "Run agents without confinement (no Landlock, namespaces or limits); for "
                   "kernels that offer none. Recorded in every verdict's provenance");
  command
      .add_option("--memory-limit", flags->memory_limit,
                  "Address space per agent process, e.g. 4G; 0 = unlimited (default 4G)")
      ->transform(CLI::AsSizeValue(false));
  command.add_option("--max-processes", flags->max_processes,
                     "Processes and threads per agent, its descendants included; 0 = unlimited "
                     "(default 256)");
  command
      .add_option("--file-size-limit", flags->file_size_limit,
                  "Largest file an agent may write, e.g. 1G; 0 = unlimited (default 1G)")
      ->transform(CLI::AsSizeValue(false));
  command
      .add_option("--disk-limit", flags->disk_limit,
                  "Size of a confined agent's work directory (a tmpfs, so memory), e.g. 256M; "
                  "a write beyond it fails and makes the job an ERROR (default 1G)")
      ->transform(CLI::AsSizeValue(false))
      ->check(CLI::Range(std::uint64_t{1} << 16, std::uint64_t{1} << 50));
  add_signing_key_option(command, &flags->key);
}

void apply_run_flags(const RunFlags& flags, const std::string& ledger_path,
                     orchestrator::RunOptions* options) {
  options->jobs = flags.jobs;
  options->timeout = std::chrono::milliseconds(
      static_cast<long long>(std::llround(flags.timeout_seconds * 1000.0)));
  options->confine = !flags.unconfined;
  options->limits.address_space_bytes = flags.memory_limit;
  options->limits.max_processes = flags.max_processes;
  options->limits.file_size_bytes = flags.file_size_limit;
  options->limits.disk_bytes = flags.disk_limit;
  options->protected_paths = orchestrator::ledger_protected_paths(ledger_path);
  // The signing key and the signer's record beside it, wherever they are (--key,
  // else $PROOFLINE_KEY, else LEDGER.key; an environment key is protected as well
  // when --key names another).
  for (const std::string& key : {key_path(ledger_path, flags.key), key_path(ledger_path, "")}) {
    options->protected_paths.push_back(key);
    options->protected_paths.push_back(ledger::signer_state_path(key));
  }
  std::error_code error;
  const std::filesystem::path ledger_directory =
      std::filesystem::absolute(ledger_path, error).parent_path();
  for (const std::filesystem::path& directory :
       {ledger_directory, std::filesystem::current_path(error)})
    for (const char* result : {"CLAIMS.md", "CLAIMS.html", "plots"})
      options->protected_paths.push_back((directory / result).string());
}

}  // namespace proofline::cli
