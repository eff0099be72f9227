// proofline log: the ledger's entries, oldest first, as text or as JSON.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "src/claims/claim_registry.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/common/nearest_word.h"
#include "src/common/terminal_text.h"
#include "src/ledger/ledger.h"
#include "src/ledger/status_error.h"

namespace proofline::cli {
namespace {

struct LogArgs {
  std::string ledger;
  std::string claim;
  std::string key;
  bool json = false;
  bool oneline = false;
  bool unverified = false;
};

// A temporary file that holds the listing until the read has passed its checks
// against the signed root, so that a refused ledger prints none of its entries
// (a whole read compares the root only after its last entry). Removed on close.
class HeldOutput {
 public:
  HeldOutput() : file_(std::tmpfile()) {
    if (file_ == nullptr) throw_os_error("log: cannot create a temporary file", errno);
  }
  HeldOutput(const HeldOutput&) = delete;
  HeldOutput& operator=(const HeldOutput&) = delete;
  ~HeldOutput() { std::fclose(file_); }

  void write(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
      throw_os_error("log: cannot write a temporary file", errno);
  }

  /// Copies everything written to stdout.
  void release() {
    if (std::fflush(file_) != 0) throw_os_error("log: cannot write a temporary file", errno);
    std::rewind(file_);
    char buffer[1 << 16];
    std::size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, file_)) > 0) std::cout.write(buffer, got);
    if (std::ferror(file_)) throw_os_error("log: cannot read a temporary file", errno);
  }

 private:
  std::FILE* file_;
};

// One short line: "SEQ TIME KIND CLAIM vVERSION" for a claim entry, "... VERDICT
// ROLE[i]" for a verdict, the payload's first 60 characters otherwise.
std::string oneline_text(const ledger::Entry& entry) {
  std::string line = std::to_string(entry.seq) + " " + entry.time.substr(0, 19) + " " +
                     std::string(ledger::to_string(entry.kind)) + " " +
                     (entry.claim_id.empty() ? "-" : entry.claim_id);
  const nlohmann::json payload = nlohmann::json::parse(entry.payload, nullptr, false);
  if (payload.is_object() && payload.contains("verdict") && payload["verdict"].is_string()) {
    line += " " + payload["verdict"].get<std::string>();
    if (payload.contains("role") && payload.contains("roster_index"))
      line += " " +
              (payload["role"].is_string() ? payload["role"].get<std::string>()
                                           : payload["role"].dump()) +
              "[" + payload["roster_index"].dump() + "]";
  } else if (payload.is_object() && payload.contains("version")) {
    line += " v" + payload["version"].dump();
  } else {
    line += " " + entry.payload.substr(0, 60);
  }
  return visible_text(line);
}

nlohmann::json entry_json(const ledger::Entry& entry) {
  // A payload that is not JSON (a damaged ledger) is shown as the text it is.
  nlohmann::json payload = nlohmann::json::parse(entry.payload, nullptr, false);
  if (payload.is_discarded()) payload = entry.payload;
  return {{"seq", entry.seq},           {"kind", ledger::to_string(entry.kind)},
          {"claim_id", entry.claim_id}, {"time", entry.time},
          {"payload", payload},         {"leaf_hash", to_hex(entry.leaf_hash)}};
}

void add_log(CLI::App& app) {
  auto* cmd = app.add_subcommand("log", "List the ledger's entries, oldest first");
  auto args = std::make_shared<LogArgs>();
  add_ledger_option(*cmd, &args->ledger);
  cmd->add_option("--claim", args->claim, "Only the entries of this claim id");
  cmd->add_flag("--json", args->json,
                "Print a JSON array of {seq, kind, claim_id, time, payload, leaf_hash}");
  cmd->add_flag("--oneline", args->oneline,
                "One short line per entry: seq, time, kind, claim, version or verdict")
      ->excludes("--json");
  add_reader_options(*cmd, &args->unverified, &args->key);
  set_run(*cmd, [args] {
    const std::string path = ledger_path(args->ledger);
    // Like every reader, each entry is checked against its leaf and the leaves
    // against the latest signed checkpoint, under the log key when there is one; a
    // ledger written by the library alone, with no key anywhere, is still listed.
    const bool keyed = !args->key.empty() || std::filesystem::exists(path + ".vkey");
    std::unique_ptr<ledger::Ledger> ledger =
        keyed ? open_verified(path, args->unverified, nullptr, args->key)
              : open_existing(path, reader_options(args->unverified));
    // Entries are streamed into a held file, so a long ledger is never in memory whole.
    HeldOutput held;
    bool first = true;
    const ledger::Status status = ledger->for_each(
        [&](const ledger::Entry& entry) {
          if (args->json) {
            held.write((first ? "[\n  " : ",\n  ") + entry_json(entry).dump());
          } else if (args->oneline) {
            held.write(oneline_text(entry) + "\n");
          } else {
            held.write(std::to_string(entry.seq) + "  " + entry.time + "  " +
                       std::string(ledger::to_string(entry.kind)) + "  " +
                       (entry.claim_id.empty() ? "-" : entry.claim_id) + "  " + entry.payload +
                       "\n");
          }
          first = false;
          return true;
        },
        args->claim.empty() ? std::nullopt : std::optional<std::string>(args->claim));
    ledger::throw_unless_ok(
        args->claim.empty() ? status : claims::with_blame_of_whole_read(*ledger, status));
    if (first && !args->claim.empty()) {
      // A claim id with no entry at all is a mistake, not an empty history.
      std::vector<std::string> ids;
      for (const auto& claim : claims::ClaimRegistry(*ledger).all()) ids.push_back(claim.id);
      throw InputError(path + ": log --claim: expected a claim id with entries in the ledger, " +
                       "found \"" + args->claim + "\"" + did_you_mean(args->claim, ids) +
                       " (see `proofline status`)");
    }
    if (args->json) held.write(first ? "[]\n" : "\n]\n");
    held.release();
    std::cout.flush();
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 90, add_log);

}  // namespace
}  // namespace proofline::cli
