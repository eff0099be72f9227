#pragma once
// The explained_by graph: which claims state a claim's mechanism (claims/README.md
// "Verdict and mechanism"). A claim's verdict is about its statement; the claims it
// names in explained_by are judged on their own and shown beside it, never folded
// into it. register and amend refuse an explained_by that names an unregistered
// claim or closes a cycle (a mechanism cannot be explained, in the end, by the claim
// it explains).
//
// The check reads the ledger, then the registry appends: two concurrent amendments of
// two different claims, each naming the other, can each pass it and together form a
// cycle (the ledger's schema orders versions of one id, not the graph across ids).
// Nothing depends on the graph being acyclic for correctness: the synthesis shows
// each named claim's status without following explained_by any further.

#include <map>
#include <string>
#include <vector>

#include "src/claims/claim.h"

namespace proofline::claims {

/// Claim id -> the ids its latest version names in explained_by.
using ExplanationGraph = std::map<std::string, std::vector<std::string>>;

/// The explained_by of a registered document (empty when it has none, as in
/// documents registered before the key existed).
std::vector<std::string> explained_by_of(const nlohmann::json& document);

/// Refuses `claim`'s explained_by against `graph`, the explained_by of every claim
/// as it would stand after `claim` is recorded (`claim`'s own entry included):
/// an id with no entry in `graph` is "not registered", and a path from `claim`
/// back to itself is a cycle.
/// \throws InputError "FILE: $.explained_by[0]: expected the id of a registered
///   claim, found \"x\", which is not registered" or "FILE: $.explained_by[1]:
///   expected explanations that do not lead back to \"a\", found the cycle a -> b -> a".
void check_explained_by(const Claim& claim, const ExplanationGraph& graph);

}  // namespace proofline::claims
