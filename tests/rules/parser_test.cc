// Precedence and associativity checked against C++ evaluating the same text (the
// rule language follows C's precedence for the operators it has), and syntax
// errors checked for their exact message and 1-based column.

#include <gtest/gtest.h>

// The C++ twins of the rule texts deliberately rely on && binding tighter than ||.
#pragma GCC diagnostic ignored "-Wparentheses"

#include "src/rules/lexer.h"
#include "tests/rules/rules_test_util.h"

namespace proofline::rules {
namespace {

using testing::error_of;
using testing::evaluate_text;

double scalar_of(const std::string& text) {
  const Value value = evaluate_text(text);
  EXPECT_TRUE(value.defined) << text << ": " << value.reason;
  EXPECT_EQ(value.type, Type::kScalar) << text;
  return value.scalar;
}

bool boolean_of(const std::string& text) {
  const Value value = evaluate_text(text);
  EXPECT_TRUE(value.defined) << text << ": " << value.reason;
  EXPECT_EQ(value.type, Type::kBoolean) << text;
  return value.boolean;
}

// C++ evaluates the very same characters, so the expected value is independent.
#define EXPECT_SCALAR_AS_IN_CPP(expression) EXPECT_DOUBLE_EQ(scalar_of(#expression), (expression))
#define EXPECT_BOOLEAN_AS_IN_CPP(expression) EXPECT_EQ(boolean_of(#expression), (expression))

TEST(RuleParser, MultiplicationBindsTighterThanAddition) {
  EXPECT_SCALAR_AS_IN_CPP(2.0 + 3.0 * 4.0);
  EXPECT_SCALAR_AS_IN_CPP(2.0 * 3.0 + 4.0);
  EXPECT_SCALAR_AS_IN_CPP(1.0 - 6.0 / 4.0 * 2.0 + 0.5);
}

TEST(RuleParser, SubtractionAndDivisionAssociateToTheLeft) {
  EXPECT_SCALAR_AS_IN_CPP(10.0 - 4.0 - 3.0);
  EXPECT_SCALAR_AS_IN_CPP(64.0 / 4.0 / 2.0);
  EXPECT_SCALAR_AS_IN_CPP(64.0 / 4.0 * 2.0);
  EXPECT_SCALAR_AS_IN_CPP(1.0 - 2.0 + 3.0);
}

TEST(RuleParser, UnaryMinusBindsTighterThanMultiplication) {
  EXPECT_SCALAR_AS_IN_CPP(-2.0 * 3.0 + 1.0);
  EXPECT_SCALAR_AS_IN_CPP(4.0 - -2.0);
  EXPECT_SCALAR_AS_IN_CPP(-(1.0 + 2.0) * -3.0);
  EXPECT_SCALAR_AS_IN_CPP(- - -5.0);
}

TEST(RuleParser, ParenthesesOverridePrecedence) {
  EXPECT_SCALAR_AS_IN_CPP((2.0 + 3.0) * 4.0);
  EXPECT_SCALAR_AS_IN_CPP(10.0 - (4.0 - 3.0));
  EXPECT_SCALAR_AS_IN_CPP(64.0 / (4.0 / 2.0));
}

TEST(RuleParser, ComparisonsBindLooserThanArithmetic) {
  EXPECT_BOOLEAN_AS_IN_CPP(1.0 + 1.0 < 3.0);
  EXPECT_BOOLEAN_AS_IN_CPP(2.0 * 2.0 >= 4.0);
  EXPECT_BOOLEAN_AS_IN_CPP(3.0 - 1.0 == 2.0);
  EXPECT_BOOLEAN_AS_IN_CPP(3.0 != 1.0 + 2.0);
  EXPECT_BOOLEAN_AS_IN_CPP(0.5 > 1.0 / 4.0);
  EXPECT_BOOLEAN_AS_IN_CPP(1.0 <= 1.0 - 1e-9);
}

TEST(RuleParser, AndBindsTighterThanOr) {
  EXPECT_BOOLEAN_AS_IN_CPP(1.0 < 2.0 || 1.0 > 2.0 && 1.0 > 3.0);
  EXPECT_BOOLEAN_AS_IN_CPP(1.0 > 2.0 && 1.0 > 3.0 || 1.0 < 2.0);
  EXPECT_BOOLEAN_AS_IN_CPP((1.0 < 2.0 || 1.0 > 2.0) && 1.0 > 3.0);
}

TEST(RuleParser, NotBindsTighterThanAnd) {
  EXPECT_BOOLEAN_AS_IN_CPP(!(1.0 < 2.0) && 1.0 < 2.0);
  EXPECT_BOOLEAN_AS_IN_CPP(!(1.0 > 2.0) || 1.0 > 2.0);
  EXPECT_BOOLEAN_AS_IN_CPP(!!(1.0 < 2.0));
}

TEST(RuleParser, NumbersAcceptDecimalAndExponentForms) {
  EXPECT_DOUBLE_EQ(scalar_of("1e-4"), 1e-4);
  EXPECT_DOUBLE_EQ(scalar_of(".5"), 0.5);
  EXPECT_DOUBLE_EQ(scalar_of("2."), 2.0);
  EXPECT_DOUBLE_EQ(scalar_of("1.25E+2"), 125.0);
  EXPECT_DOUBLE_EQ(scalar_of("1e-400"), 0.0);  // underflow rounds to zero, as strtod does
}

TEST(RuleParser, NodesKeepTheirSourceText) {
  const Expression expression = parse("(a + b) * max(c)", "test");
  EXPECT_EQ(expression.source(expression.root()), "(a + b) * max(c)");
  EXPECT_EQ(expression.source(expression.root().children[0]), "(a + b)");
  EXPECT_EQ(expression.source(expression.root().children[1]), "max(c)");
}

TEST(RuleParserErrors, MissingOperandAfterAndPointsAtEndOfInput) {
  EXPECT_EQ(error_of("1 < 2 &&"),
            "rule.confirmed:9: expected an expression after '&&', found end of input");
}

TEST(RuleParserErrors, EmptyTextExpectsAnExpression) {
  EXPECT_EQ(error_of(""), "rule.confirmed:1: expected an expression, found end of input");
}

TEST(RuleParserErrors, TrailingTokenIsReportedWhereItStands) {
  EXPECT_EQ(error_of("1 < 2 3"),
            "rule.confirmed:7: expected an operator or end of input, found number 3");
}

TEST(RuleParserErrors, UnmatchedCloseParenthesisIsNamed) {
  EXPECT_EQ(error_of("1 < 2)"),
            "rule.confirmed:6: expected an operator or end of input (unmatched ')'), found ')'");
}

TEST(RuleParserErrors, UnclosedParenthesisNamesWhereItOpened) {
  EXPECT_EQ(error_of("(1 < 2"),
            "rule.confirmed:7: expected an operator or ')' to close '(' at column 1, found end "
            "of input");
}

TEST(RuleParserErrors, ComparisonsDoNotChain) {
  EXPECT_EQ(error_of("1 < 2 < 3"),
            "rule.confirmed:7: expected '&&' or '||' between comparisons (they do not chain), "
            "found '<'");
}

TEST(RuleParserErrors, LoneAmpersandAsksForTwo) {
  EXPECT_EQ(error_of("1 < 2 & 2 < 3"), "rule.confirmed:7: expected '&&', found '&'");
}

TEST(RuleParserErrors, SingleEqualsAsksForDoubleEquals) {
  EXPECT_EQ(error_of("1 = 1"), "rule.confirmed:3: expected '==', found '='");
}

TEST(RuleParserErrors, UnknownCharacterIsQuoted) {
  EXPECT_EQ(error_of("1 < 2 @"),
            "rule.confirmed:7: expected a number, a name, an operator or a parenthesis, found "
            "'@'");
}

TEST(RuleParserErrors, ColumnsCountCharactersNotBytes) {
  // "σ" is two bytes in UTF-8 but one column.
  EXPECT_EQ(error_of("σ"),
            "rule.confirmed:1: expected a number, a name, an operator or a parenthesis, found "
            "non-ASCII character (byte 0xCF)");
  EXPECT_EQ(column_of("σσ x", 5), 4);
}

TEST(RuleParserErrors, ExponentWithoutDigitsIsRejected) {
  EXPECT_EQ(error_of("1e+ < 2"), "rule.confirmed:4: expected a digit in the exponent, found ' '");
}

TEST(RuleParserErrors, NumberGluedToNameIsRejected) {
  EXPECT_EQ(error_of("2x"), "rule.confirmed:2: expected an operator after number '2', found 'x'");
}

TEST(RuleParserErrors, NumberBeyondDoubleRangeIsRejected) {
  EXPECT_EQ(error_of("1e999 > 1"),
            "rule.confirmed:1: expected a number within the range of a double, found 1e999");
}

TEST(RuleParserErrors, MissingArgumentAfterCommaPointsAtTheCloseParenthesis) {
  EXPECT_EQ(error_of("at(y, ) > 1"),
            "rule.confirmed:7: expected an expression after ',', found ')'");
}

TEST(RuleParserErrors, CallArgumentsNeedCommas) {
  EXPECT_EQ(error_of("at(y 2) > 1"),
            "rule.confirmed:6: expected ',' or ')' after argument 1 of 'at', found number 2");
}

TEST(RuleParserErrors, DeepNestingIsRefusedInsteadOfOverflowingTheStack) {
  const std::string deep = std::string(100000, '(') + "1" + std::string(100000, ')');
  EXPECT_NE(error_of(deep).find("nested at most 200 levels deep"), std::string::npos);
  std::string long_chain = "1";
  for (int i = 0; i < 5000; ++i) long_chain += " + 1";
  EXPECT_NE(error_of(long_chain).find("at most 200 levels deep"), std::string::npos);
  EXPECT_NE(error_of(std::string(100000, '-') + "1").find("at most 200 levels deep"),
            std::string::npos);
}

TEST(RuleParserErrors, ErrorCarriesWhereColumnAndDetailSeparately) {
  try {
    parse("gain >=", "rule.broken");
    FAIL() << "expected a RuleError";
  } catch (const RuleError& error) {
    EXPECT_EQ(error.where(), "rule.broken");
    EXPECT_EQ(error.column(), 8);
    EXPECT_EQ(error.detail(), "expected an expression after '>=', found end of input");
  }
}

}  // namespace
}  // namespace proofline::rules
