#pragma once
// CI gating on claim statuses: `proofline status --fail-on LIST` and `--junit FILE`.
//
// A gate is a set of states; a claim fails the gate when its status is one of them,
// or when STALE is in the set and the claim is stale. The JUnit document is written
// as pytest writes one: one testsuite "proofline" with one testcase per claim
// (classname "proofline.claims", name the claim id, time the seconds its deciding
// jobs' agents ran). A claim failing the gate as INCOMPLETE (an agent ERROR, or a job
// never run) holds an <error>, counted in errors=; in any other gated state (BROKEN,
// CONTESTED, ...) a <failure>, counted in failures=. The message names each state and
// why: the synthesis' first reason, or for STALE the staleness itself. Suite-level
// <properties> (where the JUnit schema allows them) carry the proofline version, the
// ledger head and each claim's hash and version.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "src/report/synthesis.h"

namespace proofline::report {

/// States a gate may name: the five statuses and STALE.
const std::vector<std::string>& gate_states();

/// Parses "BROKEN,CONTESTED" (commas, any order, any case: "broken" is BROKEN).
/// Throws InputError naming the unknown word, listing the accepted ones and the
/// nearest of them.
std::set<std::string> parse_gate(const std::vector<std::string>& words);

/// The gate's states that `status` is in (empty: it passes).
std::vector<std::string> failed_states(const ClaimStatus& status,
                                       const std::set<std::string>& gate);

/// What the JUnit document says beside the statuses (each part left out when empty).
struct JunitContext {
  std::string version;                              // the proofline version
  std::string ledger_head;                          // "SIZE:ROOT" of the ledger read
  std::string timestamp;                            // when the document was written, ISO 8601
  std::map<std::string, std::string> claim_hashes;  // claim id -> its latest version's SHA-256
};

/// The JUnit XML document for `statuses` under `gate` (UTF-8, escaped).
std::string junit_xml(const std::vector<ClaimStatus>& statuses, const std::set<std::string>& gate,
                      const JunitContext& context = {});

}  // namespace proofline::report
