#include "src/common/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "src/common/error.h"
#include "src/common/json_file.h"

namespace proofline {
namespace {

// [A-Za-z_][A-Za-z0-9_-]*: a key that reads unquoted after a dot.
bool is_plain_key(std::string_view name) {
  if (name.empty()) return false;
  const auto letter = [](unsigned char c) { return std::isalpha(c) || c == '_'; };
  if (!letter(static_cast<unsigned char>(name.front()))) return false;
  return std::all_of(name.begin() + 1, name.end(), [&](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return letter(u) || std::isdigit(u) || c == '-';
  });
}

const std::string& or_default(const std::string& expected, const std::string& fallback) {
  return expected.empty() ? fallback : expected;
}

}  // namespace

JsonPath JsonPath::key(std::string_view name) const {
  JsonPath child = *this;
  if (is_plain_key(name)) {
    child.text_ += ".";
    child.text_ += name;
  } else {
    child.text_ += "[" + nlohmann::json(std::string(name)).dump() + "]";
  }
  return child;
}

JsonPath JsonPath::index(std::size_t i) const {
  JsonPath child = *this;
  child.text_ += "[" + std::to_string(i) + "]";
  return child;
}

JsonReader::JsonReader(const nlohmann::json& value, std::string origin, JsonPath path)
    : value_(&value), origin_(std::move(origin)), path_(std::move(path)) {}

void fail_at(const std::string& origin, const JsonPath& path, const std::string& message) {
  throw InputError(origin + ": " + path.text() + ": " + message);
}

void JsonReader::fail(const std::string& message) const { fail_at(origin_, path_, message); }

void JsonReader::fail_expected(const std::string& expected) const {
  fail("expected " + expected + ", found " + json_type_phrase(*value_));
}

const JsonReader& JsonReader::expect_object(const std::string& expected) const {
  if (!value_->is_object()) fail_expected(expected);
  return *this;
}

const JsonReader& JsonReader::expect_array(const std::string& expected) const {
  if (!value_->is_array()) fail_expected(expected);
  return *this;
}

void JsonReader::expect_keys(const std::vector<std::string>& allowed) const {
  for (const auto& item : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
    std::string list;
    for (const std::string& key : allowed) list += (list.empty() ? "" : ", ") + key;
    JsonReader(item.value(), origin_, path_.key(item.key()))
        .fail("expected one of the keys " + list + ", found an unknown key " +
              nlohmann::json(item.key()).dump());
  }
}

bool JsonReader::has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

JsonReader JsonReader::at(const std::string& key) const {
  const auto it = value_->find(key);
  if (it == value_->end()) {
    fail("expected the key " + nlohmann::json(key).dump() + ", found no such key");
  }
  return JsonReader(*it, origin_, path_.key(key));
}

std::optional<JsonReader> JsonReader::find(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return at(key);
}

JsonReader JsonReader::operator[](std::size_t i) const {
  return JsonReader((*value_)[i], origin_, path_.index(i));
}

template <>
std::string JsonReader::get<std::string>(const std::string& expected) const {
  if (!value_->is_string()) fail_expected(or_default(expected, "a string"));
  return value_->get<std::string>();
}

template <>
bool JsonReader::get<bool>(const std::string& expected) const {
  if (!value_->is_boolean()) fail_expected(or_default(expected, "true or false"));
  return value_->get<bool>();
}

template <>
double JsonReader::get<double>(const std::string& expected) const {
  if (!value_->is_number() || !std::isfinite(value_->get<double>())) {
    fail_expected(or_default(expected, "a finite number"));
  }
  return value_->get<double>();
}

template <>
std::int64_t JsonReader::get<std::int64_t>(const std::string& expected) const {
  if (!value_->is_number_integer()) fail_expected(or_default(expected, "an integer"));
  if (value_->is_number_unsigned() &&
      value_->get<std::uint64_t>() >
          static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    fail("expected " + or_default(expected, "an integer below 2^63") + ", found " + value_->dump());
  }
  return value_->get<std::int64_t>();
}

}  // namespace proofline
