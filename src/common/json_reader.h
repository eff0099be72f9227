#pragma once
// Reading a parsed JSON document against its schema, with one-line diagnostics.
//
// A JsonReader is a cursor on one value of a document: it knows the document's
// origin (a file name, "agent stdout") and the value's JSON path, and every check
// it makes throws InputError "ORIGIN: PATH: expected X, found Y", e.g.
//   "claims/x.json: $.rebuilds[0].agent: expected a string, found a number"
//   "job.json: $.params: expected the key \"alpha\", found no such key"
//
// JSON paths have one spelling, the same in every message of every reader:
// "$" is the root, ".key" a member whose key is a plain name ([A-Za-z_][A-Za-z0-9_-]*),
// "[\"odd key\"]" (the key as a JSON string) any other member, "[3]" an element.
//
// A reader refers to the value it reads; the document must outlive it.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace proofline {

/// A JSON path in the one spelling above.
class JsonPath {
 public:
  /// The root, "$".
  JsonPath() = default;
  /// The member `name` of the object at this path.
  JsonPath key(std::string_view name) const;
  /// The element `i` of the array at this path.
  JsonPath index(std::size_t i) const;
  const std::string& text() const { return text_; }

 private:
  std::string text_ = "$";
};

/// Throws InputError "ORIGIN: PATH: MESSAGE": for a check on a value that need not be
/// in the document (a default), or that is not JSON at all (a value derived from it).
[[noreturn]] void fail_at(const std::string& origin, const JsonPath& path,
                          const std::string& message);

class JsonReader {
 public:
  /// A reader on `value`, found at `path` of the document named `origin`.
  JsonReader(const nlohmann::json& value, std::string origin, JsonPath path = {});

  const nlohmann::json& json() const { return *value_; }
  const std::string& origin() const { return origin_; }
  const JsonPath& path() const { return path_; }

  /// Throws InputError "ORIGIN: PATH: MESSAGE".
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws InputError "ORIGIN: PATH: expected EXPECTED, found TYPE" (json_type_phrase).
  [[noreturn]] void fail_expected(const std::string& expected) const;

  /// Checks that the value is an object; `expected` names it in the error.
  const JsonReader& expect_object(const std::string& expected = "an object") const;
  /// Checks that the value is an array; `expected` names it in the error.
  const JsonReader& expect_array(const std::string& expected = "an array") const;
  /// Checks that the object has no key outside `allowed` (a misspelt key must not
  /// be silently ignored): "PATH.KEY: expected one of the keys A, B, found an
  /// unknown key \"KEY\"". Precondition: the value is an object.
  void expect_keys(const std::vector<std::string>& allowed) const;

  /// Whether the value is an object that has `key`.
  bool has(const std::string& key) const;
  /// The member `key`: "PATH: expected the key \"KEY\", found no such key" when the
  /// object lacks it. Precondition: the value is an object.
  JsonReader at(const std::string& key) const;
  /// The member `key`, or nothing when the object lacks it. Precondition: an object.
  std::optional<JsonReader> find(const std::string& key) const;
  /// Elements or members. Precondition of operator[]: an array and i < size().
  std::size_t size() const { return value_->size(); }
  JsonReader operator[](std::size_t i) const;

  /// The value as T: std::string, bool, double (finite) or std::int64_t. A value of
  /// another type fails with "expected EXPECTED, found TYPE"; an empty `expected`
  /// says "a string", "true or false", "a finite number" or "an integer" (one below
  /// 2^63: an int64_t).
  template <typename T>
  T get(const std::string& expected = {}) const;
  /// at(key).get<T>(expected).
  template <typename T>
  T require(const std::string& key, const std::string& expected = {}) const {
    return at(key).get<T>(expected);
  }
  /// The member `key` as T, or nothing when the object lacks it.
  template <typename T>
  std::optional<T> optional(const std::string& key, const std::string& expected = {}) const {
    if (!has(key)) return std::nullopt;
    return at(key).get<T>(expected);
  }

 private:
  const nlohmann::json* value_;
  std::string origin_;
  JsonPath path_;
};

template <>
std::string JsonReader::get<std::string>(const std::string& expected) const;
template <>
bool JsonReader::get<bool>(const std::string& expected) const;
template <>
double JsonReader::get<double>(const std::string& expected) const;
template <>
std::int64_t JsonReader::get<std::int64_t>(const std::string& expected) const;

}  // namespace proofline
