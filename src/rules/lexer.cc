#include "src/rules/lexer.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

#include "src/rules/rule.h"

namespace proofline::rules {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c); }

std::string describe_character(unsigned char c) {
  if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  char buffer[48];
  if (c >= 0x80) {
    std::snprintf(buffer, sizeof buffer, "non-ASCII character (byte 0x%02X)", c);
  } else {
    std::snprintf(buffer, sizeof buffer, "control character 0x%02X", c);
  }
  return buffer;
}

[[noreturn]] void fail(std::string_view text, const std::string& where, int offset,
                       const std::string& message) {
  throw RuleError(where, column_of(text, offset), message);
}

// Scans digits ['.' digits] [('e'|'E') ['+'|'-'] digits] or '.' digits [...]
// and returns the end offset; strtod then converts exactly that lexeme.
int scan_number(std::string_view text, const std::string& where, int start) {
  const int n = static_cast<int>(text.size());
  int i = start;
  bool digits = false;
  while (i < n && is_digit(text[i])) ++i, digits = true;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && is_digit(text[i])) ++i, digits = true;
  }
  if (!digits)
    fail(text, where, start,
         "expected a digit after '.', found " +
             (i < n ? describe_character(text[i]) : "end of input"));
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    if (i >= n || !is_digit(text[i])) {
      fail(text, where, i,
           "expected a digit in the exponent, found " +
               (i < n ? describe_character(text[i]) : std::string("end of input")));
    }
    while (i < n && is_digit(text[i])) ++i;
  }
  if (i < n && is_name_char(text[i])) {
    fail(text, where, i,
         "expected an operator after number '" + std::string(text.substr(start, i - start)) +
             "', found " + describe_character(text[i]));
  }
  return i;
}

}  // namespace

int column_of(std::string_view text, int offset) {
  int column = 1;
  for (int i = 0; i < offset && i < static_cast<int>(text.size()); ++i) {
    // UTF-8 continuation bytes (10xxxxxx) do not start a character.
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  }
  if (offset > static_cast<int>(text.size())) column += offset - static_cast<int>(text.size());
  return column;
}

std::string describe(const Token& token) {
  switch (token.kind) {
    case TokenKind::kEnd:
      return "end of input";
    case TokenKind::kName:
      return "name '" + std::string(token.text) + "'";
    case TokenKind::kNumber:
      return "number " + std::string(token.text);
    default:
      return "'" + std::string(token.text) + "'";
  }
}

std::vector<Token> tokenize(std::string_view text, const std::string& where) {
  std::vector<Token> tokens;
  tokens.reserve(text.size() / 2 + 2);
  const int n = static_cast<int>(text.size());
  int i = 0;
  while (true) {
    while (i < n && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r')) ++i;
    Token token;
    token.offset = i;
    if (i >= n) {
      tokens.push_back(token);
      return tokens;
    }
    const char c = text[i];
    auto two = [&](char second) { return i + 1 < n && text[i + 1] == second; };
    int length = 1;
    if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(text[i + 1]))) {
      const int end = scan_number(text, where, i);
      length = end - i;
      const char* begin = text.data() + i;
      const auto [end_of_number, error] = std::from_chars(begin, begin + length, token.number);
      if (error == std::errc::result_out_of_range && end_of_number == begin + length) {
        // from_chars leaves the value unset when out of range; strtod tells
        // overflow (refused) from underflow (harmless, rounds towards zero).
        const std::string lexeme(text.substr(i, length));
        token.number = std::strtod(lexeme.c_str(), nullptr);
        if (std::isinf(token.number)) {
          fail(text, where, i, "expected a number within the range of a double, found " + lexeme);
        }
      } else if (error != std::errc() || end_of_number != begin + length) {
        fail(text, where, i, "expected a number, found " + std::string(text.substr(i, length)));
      }
      token.kind = TokenKind::kNumber;
    } else if (is_name_start(c)) {
      while (i + length < n && is_name_char(text[i + length])) ++length;
      token.kind = TokenKind::kName;
    } else {
      switch (c) {
        case '+':
          token.kind = TokenKind::kPlus;
          break;
        case '-':
          token.kind = TokenKind::kMinus;
          break;
        case '*':
          token.kind = TokenKind::kStar;
          break;
        case '/':
          token.kind = TokenKind::kSlash;
          break;
        case '(':
          token.kind = TokenKind::kLeftParen;
          break;
        case ')':
          token.kind = TokenKind::kRightParen;
          break;
        case ',':
          token.kind = TokenKind::kComma;
          break;
        case '<':
          token.kind = two('=') ? TokenKind::kLessEqual : TokenKind::kLess;
          break;
        case '>':
          token.kind = two('=') ? TokenKind::kGreaterEqual : TokenKind::kGreater;
          break;
        case '!':
          token.kind = two('=') ? TokenKind::kNotEqual : TokenKind::kNot;
          break;
        case '=':
          if (!two('=')) fail(text, where, i, "expected '==', found '='");
          token.kind = TokenKind::kEqual;
          break;
        case '&':
          if (!two('&')) fail(text, where, i, "expected '&&', found '&'");
          token.kind = TokenKind::kAnd;
          break;
        case '|':
          if (!two('|')) fail(text, where, i, "expected '||', found '|'");
          token.kind = TokenKind::kOr;
          break;
        default:
          fail(text, where, i,
               "expected a number, a name, an operator or a parenthesis, found " +
                   describe_character(static_cast<unsigned char>(c)));
      }
      if (token.kind == TokenKind::kLessEqual || token.kind == TokenKind::kGreaterEqual ||
          token.kind == TokenKind::kNotEqual || token.kind == TokenKind::kEqual ||
          token.kind == TokenKind::kAnd || token.kind == TokenKind::kOr) {
        length = 2;
      }
    }
    token.text = text.substr(i, length);
    tokens.push_back(token);
    i += length;
  }
}

}  // namespace proofline::rules
