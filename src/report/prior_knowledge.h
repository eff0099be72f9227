#pragma once
// What was known when a claim's rule was written (claims/README.md "Prior
// knowledge"), kept apart in two kinds:
//   - what the ledger proves: the rule was frozen at T (the entry of the earliest
//     version with the current rule), its first verdict came at T′, and whether a
//     verdict of the claim predates T (the rule was then changed after results);
//   - what the researcher declares in the document's "prior_knowledge", which the
//     ledger cannot check and the report labels as a declaration.
// From both: confirmatory (declared unseen, and no verdict predates the rule),
// exploratory (declared seen, or a verdict predates the rule) or undeclared.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/claim.h"

namespace proofline::report {

struct RecordedVerdict;

enum class Design { kConfirmatory, kExploratory, kUndeclared };
/// "confirmatory", "exploratory", "undeclared".
const char* to_string(Design design);

/// The ledger entry at which the current rule was frozen.
struct RuleFrozen {
  int version = 1;        ///< the earliest version with the current rule
  std::uint64_t seq = 0;  ///< its ledger entry
  std::string time;       ///< its time, UTC
};

struct PriorKnowledgeStatus {
  std::optional<claims::PriorKnowledge> declared;
  RuleFrozen rule;
  /// The first verdict of a version with the current rule (none yet: empty).
  std::optional<std::uint64_t> first_verdict_seq;
  std::string first_verdict_time;
  /// The newest verdict of the claim recorded before the rule was frozen, if any.
  std::optional<std::uint64_t> verdict_before_rule_seq;
  Design design = Design::kUndeclared;
  /// Why that design, in one sentence.
  std::string why;
};

/// The decision rule of a registered document as the prior-knowledge question sees
/// it: "rule", "metrics" and every skeptic's refutes_if (a change elsewhere, an
/// agent or a plot, does not rewrite what was predicted).
nlohmann::json decision_rule_of(const nlohmann::json& document);

/// From the declared prior knowledge, when the current rule was frozen and the
/// claim's verdict entries (any version).
PriorKnowledgeStatus prior_knowledge_status(const std::optional<claims::PriorKnowledge>& declared,
                                            const RuleFrozen& rule,
                                            const std::vector<const RecordedVerdict*>& verdicts);

/// {"design", "why", "declared": {"results_seen", "what"} or null,
///  "ledger": {"rule_version", "rule_frozen_entry", "rule_frozen_time",
///             "first_verdict_entry", "first_verdict_time", "verdict_before_rule_entry"}}
nlohmann::json prior_knowledge_json(const PriorKnowledgeStatus& status);

}  // namespace proofline::report
