#pragma once
// Tokens of the rule language. Positions are byte offsets into the expression
// text; errors convert them to 1-based character columns (UTF-8 aware).

#include <string>
#include <string_view>
#include <vector>

namespace proofline::rules {

enum class TokenKind {
  kNumber,
  kName,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kEqual,
  kNotEqual,
  kAnd,
  kOr,
  kNot,
  kLeftParen,
  kRightParen,
  kComma,
  kEnd,
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  /// The token's text, a view into the expression text (empty for kEnd).
  std::string_view text;
  /// Byte offset of the first character; the text length for kEnd.
  int offset = 0;
  /// The literal's value for kNumber (finite).
  double number = 0.0;
};

/// How a token is named in "found ..." messages: "end of input", "name 'gain'",
/// "number 2.5", "'&&'".
std::string describe(const Token& token);

/// Splits `text` into tokens ending with one kEnd. Throws RuleError(where, column,
/// "expected ..., found ...") on a character that starts no token, a lone '&', '|'
/// or '=', or a number that is malformed or out of the range of a double.
std::vector<Token> tokenize(std::string_view text, const std::string& where);

/// 1-based column of a byte offset: counts UTF-8 characters, not bytes.
int column_of(std::string_view text, int offset);

}  // namespace proofline::rules
