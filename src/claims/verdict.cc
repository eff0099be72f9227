#include "src/claims/verdict.h"

#include <array>
#include <utility>

namespace proofline::claims {
namespace {

using nlohmann::json;

constexpr std::array<std::pair<Verdict, const char*>, 4> kVerdicts{{
    {Verdict::kConfirmed, "CONFIRMED"},
    {Verdict::kBroken, "BROKEN"},
    {Verdict::kInconclusive, "INCONCLUSIVE"},
    {Verdict::kError, "ERROR"},
}};
constexpr std::array<std::pair<Role, const char*>, 2> kRoles{{
    {Role::kRebuild, "rebuild"},
    {Role::kSkeptic, "skeptic"},
}};
constexpr std::array<std::pair<ClaimState, const char*>, 5> kClaimStates{{
    {ClaimState::kConfirmed, "CONFIRMED"},
    {ClaimState::kBroken, "BROKEN"},
    {ClaimState::kInconclusive, "INCONCLUSIVE"},
    {ClaimState::kContested, "CONTESTED"},
    {ClaimState::kIncomplete, "INCOMPLETE"},
}};

template <typename Enum, std::size_t N>
const char* name_in(const std::array<std::pair<Enum, const char*>, N>& names, Enum value) {
  for (const auto& [candidate, name] : names) {
    if (candidate == value) return name;
  }
  return "?";
}

template <typename Enum, std::size_t N>
std::optional<Enum> value_in(const std::array<std::pair<Enum, const char*>, N>& names,
                             std::string_view text) {
  for (const auto& [value, name] : names) {
    if (text == name) return value;
  }
  return std::nullopt;
}

template <typename Enum, std::size_t N>
Enum parse_json(const std::array<std::pair<Enum, const char*>, N>& names, const json& in,
                const char* what) {
  if (in.is_string()) {
    if (const auto value = value_in(names, in.get_ref<const std::string&>())) return *value;
  }
  std::string expected;
  for (const auto& [value, name] : names)
    expected += (expected.empty() ? "" : ", ") + std::string(name);
  throw json::other_error::create(
      501, std::string("expected ") + what + " (" + expected + "), found " + in.dump(), &in);
}

}  // namespace

const char* to_string(Verdict verdict) { return name_in(kVerdicts, verdict); }
std::optional<Verdict> parse_verdict(std::string_view name) { return value_in(kVerdicts, name); }
std::string to_string(const std::optional<Verdict>& verdict) {
  return verdict ? to_string(*verdict) : "";
}

Verdict verdict_of(rules::Decision decision) {
  switch (decision) {
    case rules::Decision::kConfirmed:
      return Verdict::kConfirmed;
    case rules::Decision::kBroken:
      return Verdict::kBroken;
    case rules::Decision::kInconclusive:
      return Verdict::kInconclusive;
  }
  return Verdict::kInconclusive;
}

std::optional<Verdict> opposite_of(Verdict verdict) {
  if (verdict == Verdict::kConfirmed) return Verdict::kBroken;
  if (verdict == Verdict::kBroken) return Verdict::kConfirmed;
  return std::nullopt;
}

const char* to_string(Role role) { return name_in(kRoles, role); }
std::optional<Role> parse_role(std::string_view name) { return value_in(kRoles, name); }

const char* to_string(ClaimState state) { return name_in(kClaimStates, state); }

ClaimState claim_state_of(Verdict verdict) {
  switch (verdict) {
    case Verdict::kConfirmed:
      return ClaimState::kConfirmed;
    case Verdict::kBroken:
      return ClaimState::kBroken;
    case Verdict::kInconclusive:
      return ClaimState::kInconclusive;
    case Verdict::kError:
      return ClaimState::kIncomplete;
  }
  return ClaimState::kIncomplete;
}

std::ostream& operator<<(std::ostream& out, Verdict verdict) { return out << to_string(verdict); }
std::ostream& operator<<(std::ostream& out, Role role) { return out << to_string(role); }
std::ostream& operator<<(std::ostream& out, ClaimState state) { return out << to_string(state); }

void to_json(json& out, Verdict verdict) { out = to_string(verdict); }
void from_json(const json& in, Verdict& verdict) {
  verdict = parse_json(kVerdicts, in, "a verdict");
}
void to_json(json& out, Role role) { out = to_string(role); }
void from_json(const json& in, Role& role) { role = parse_json(kRoles, in, "a role"); }
void to_json(json& out, ClaimState state) { out = to_string(state); }
void from_json(const json& in, ClaimState& state) {
  state = parse_json(kClaimStates, in, "a claim state");
}

}  // namespace proofline::claims
