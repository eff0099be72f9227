#pragma once
// Reading JSON documents with diagnostics a person can act on, within bounds that
// keep a hostile document from costing more than its own rejection.
//
// Every document read here is refused, with one line naming the origin and the
// JSON path, when it nests deeper than JsonLimits::max_depth, repeats a key in an
// object (a reader would see one value and the program the other), or holds a
// number beyond the range of a double (1e999). Files are refused unless they are
// regular files no larger than the given bound; they are opened with O_NONBLOCK
// and checked with fstat before a byte is read, so a FIFO or /dev/zero is refused
// at once instead of blocking or growing without end.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace proofline {

struct JsonLimits {
  /// Arrays and objects nested inside one another, the outermost counting 1.
  std::size_t max_depth = 64;
};

/// The largest file read_json_file() reads by default: 1 MiB.
inline constexpr std::size_t kMaxJsonFileBytes = std::size_t{1} << 20;

/// Parses `text`; on a syntax error throws InputError
/// "ORIGIN:LINE:COLUMN: expected ..., found ..." (1-based line and column), and
/// "ORIGIN: $.json.path: ..." for a document beyond `limits`, a duplicate key or a
/// number out of range.
nlohmann::json parse_json_text(std::string_view text, const std::string& origin,
                               const JsonLimits& limits = {});

/// True only when parse_json_text(text, origin, limits) would return, without
/// throwing, a document identical_json (canonical_json.h) to `expected`: the same
/// values of the same JSON types, each key once, within `limits`. Decided in one
/// pass of the parser's events against `expected`, without building a document, so
/// comparing a file with a document known to match it costs no allocation per
/// value. False says nothing more (parse the text to know what it holds).
bool json_text_is(std::string_view text, const nlohmann::json& expected,
                  const JsonLimits& limits = {});

/// Reads and parses a file of at most `max_bytes`; a missing, unreadable, irregular
/// or larger file is an InputError naming it.
nlohmann::json read_json_file(const std::string& path, std::size_t max_bytes = kMaxJsonFileBytes,
                              const JsonLimits& limits = {});

/// Reads a whole regular file of at most `max_bytes` into a string; throws
/// InputError naming the file on failure.
std::string read_text_file(const std::string& path, std::size_t max_bytes = SIZE_MAX);

/// The name of a JSON value's type as a person says it: "a string", "an object", ...
std::string json_type_phrase(const nlohmann::json& value);

}  // namespace proofline
