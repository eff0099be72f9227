#pragma once
// Registered claims in the ledger: registration, amendment and look-up.
//
// A claim's first registration is a claim_registered entry (version 1); every
// amendment is a claim_amended entry with the next version number, a reason and
// the previous version's hash. Each entry holds the whole claim document, so the
// rule of every version stays frozen and visible; verdicts name the version and
// hash they were computed under. Payload:
//   {"id", "version", "hash", "document", "source_path", "agents"[, "reason", "previous_hash"]}
// "agents" (agent_identity.h) is each agent's identity as it resolved when the
// version was recorded; entries written before it existed have none.
//
// ClaimRegistry is a view over one Ledger; it holds no state of its own, so
// another process appending meanwhile is seen on the next call.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/agent_identity.h"
#include "src/claims/claim.h"
#include "src/ledger/ledger.h"

namespace proofline::claims {

/// One frozen version of a claim, as stored.
struct RegisteredVersion {
  int version = 1;
  std::string hash;           // hex SHA-256 of canonical_json(document)
  nlohmann::json document;    // the claim document as registered
  std::string source_path;    // absolute path of the file it came from
  std::string reason;         // why it was amended; empty for version 1
  std::string previous_hash;  // the amended version's hash; empty for version 1
  /// Each agent's identity when this version was recorded; none for an entry written
  /// before identities were recorded (its agents are "identity not recorded").
  std::optional<std::vector<AgentIdentity>> agents;
  std::uint64_t seq = 0;  // ledger entry
  std::string time;       // UTC, ISO 8601
};

struct RegisteredClaim {
  std::string id;
  std::vector<RegisteredVersion> versions;  // oldest first; never empty
  const RegisteredVersion& latest() const { return versions.back(); }
};

enum class RegisterOutcome { kRegistered, kUnchanged, kAmended };
/// "registered", "unchanged", "amended".
const char* to_string(RegisterOutcome outcome);

struct RegisterResult {
  RegisterOutcome outcome = RegisterOutcome::kUnchanged;
  std::string id;
  int version = 1;  // the version now current
  std::string hash;
  std::optional<std::uint64_t> seq;  // the appended entry; empty when unchanged
  std::string source_path;
};

class ClaimRegistry {
 public:
  explicit ClaimRegistry(ledger::Ledger& ledger) : ledger_(ledger) {}

  /// Registers every claim in one transaction, or none, each with its agents'
  /// identities as they resolve now (agent_identity.h): a claim already
  /// registered with the same hash is "unchanged"; one registered with another
  /// hash is refused with InputError pointing to `proofline amend FILE --reason TEXT`,
  /// and then nothing is appended. Concurrent registrations of one id are decided
  /// by the ledger's schema (one version 1 per id): the loser re-reads and is
  /// refused, or told "unchanged", exactly as if it had come second. Each new
  /// claim's explained_by must name claims registered before or in this batch, and
  /// close no cycle (explained_by.h); otherwise InputError and nothing is appended.
  /// Reads only the entries of the batch's ids and of the claims their explained_by
  /// reach, through the claim index: O(log n) a claim read in a ledger of n entries.
  std::vector<RegisterResult> register_claims(const std::vector<Claim>& claims);

  /// Appends the next version of a registered claim with a non-empty reason, with its
  /// agents' identities as they resolve now. An amendment identical to the current
  /// version, agent identities included, appends nothing ("unchanged"); the same
  /// document with a moved or changed agent (or one whose identity was never
  /// recorded) is a new version that re-records them.
  /// Throws InputError for an unregistered claim, an empty reason, or an explained_by
  /// naming an unregistered claim or closing a cycle (explained_by.h). Concurrent
  /// amendments get consecutive versions (the schema refuses a duplicate or a gap).
  RegisterResult amend_claim(const Claim& claim, const std::string& reason);

  /// The claim with every version, or nothing if `id` was never registered. Reads
  /// only its entries, through the claim index (ledger::ClaimEntries::kClaimAndJobs),
  /// each checked as the ledger's Options say; `verdicts`, when given, receives the
  /// verdict entries of its jobs from the same read, in ledger order.
  std::optional<RegisteredClaim> find(const std::string& id,
                                      std::vector<ledger::Entry>* verdicts = nullptr);
  /// Every registered claim, in order of first registration; `verdicts`, when given,
  /// receives every verdict entry of the ledger from the same read, in ledger order.
  std::vector<RegisteredClaim> all(std::vector<ledger::Entry>* verdicts = nullptr);

 private:
  /// Conflicts retried before giving up: each one means another writer appended,
  /// so this bounds only a pathological stream of concurrent writers.
  static constexpr int kConflictAttempts = 1000;
  /// One decision and its append; a Conflict status when the schema refused it.
  ledger::Status try_register(const std::vector<Claim>& claims,
                              const std::vector<std::vector<AgentIdentity>>& agents,
                              std::vector<RegisterResult>* out);
  ledger::Status try_amend(const Claim& claim, const std::string& reason,
                           const std::vector<AgentIdentity>& agents, RegisterResult* out);

  ledger::Ledger& ledger_;
};

/// One claim entry's stored version (`file` is the ledger's path): its payload
/// parsed and its hash checked against its document; a version whose hash does not
/// match, or a payload that is no claim payload, is a Corruption naming the entry.
ledger::Status registered_version_of(const ledger::Entry& entry, const std::string& file,
                                     RegisteredVersion* out);

/// A claim entry as registered_version_of read it.
struct ParsedVersion {
  std::string claim_id;
  ledger::Status status;
  RegisteredVersion version;
};

/// The claims `versions` (claim entries in ledger order) make, by id, each with its
/// versions oldest first; `order`, when given, receives the ids in order of first
/// registration. Throws the Status of the first entry in ledger order that did not
/// read (ledger::throw_error).
std::map<std::string, RegisteredClaim> claims_of(std::vector<ParsedVersion>&& versions,
                                                 std::vector<std::string>* order = nullptr);

/// The validated Claim of a registered version (its rule compiled from the frozen
/// text, agent paths anchored at the registered file's directory), with the
/// version's hash and without a copy of its document (claim_from_stored_document).
Claim claim_from_registered(const RegisteredClaim& claim, const RegisteredVersion& version);

/// Refuses a claim that could not run as registered: every agent must be an
/// executable regular file and every model named in params a file (the plan of
/// plan.h, at registration). Throws InputError "FILE: $.rebuilds[0].agent: ...".
/// register and amend call it before the ledger is opened, so nothing is appended.
void require_runnable(const Claim& claim);

/// `status` of a read of one claim's entries, with what a read of every entry says
/// when it is a Corruption: each entry of one claim is proved included in the
/// signed tree, and a proof also fails when a leaf on its audit path was rewritten,
/// so only the whole read names the rewritten entries. Other statuses unchanged.
ledger::Status with_blame_of_whole_read(ledger::Ledger& ledger, const ledger::Status& status);

}  // namespace proofline::claims
