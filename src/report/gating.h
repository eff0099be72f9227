#pragma once
// CI gating on claim statuses: `proofline status --fail-on LIST` and `--junit FILE`.
//
// A gate is a set of states; a claim fails the gate when its status is one of them,
// or when STALE is in the set and the claim is stale. The JUnit document has one
// testsuite "proofline" with one testcase per claim (classname "proofline.claims",
// name the claim id); a failing claim's testcase holds a <failure> whose message
// names the state(s) and whose text lists the synthesis' reasons.

#include <set>
#include <string>
#include <vector>

#include "src/report/synthesis.h"

namespace proofline::report {

/// States a gate may name: the five statuses and STALE.
const std::vector<std::string>& gate_states();

/// Parses "BROKEN,CONTESTED" (commas, any order, case-sensitive, no repeats needed).
/// Throws InputError naming the unknown word and listing the accepted ones.
std::set<std::string> parse_gate(const std::vector<std::string>& words);

/// The gate's states that `status` is in (empty: it passes).
std::vector<std::string> failed_states(const ClaimStatus& status,
                                       const std::set<std::string>& gate);

/// The JUnit XML document for `statuses` under `gate` (UTF-8, escaped).
std::string junit_xml(const std::vector<ClaimStatus>& statuses, const std::set<std::string>& gate);

}  // namespace proofline::report
