#include "common/json_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/input_error.h"

namespace proofline {
namespace {

struct Position {
  std::size_t line = 1;
  std::size_t column = 1;
};

// nlohmann reports the byte count read when the error was detected; turn it into
// the line and column of the offending character.
Position position_of(std::string_view text, std::size_t byte) {
  Position position;
  const std::size_t end = byte == 0 ? 0 : std::min(byte - 1, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++position.line;
      position.column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++position.column;  // count code points, not UTF-8 continuation bytes
    }
  }
  return position;
}

std::string describe_found(std::string_view text, std::size_t byte) {
  if (byte == 0 || byte > text.size()) return "end of input";
  const unsigned char c = static_cast<unsigned char>(text[byte - 1]);
  if (c == '\n') return "end of line";
  if (c < 0x20 || c >= 0x7f) {
    char code[8];
    std::snprintf(code, sizeof code, "0x%02x", c);
    return std::string("byte ") + code;
  }
  return std::string("'") + static_cast<char>(c) + "'";
}

// "syntax error while parsing object - unexpected ... ; expected '}'" -> the useful part.
std::string expectation_from(const std::string& what) {
  // nlohmann says "...: syntax error while parsing object - unexpected '}'; expected
  // string literal": the part after "; expected " is what a person needs (the word
  // "unexpected" itself contains "expected ", so search for the separator first).
  const std::size_t separator = what.find("; expected ");
  if (separator != std::string::npos) return what.substr(separator + 2);
  const std::size_t expected = what.find(" expected ");
  if (expected != std::string::npos) return what.substr(expected + 1);
  const std::size_t dash = what.find(" - ");
  return dash == std::string::npos ? what : what.substr(dash + 3);
}

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& origin) {
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& error) {
    const Position at = position_of(text, error.byte);
    std::string expectation = expectation_from(error.what());
    std::ostringstream message;
    message << origin << ":" << at.line << ":" << at.column << ": " << expectation << ", found "
            << describe_found(text, error.byte);
    throw InputError(message.str());
  }
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return contents.str();
}

nlohmann::json read_json_file(const std::string& path) {
  return parse_json_text(read_text_file(path), path);
}

std::string json_type_phrase(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "an integer";
    case nlohmann::json::value_t::number_float:
      return "a number";
    default:
      return "a value";
  }
}

}  // namespace proofline
