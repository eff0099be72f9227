#include "src/common/canonical_json.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace proofline {
namespace {

// nlohmann::json keeps objects in a std::map (sorted keys) and prints doubles with
// the shortest round-trip representation (Grisu2), so dump() is canonical once
// non-finite numbers are excluded.
//
// The first non-finite number in document order, or null; *path receives its JSON
// path after the "$", formed only for the one found (every document hashed passes
// through here, and a path per member was most of its cost).
const nlohmann::json* non_finite_number(const nlohmann::json& node, std::string* path) {
  if (node.is_number_float()) return std::isfinite(node.get<double>()) ? nullptr : &node;
  if (node.is_object()) {
    for (const auto& [key, value] : node.get_ref<const nlohmann::json::object_t&>()) {
      if (const nlohmann::json* found = non_finite_number(value, path)) {
        path->insert(0, "." + key);
        return found;
      }
    }
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (const nlohmann::json* found = non_finite_number(node[i], path)) {
        path->insert(0, "[" + std::to_string(i) + "]");
        return found;
      }
    }
  }
  return nullptr;
}

void require_finite(const nlohmann::json& node) {
  std::string path;
  if (const nlohmann::json* found = non_finite_number(node, &path)) {
    throw std::invalid_argument("$" + path + ": expected a finite number, found " +
                                std::to_string(found->get<double>()));
  }
}

}  // namespace

std::string canonical_json(const nlohmann::json& document) {
  require_finite(document);
  try {
    return document.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
  } catch (const nlohmann::json::type_error& error) {
    throw std::invalid_argument(std::string("expected valid UTF-8 strings: ") + error.what());
  }
}

void append_canonical_string(const std::string& text, std::string* out) {
  // Printable ASCII but quote and backslash is written as it is (no escape applies).
  for (const char c : text) {
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') {
      *out += canonical_json(nlohmann::json(text));
      return;
    }
  }
  *out += '"';
  *out += text;
  *out += '"';
}

bool identical_json(const nlohmann::json& a, const nlohmann::json& b) {
  using Type = nlohmann::json::value_t;
  if (a.type() != b.type()) return false;
  switch (a.type()) {
    case Type::object: {
      const auto& x = a.get_ref<const nlohmann::json::object_t&>();
      const auto& y = b.get_ref<const nlohmann::json::object_t&>();
      if (x.size() != y.size()) return false;
      for (auto i = x.begin(), j = y.begin(); i != x.end(); ++i, ++j) {
        if (i->first != j->first || !identical_json(i->second, j->second)) return false;
      }
      return true;
    }
    case Type::array: {
      const auto& x = a.get_ref<const nlohmann::json::array_t&>();
      const auto& y = b.get_ref<const nlohmann::json::array_t&>();
      if (x.size() != y.size()) return false;
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (!identical_json(x[i], y[i])) return false;
      }
      return true;
    }
    case Type::number_float: {
      const double x = a.get<double>();
      const double y = b.get<double>();
      return std::memcmp(&x, &y, sizeof x) == 0;
    }
    case Type::binary:
      return false;
    default:  // null, boolean, string, integers: operator== compares the values
      return a == b;
  }
}

}  // namespace proofline
