// proofline demo: the whole workflow on the shipped claims and the embedded default
// model — register, run every rebuild and skeptic, write DIR/CLAIMS.md and its plots.
// Shipped amendments (CLAIMS/amendments/ID.vN.json with the reason in ID.vN.reason)
// are applied after the claims are registered, so version 1 of an amended claim stays
// in the ledger (and in git) and version N carries its reason (claims/README.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>

#include "src/claims/claim_registry.h"
#include "src/claims/plan.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/cli/proofline/run_flags.h"
#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"
#include "src/orchestrator/run_plan.h"
#include "src/orchestrator/runner.h"
#include "src/report/claims_report.h"

#ifndef PROOFLINE_CLAIMS_DIR
#define PROOFLINE_CLAIMS_DIR "claims"
#endif

namespace proofline::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string directory = "proofline-demo";
  std::string claims = PROOFLINE_CLAIMS_DIR;
  RunFlags flags;
  bool json = false;  // one JSON document on stdout instead of the text
};

std::vector<std::string> claim_files_in(const std::string& directory) {
  std::error_code error;
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, error)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  if (error) throw_os_error(directory + ": cannot read the claims directory", error.value());
  if (files.empty()) throw InputError(directory + ": expected claim files (*.json), found none");
  std::sort(files.begin(), files.end());
  return files;
}

bool has_version_with_hash(claims::ClaimRegistry& registry, const std::string& id,
                           const std::string& hash) {
  const std::optional<claims::RegisteredClaim> claim = registry.find(id);
  if (!claim) return false;
  for (const claims::RegisteredVersion& version : claim->versions) {
    if (version.hash == hash) return true;
  }
  return false;
}

