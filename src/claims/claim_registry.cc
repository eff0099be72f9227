#include "src/claims/claim_registry.h"

#include <climits>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "src/claims/explained_by.h"
#include "src/claims/plan.h"
#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/json_members.h"
#include "src/common/parallel_for.h"
#include "src/common/pipeline.h"
#include "src/common/sha256.h"
#include "src/ledger/status_error.h"

namespace proofline::claims {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string absolute_path(const std::string& path) {
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  return (error ? fs::path(path) : absolute).lexically_normal().string();
}

// *field = the string `value`, moved; false when it is not a string.
bool take_string(json& value, std::string* field) {
  if (!value.is_string()) return false;
  *field = std::move(value.get_ref<std::string&>());
  return true;
}

bool is_int(const json& value) {
  if (value.is_number_unsigned()) {
    return value.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX);
  }
  return value.is_number_integer() && value.get<std::int64_t>() >= INT_MIN &&
         value.get<std::int64_t>() <= INT_MAX;
}

// The version a claim payload of the plain shape holds, read member by member
// without building the payload's document (for_each_member): an object, each member
// once, "version" an integer within an int, "hash" a string, a "document", and
// "source_path", "reason", "previous_hash" strings and "agents" as
// identities_from_json reads them when present. Then *version is what the full
// parse in registered_version_of reads from it; false (and *version unspecified)
// for any other payload, which the full parse decides.
bool read_plain_version(const std::string& payload, RegisteredVersion* version) {
  bool has_version = false;
  bool has_hash = false;
  bool has_document = false;
  std::optional<json> agents;
  const bool plain = for_each_member(payload, [&](const std::string& key, json&& value) {
    if (key == "version") {
      if (!is_int(value)) return false;
      version->version = value.get<int>();
      return has_version = true;
    }
    if (key == "hash") return has_hash = take_string(value, &version->hash);
    if (key == "source_path") return take_string(value, &version->source_path);
    if (key == "reason") return take_string(value, &version->reason);
    if (key == "previous_hash") return take_string(value, &version->previous_hash);
    if (key == "document") {
      version->document = std::move(value);
      return has_document = true;
    }
    if (key == "agents") agents = std::move(value);
    return true;  // "id" and any other member: not part of the version
  });
  if (!plain || !has_version || !has_hash || !has_document) return false;
  if (agents) {
    try {
      version->agents = identities_from_json(*agents);
    } catch (const json::exception&) {
      return false;
    }
  }
  return true;
}

}  // namespace

// A stored version is trusted only as far as its hash matches its document; one
// that does not is a damaged ledger `file` (a Corruption naming the entry).
ledger::Status registered_version_of(const ledger::Entry& entry, const std::string& file,
                                     RegisteredVersion* out) {
  auto damaged = [&](const std::string& what) {
    return ledger::Status::corruption(file + ": ledger entry " + std::to_string(entry.seq) +
                                          " (claim \"" + entry.claim_id + "\"): " + what,
                                      entry.seq);
  };
  RegisteredVersion version;
  if (!read_plain_version(entry.payload, &version)) {
    version = RegisteredVersion();
    json payload;
    try {
      payload = entry.payload_json();
    } catch (const json::exception& error) {
      return damaged("expected a JSON payload, found unparsable text");
    }
    try {
      version.version = payload.at("version").get<int>();
      version.hash = payload.at("hash").get<std::string>();
      version.source_path = payload.value("source_path", std::string());
      version.reason = payload.value("reason", std::string());
      version.previous_hash = payload.value("previous_hash", std::string());
      if (payload.contains("agents")) version.agents = identities_from_json(payload["agents"]);
      // Moved out last, when nothing else can fail: the payload is not read again.
      version.document = std::move(payload.at("document"));
    } catch (const json::exception& error) {
      return damaged("expected a claim payload, found " + payload.dump());
    }
  }
  if (sha256_hex(canonical_json(version.document)) != version.hash) {
    return damaged("expected the stored hash " + version.hash +
                   " to match the stored document, found a different digest");
  }
  version.seq = entry.seq;
  version.time = entry.time;
  *out = std::move(version);
  return ledger::Status::success();
}

