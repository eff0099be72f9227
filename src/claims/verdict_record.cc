#include "src/claims/verdict_record.h"

namespace proofline::claims {

Confinement confinement_from_json(const nlohmann::json& json) {
  if (json.is_null()) return std::monostate{};
  if (json.is_string() && json.get<std::string>() == "unconfined") return Unconfined{};
  if (json.is_object()) return SandboxDescription{json};
  throw nlohmann::json::type_error::create(
      302, "expected null, \"unconfined\" or a sandbox description object, found " + json.dump(),
      &json);
}

nlohmann::json confinement_json(const Confinement& confinement) {
  if (std::holds_alternative<Unconfined>(confinement)) return "unconfined";
  if (const auto* sandbox = std::get_if<SandboxDescription>(&confinement)) {
    return sandbox->description;
  }
  return nullptr;
}

}  // namespace proofline::claims