// Registers the claims, then each shipped amendment in file-name order; a claim or
// amendment already in the ledger (a rerun) is left as it is.
void register_with_amendments(claims::ClaimRegistry& registry,
                              const std::vector<claims::Claim>& claims,
                              const std::string& claims_directory, std::ostream& out) {
  std::vector<claims::Claim> fresh;
  for (const claims::Claim& claim : claims) {
    if (has_version_with_hash(registry, claim.id, claim.hash)) {
      out << "register " << claim.id << ": unchanged (already in the ledger)\n";
    } else {
      fresh.push_back(claim);
    }
  }
  for (const claims::RegisterResult& result : registry.register_claims(fresh)) {
    out << "register " << result.id << ": " << claims::to_string(result.outcome) << ", version "
        << result.version << "\n";
  }
  const fs::path amendments = fs::path(claims_directory) / "amendments";
  if (!fs::is_directory(amendments)) return;
  for (const std::string& file : claim_files_in(amendments.string())) {
    const claims::Claim claim = claims::load_claim_file(file);
    if (has_version_with_hash(registry, claim.id, claim.hash)) continue;
    const std::string reason_file = fs::path(file).replace_extension(".reason").string();
    std::ifstream in(reason_file);
    if (!in) throw InputError(reason_file + ": expected the reason for " + file + ", found none");
    const std::string reason((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
    const claims::RegisterResult result = registry.amend_claim(claim, reason);
    out << "amend " << result.id << ": " << claims::to_string(result.outcome) << ", version "
        << result.version << " (" << file << ")\n";
  }
}

// The verifier key beside the signing key KEY.key (KEY.vkey, as keygen and a new
// ledger write them), else the ledger's own LEDGER.vkey.
std::string verifier_key_path(const std::string& key_path, const std::string& ledger_path) {
  const fs::path key(key_path);
  if (key.extension() == ".key") {
    const fs::path vkey = fs::path(key).replace_extension(".vkey");
    if (fs::exists(vkey)) return vkey.string();
  }
  return ledger_path + ".vkey";
}

int run_demo(const DemoArgs& args) {
  std::vector<claims::Claim> claims;
  for (const std::string& file : claim_files_in(args.claims)) {
    claims.push_back(claims::load_claim_file(file));
  }
  std::error_code error;
  fs::create_directories(args.directory, error);
  if (error) throw_os_error(args.directory + ": cannot create", error.value());
  const std::string ledger_path = (fs::path(args.directory) / "proofline.db").string();
  const std::string report_path = (fs::path(args.directory) / "CLAIMS.md").string();

  const std::string checkpoint_path = (fs::path(args.directory) / "checkpoint.txt").string();
  std::unique_ptr<ledger::Ledger> ledger =
      open_for_append(ledger_path, args.flags.key, ledger::Options{});
  claims::ClaimRegistry registry(*ledger);
  std::ostringstream unused;  // --json prints one document, so the lines go nowhere
  std::ostream& text = args.json ? static_cast<std::ostream&>(unused) : std::cout;
  register_with_amendments(registry, claims, args.claims, text);

  const std::string run_directory = orchestrator::make_run_directory("");
  const std::vector<orchestrator::ClaimJobs> work =
      orchestrator::plan_registered_claims(registry.all(), run_directory, /*lenient=*/false).work;
  orchestrator::RunOptions options;
  apply_run_flags(args.flags, ledger_path, &options);
  options.run_directory = run_directory;
  options.progress = stderr_is_terminal();
  const orchestrator::RunSummary summary = orchestrator::run_jobs(work, *ledger, options);
  const double seconds = std::chrono::duration<double>(summary.elapsed).count();
  text << "run: " << count_text(summary.recorded, "job") << " recorded (" << summary.errors
       << " ERROR), " << summary.skipped << " already recorded, in " << seconds_text(seconds)
       << "\n";
  if (summary.interrupted) return 128 + summary.signal;
  const std::string signing_key = key_path(ledger_path, args.flags.key);

  report::ReportInput input = report::gather_report_input(*ledger, claims::PlanOptions{});
  // The checkpoint of this head is published beside CLAIMS.md: the one stored when
  // it covers the head already (a rerun that appended nothing), else a new one.
  std::vector<ledger::StoredCheckpoint> stored;
  ledger::throw_unless_ok(ledger->stored_checkpoints(&stored));
  ledger::StoredCheckpoint checkpoint;
  if (!stored.empty() && stored.back().size == input.head.size &&
      stored.back().root == input.head.root) {
    checkpoint = stored.back();
  } else {
    ledger::throw_unless_ok(ledger->sign_checkpoint(&checkpoint));
  }
  input.checkpoint_note = checkpoint.note;
  write_file_atomically(checkpoint_path, checkpoint.note);
  report::write_claims_report(report_path, input);
  if (args.json) {
    nlohmann::json statuses = nlohmann::json::array();
    for (const report::ClaimStatus& status : input.statuses) {
      statuses.push_back(report::status_json(status));
    }
    std::cout << json_text(nlohmann::json{
                     {"report", report_path},
                     {"ledger", ledger_path},
                     {"head", {{"size", input.head.size}, {"root", to_hex(input.head.root)}}},
                     {"run",
                      {{"recorded", summary.recorded},
                       {"errors", summary.errors},
                       {"skipped", summary.skipped},
                       {"elapsed_seconds", seconds}}},
                     {"claims", statuses}})
              << "\n";
    return 0;
  }
  std::cout << "\n";
  for (const report::ClaimStatus& status : input.statuses) {
    std::cout << "  " << status.id << ": " << status.status << " (rebuilds "
              << (status.rebuilds.verdict_name().empty() ? "-" : status.rebuilds.verdict_name())
              << " " << status.rebuilds.agree << "/" << status.rebuilds.total
              << ", skeptics refuting " << status.skeptics.refuted << "/" << status.skeptics.total
              << ")" << (status.mechanism.empty() ? "" : " · " + status.mechanism_text()) << "\n";
  }
  std::cout << "\nReport: " << report_path << " (plots in " << args.directory << "/plots/)\n"
            << "Ledger: " << ledger_path << ", head " << input.head.size << ":"
            << to_hex(input.head.root) << "\n"
            << "Checkpoint: " << checkpoint_path << " (signed by " << signing_key << ")\n"
            << "Check it: proofline verify --ledger " << ledger_path << " --checkpoint "
            << checkpoint_path << " --key " << verifier_key_path(signing_key, ledger_path) << "\n";
  return 0;
}

void add_demo(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* command = app.add_subcommand(
      "demo",
      "Register the shipped claims, run every agent on the embedded default model, write "
      "DIR/CLAIMS.md");
  command->add_option("--dir", args->directory, "Output directory (default proofline-demo)");
  command->add_option("--claims", args->claims,
                      "Directory of claim files (default: the shipped ones)");
  add_run_flags(*command, &args->flags);
  command->add_flag("--json", args->json, "One JSON document on stdout instead of the summary");
  set_run(*command, [args] { return run_demo(*args); });
}

const CommandRegistration kRegistration("proofline", 5, add_demo);

}  // namespace
}  // namespace proofline::cli
