#pragma once
// Reading JSON documents with diagnostics a person can act on.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace proofline {

/// Parses `text`; on a syntax error throws InputError
/// "ORIGIN:LINE:COLUMN: expected ..., found ..." (1-based line and column).
nlohmann::json parse_json_text(std::string_view text, const std::string& origin);

/// Reads and parses a file; a missing or unreadable file is an InputError naming it.
nlohmann::json read_json_file(const std::string& path);

/// Reads a whole file into a string; throws InputError naming the file on failure.
std::string read_text_file(const std::string& path);

/// The name of a JSON value's type as a person says it: "a string", "an object", ...
std::string json_type_phrase(const nlohmann::json& value);

}  // namespace proofline