ledger::Status with_blame_of_whole_read(ledger::Ledger& ledger, const ledger::Status& status) {
  if (!status.is_corruption()) return status;
  const ledger::Status whole = ledger.for_each([](const ledger::Entry&) { return true; });
  if (whole.ok()) return status;
  return ledger::Status::corruption(status.message() + "; reading every entry: " + whole.message(),
                                    status.bad_seq());
}

std::map<std::string, RegisteredClaim> claims_of(std::vector<ParsedVersion>&& versions,
                                                 std::vector<std::string>* order) {
  // The first bad entry in ledger order is the one named, as a sequential read would.
  for (const ParsedVersion& parsed : versions) ledger::throw_unless_ok(parsed.status);
  std::map<std::string, RegisteredClaim> claims;
  for (ParsedVersion& parsed : versions) {
    auto [it, inserted] = claims.try_emplace(parsed.claim_id);
    if (inserted) {
      it->second.id = parsed.claim_id;
      if (order) order->push_back(parsed.claim_id);
    }
    it->second.versions.push_back(std::move(parsed.version));
  }
  return claims;
}

namespace {

bool is_claim_entry(const ledger::Entry& entry) {
  return entry.kind == ledger::EntryKind::kClaimRegistered ||
         entry.kind == ledger::EntryKind::kClaimAmended;
}

ParsedVersion parsed_version_of(const ledger::Entry& entry, const std::string& file) {
  ParsedVersion parsed;
  parsed.claim_id = entry.claim_id;
  parsed.status = registered_version_of(entry, file, &parsed.version);
  return parsed;
}

// The claims of the whole ledger, or only of `only` through the claim index (with
// the verdict entries of its jobs in *verdicts, from the same read, when given).
std::map<std::string, RegisteredClaim> read_claims(ledger::Ledger& ledger,
                                                   std::vector<std::string>* order,
                                                   const std::optional<std::string>& only,
                                                   std::vector<ledger::Entry>* verdicts = nullptr) {
  // The scan reads (and checks) the entries; the claim entries' payloads are parsed
  // and their hashes checked on every core, a whole read's while the scan goes on,
  // and the first bad one in ledger order is the one named.
  const std::size_t threads = thread_count(only ? 1 : 0);
  Pipeline<ledger::Entry, ParsedVersion> parse(
      threads, [&](ledger::Entry& entry) { return parsed_version_of(entry, ledger.path()); });
  ledger::Status status = ledger.for_each(
      [&](const ledger::Entry& entry) {
        if (entry.kind == ledger::EntryKind::kVerdict && verdicts) verdicts->push_back(entry);
        if (is_claim_entry(entry)) parse.push(entry);
        return true;
      },
      only, ledger::ClaimEntries::kClaimAndJobs);
  if (only) status = with_blame_of_whole_read(ledger, status);
  ledger::throw_unless_ok(status);
  return claims_of(parse.finish(), order);
}

json payload_of(const Claim& claim, int version, const std::string& reason,
                const std::string& previous_hash, const std::vector<AgentIdentity>& agents) {
  json payload = {{"id", claim.id},
                  {"version", version},
                  {"hash", claim.hash},
                  {"document", claim.document},
                  {"source_path", absolute_path(claim.source_path)},
                  {"agents", identities_json(agents)}};
  if (version > 1) {
    payload["reason"] = reason;
    payload["previous_hash"] = previous_hash;
  }
  return payload;
}

// `graph` completed with every registered claim its explained_by lists reach, each
// with its latest version's explained_by, read one claim at a time through the
// claim index: check_explained_by follows only those paths, so it decides on this
// as on the whole ledger's graph. An id that is not registered stays out.
void add_reachable_claims(ClaimRegistry& registry, ExplanationGraph* graph) {
  std::vector<std::string> named;
  for (const auto& [id, explained_by] : *graph) {
    named.insert(named.end(), explained_by.begin(), explained_by.end());
  }
  std::set<std::string> looked_up;
  while (!named.empty()) {
    const std::string id = std::move(named.back());
    named.pop_back();
    if (graph->count(id) || !looked_up.insert(id).second) continue;
    const std::optional<RegisteredClaim> claim = registry.find(id);
    if (!claim) continue;
    std::vector<std::string> next = explained_by_of(claim->latest().document);
    named.insert(named.end(), next.begin(), next.end());
    (*graph)[id] = std::move(next);
  }
}

}  // namespace

