#include "src/common/canonical_json.h"

#include <cmath>
#include <stdexcept>

namespace proofline {
namespace {

// nlohmann::json keeps objects in a std::map (sorted keys) and prints doubles with
// the shortest round-trip representation (Grisu2), so dump() is canonical once
// non-finite numbers are excluded.
void require_finite(const nlohmann::json& node, const std::string& path) {
  if (node.is_number_float() && !std::isfinite(node.get<double>())) {
    throw std::invalid_argument(path + ": expected a finite number, found " +
                                std::to_string(node.get<double>()));
  }
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) require_finite(value, path + "." + key);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      require_finite(node[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

}  // namespace

std::string canonical_json(const nlohmann::json& document) {
  require_finite(document, "$");
  try {
    return document.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
  } catch (const nlohmann::json::type_error& error) {
    throw std::invalid_argument(std::string("expected valid UTF-8 strings: ") + error.what());
  }
}

}  // namespace proofline
