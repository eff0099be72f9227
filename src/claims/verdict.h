#pragma once
// The typed states of the claims vocabulary (docs/design.md §5): a job's verdict, an agent's
// role and a claim's state. Code compares these enums; their names ("CONFIRMED",
// "rebuild", "CONTESTED") exist only at the JSON and text boundary, converted here,
// the way ledger::EntryKind is in src/ledger/ledger.h.

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "src/rules/rule.h"

namespace proofline::claims {

/// Per-job verdict. CONFIRMED and BROKEN are decisive; INCONCLUSIVE is the rule's
/// "neither or both"; ERROR means the agent did not measure.
enum class Verdict { kConfirmed, kBroken, kInconclusive, kError };
/// "CONFIRMED", "BROKEN", "INCONCLUSIVE", "ERROR".
const char* to_string(Verdict verdict);
/// The verdict a name spells, or nothing for any other text.
std::optional<Verdict> parse_verdict(std::string_view name);
/// The verdict of a rule's decision.
Verdict verdict_of(rules::Decision decision);
/// CONFIRMED for BROKEN and back; nothing for a verdict that is not decisive.
std::optional<Verdict> opposite_of(Verdict verdict);
/// The name of a verdict, or "" for none (a record not judged, e.g. a job another run
/// is measuring).
std::string to_string(const std::optional<Verdict>& verdict);

/// Whose job it is: a rebuild measures the claim; a skeptic tries to refute it.
enum class Role { kRebuild, kSkeptic };
/// "rebuild" or "skeptic".
const char* to_string(Role role);
/// The role a name spells, or nothing for any other text.
std::optional<Role> parse_role(std::string_view name);

/// A claim's status, computed by the synthesis from its jobs' verdicts.
enum class ClaimState { kConfirmed, kBroken, kInconclusive, kContested, kIncomplete };
/// "CONFIRMED", "BROKEN", "INCONCLUSIVE", "CONTESTED", "INCOMPLETE".
const char* to_string(ClaimState state);
/// The claim state that a rebuild consensus on `verdict` gives (ERROR: INCOMPLETE).
ClaimState claim_state_of(Verdict verdict);

// Text: each value streams as its name.
std::ostream& operator<<(std::ostream& out, Verdict verdict);
std::ostream& operator<<(std::ostream& out, Role role);
std::ostream& operator<<(std::ostream& out, ClaimState state);

// JSON: each value is its name; reading any other JSON throws nlohmann::json::exception,
// so an unreadable payload is refused where payloads are parsed.
void to_json(nlohmann::json& json, Verdict verdict);
void from_json(const nlohmann::json& json, Verdict& verdict);
void to_json(nlohmann::json& json, Role role);
void from_json(const nlohmann::json& json, Role& role);
void to_json(nlohmann::json& json, ClaimState state);
void from_json(const nlohmann::json& json, ClaimState& state);

}  // namespace proofline::claims

namespace nlohmann {
/// A verdict that may be absent: null in JSON.
template <>
struct adl_serializer<std::optional<proofline::claims::Verdict>> {
  static void to_json(json& out, const std::optional<proofline::claims::Verdict>& verdict) {
    if (verdict) {
      out = *verdict;
    } else {
      out = nullptr;
    }
  }
  static void from_json(const json& in, std::optional<proofline::claims::Verdict>& verdict) {
    if (in.is_null()) {
      verdict.reset();
    } else {
      verdict = in.get<proofline::claims::Verdict>();
    }
  }
};
}  // namespace nlohmann