const char* to_string(RegisterOutcome outcome) {
  switch (outcome) {
    case RegisterOutcome::kRegistered:
      return "registered";
    case RegisterOutcome::kUnchanged:
      return "unchanged";
    case RegisterOutcome::kAmended:
      return "amended";
  }
  return "";
}

std::vector<RegisterResult> ClaimRegistry::register_claims(const std::vector<Claim>& claims) {
  std::vector<std::vector<AgentIdentity>> agents;
  for (const Claim& claim : claims) agents.push_back(resolve_identities(claim));
  for (int attempt = 1;; ++attempt) {
    std::vector<RegisterResult> results;
    const ledger::Status status = try_register(claims, agents, &results);
    if (status.ok()) return results;
    // The schema refused the batch because another writer registered one of these
    // ids meanwhile: decide again on what it wrote (unchanged, or refused as changed).
    if (!status.is_conflict() || attempt == kConflictAttempts) ledger::throw_unless_ok(status);
  }
}

ledger::Status ClaimRegistry::try_register(const std::vector<Claim>& claims,
                                           const std::vector<std::vector<AgentIdentity>>& agents,
                                           std::vector<RegisterResult>* out) {
  // Each id of the batch is looked up through the claim index: O(log n) a claim,
  // whatever the size of the ledger.
  std::map<std::string, RegisteredClaim> registered;
  for (const Claim& claim : claims) {
    if (registered.count(claim.id)) continue;
    if (std::optional<RegisteredClaim> found = find(claim.id)) {
      registered.emplace(claim.id, std::move(*found));
    }
  }
  // Claims earlier in this same batch count as registered for the later ones.
  std::map<std::string, const Claim*> pending;
  std::vector<RegisterResult> results;
  std::vector<ledger::NewEntry> entries;
  std::vector<std::size_t> appended;  // index into results of each entry
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const Claim& claim = claims[i];
    RegisterResult result;
    result.id = claim.id;
    result.hash = claim.hash;
    result.source_path = claim.source_path;
    std::string current_hash;
    int current_version = 0;
    if (auto it = registered.find(claim.id); it != registered.end()) {
      current_hash = it->second.latest().hash;
      current_version = it->second.latest().version;
    } else if (auto p = pending.find(claim.id); p != pending.end()) {
      current_hash = p->second->hash;
      current_version = 1;
    }
    if (current_version == 0) {
      result.outcome = RegisterOutcome::kRegistered;
      result.version = 1;
      pending[claim.id] = &claim;
      entries.push_back(
          {ledger::EntryKind::kClaimRegistered, claim.id, payload_of(claim, 1, "", "", agents[i])});
      appended.push_back(results.size());
    } else if (current_hash == claim.hash) {
      result.outcome = RegisterOutcome::kUnchanged;
      result.version = current_version;
    } else {
      throw InputError(claim.source_path + ": claim \"" + claim.id + "\" is registered (version " +
                       std::to_string(current_version) + ", hash " + current_hash.substr(0, 12) +
                       ") with a different rule or content; its registered version is frozen: "
                       "to change it run `proofline amend " +
                       claim.source_path + " --reason TEXT`");
    }
    results.push_back(std::move(result));
  }
  // Every claim of the batch counts as registered for the others' explained_by.
  ExplanationGraph graph;
  for (const Claim& claim : claims) graph[claim.id] = claim.explained_by;
  add_reachable_claims(*this, &graph);
  for (const auto& [id, claim] : pending) check_explained_by(*claim, graph);
  if (!entries.empty()) {
    std::vector<std::uint64_t> seqs;
    const ledger::Status status = ledger_.append_batch(entries, &seqs);
    if (!status.ok()) return status;
    for (std::size_t i = 0; i < appended.size() && i < seqs.size(); ++i) {
      results[appended[i]].seq = seqs[i];
    }
  }
  *out = std::move(results);
  return ledger::Status::success();
}

