#pragma once
// Canonical JSON: the byte form that is hashed and stored in the ledger.
//
// Object keys sorted by their UTF-8 bytes, no insignificant white space, strings
// escaped minimally (UTF-8 kept as is), integers in decimal, other numbers in the
// shortest form that parses back to the same double. Equal documents give equal
// bytes on every machine. NaN and infinities have no JSON form and are refused.

#include <nlohmann/json.hpp>
#include <string>

namespace proofline {

/// Throws std::invalid_argument naming the JSON path of a NaN or infinite number,
/// or of a string that is not valid UTF-8.
std::string canonical_json(const nlohmann::json& document);

/// Appends canonical_json(nlohmann::json(text)) to *out: a string as it is within a
/// canonical document, for callers that write a small canonical object key by key
/// (keys in sorted order) instead of building it. Throws as canonical_json does.
void append_canonical_string(const std::string& text, std::string* out);

/// True only when `a` and `b` are the same document value for value, each number of
/// the same JSON type with the same bits: then their canonical_json bytes are the
/// same (or both refused), without forming them. False does not mean they differ.
bool identical_json(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace proofline