RegisterResult ClaimRegistry::amend_claim(const Claim& claim, const std::string& reason) {
  if (reason.find_first_not_of(" \t\n") == std::string::npos) {
    throw InputError(claim.source_path +
                     ": expected a reason for the amendment (--reason TEXT), "
                     "found an empty one");
  }
  const std::vector<AgentIdentity> agents = resolve_identities(claim);
  for (int attempt = 1;; ++attempt) {
    RegisterResult result;
    const ledger::Status status = try_amend(claim, reason, agents, &result);
    if (status.ok()) return result;
    // Another amendment took this version number meanwhile: amend what it made.
    if (!status.is_conflict() || attempt == kConflictAttempts) ledger::throw_unless_ok(status);
  }
}

ledger::Status ClaimRegistry::try_amend(const Claim& claim, const std::string& reason,
                                        const std::vector<AgentIdentity>& agents,
                                        RegisterResult* out) {
  std::optional<RegisteredClaim> registered = find(claim.id);
  if (!registered) {
    throw InputError(claim.source_path + ": claim \"" + claim.id +
                     "\" is not registered, so there is nothing to amend: run `proofline "
                     "register " +
                     claim.source_path + "` first");
  }
  if (!claim.explained_by.empty()) {
    ExplanationGraph graph = {{claim.id, claim.explained_by}};
    add_reachable_claims(*this, &graph);
    check_explained_by(claim, graph);
  }
  const RegisteredVersion& current = registered->latest();
  RegisterResult result;
  result.id = claim.id;
  result.hash = claim.hash;
  result.source_path = claim.source_path;
  if (current.hash == claim.hash && current.agents && same_identities(*current.agents, agents)) {
    result.outcome = RegisterOutcome::kUnchanged;
    result.version = current.version;
    *out = std::move(result);
    return ledger::Status::success();
  }
  result.outcome = RegisterOutcome::kAmended;
  result.version = current.version + 1;
  std::uint64_t seq = 0;
  const ledger::Status status =
      ledger_.append({ledger::EntryKind::kClaimAmended, claim.id,
                      payload_of(claim, result.version, reason, current.hash, agents)},
                     &seq);
  if (!status.ok()) return status;
  result.seq = seq;
  *out = std::move(result);
  return ledger::Status::success();
}

void require_runnable(const Claim& claim) { plan_jobs(claim, 1, embedded_model_options()); }

std::optional<RegisteredClaim> ClaimRegistry::find(const std::string& id,
                                                   std::vector<ledger::Entry>* verdicts) {
  std::map<std::string, RegisteredClaim> claims = read_claims(ledger_, nullptr, id, verdicts);
  auto it = claims.find(id);
  if (it == claims.end()) return std::nullopt;
  return std::move(it->second);
}

std::vector<RegisteredClaim> ClaimRegistry::all(std::vector<ledger::Entry>* verdicts) {
  std::vector<std::string> order;
  std::map<std::string, RegisteredClaim> claims =
      read_claims(ledger_, &order, std::nullopt, verdicts);
  std::vector<RegisteredClaim> result;
  for (const std::string& id : order) result.push_back(std::move(claims[id]));
  return result;
}

Claim claim_from_registered(const RegisteredClaim& claim, const RegisteredVersion& version) {
  const std::string origin =
      version.source_path.empty() ? "ledger claim \"" + claim.id + "\"" : version.source_path;
  const std::string base = fs::path(version.source_path).parent_path().string();
  return claim_from_stored_document(version.document, version.hash, origin, base);
}

}  // namespace proofline::claims
