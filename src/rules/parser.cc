#include "src/rules/parser.h"

#include <algorithm>
#include <string>
#include <vector>

#include "src/rules/lexer.h"

namespace proofline::rules {
namespace {

bool is_comparison(TokenKind kind) {
  return kind == TokenKind::kLess || kind == TokenKind::kLessEqual || kind == TokenKind::kGreater ||
         kind == TokenKind::kGreaterEqual || kind == TokenKind::kEqual ||
         kind == TokenKind::kNotEqual;
}

BinaryOp binary_op(TokenKind kind) {
  switch (kind) {
    case TokenKind::kPlus:
      return BinaryOp::kAdd;
    case TokenKind::kMinus:
      return BinaryOp::kSubtract;
    case TokenKind::kStar:
      return BinaryOp::kMultiply;
    case TokenKind::kSlash:
      return BinaryOp::kDivide;
    case TokenKind::kLess:
      return BinaryOp::kLess;
    case TokenKind::kLessEqual:
      return BinaryOp::kLessEqual;
    case TokenKind::kGreater:
      return BinaryOp::kGreater;
    case TokenKind::kGreaterEqual:
      return BinaryOp::kGreaterEqual;
    case TokenKind::kEqual:
      return BinaryOp::kEqual;
    case TokenKind::kNotEqual:
      return BinaryOp::kNotEqual;
    case TokenKind::kAnd:
      return BinaryOp::kAnd;
    default:
      return BinaryOp::kOr;
  }
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& where)
      : text_(text), where_(where), tokens_(tokenize(text, where)) {}

  Node parse_all() {
    Node root = parse_or();
    if (peek().kind != TokenKind::kEnd) {
      const char* expected = peek().kind == TokenKind::kRightParen
                                 ? "expected an operator or end of input (unmatched ')'), found "
                                 : "expected an operator or end of input, found ";
      fail(peek(), expected + describe(peek()));
    }
    return root;
  }

 private:
  const Token& peek() const { return tokens_[position_]; }
  const Token& advance() { return tokens_[position_++]; }

  [[noreturn]] void fail(const Token& at, const std::string& message) const {
    throw RuleError(where_, column_of(text_, at.offset), message);
  }

  // Guards the recursion of the parser itself (parentheses and unary chains).
  struct DepthGuard {
    explicit DepthGuard(Parser& parser) : parser_(parser) {
      if (++parser_.nesting_ > kMaxDepth) {
        parser_.fail(parser_.peek(), "expected an expression nested at most " +
                                         std::to_string(kMaxDepth) +
                                         " levels deep, found a deeper one");
      }
    }
    ~DepthGuard() { --parser_.nesting_; }
    Parser& parser_;
  };

  Node make_binary(BinaryOp op, const Token& op_token, Node left, Node right) {
    Node node;
    node.kind = NodeKind::kBinary;
    node.op = op;
    node.anchor = op_token.offset;
    node.begin = left.begin;
    node.end = right.end;
    node.depth = 1 + std::max(left.depth, right.depth);
    check_depth(node, op_token);
    node.children.reserve(2);
    node.children.push_back(std::move(left));
    node.children.push_back(std::move(right));
    return node;
  }

  void check_depth(const Node& node, const Token& at) const {
    if (node.depth > kMaxDepth) {
      fail(at, "expected an expression tree at most " + std::to_string(kMaxDepth) +
                   " levels deep, found a deeper one");
    }
  }

  Node parse_or() {
    Node left = parse_and();
    while (peek().kind == TokenKind::kOr) {
      const Token& op = advance();
      Node right = parse_and();
      left = make_binary(BinaryOp::kOr, op, std::move(left), std::move(right));
    }
    return left;
  }

  Node parse_and() {
    Node left = parse_comparison();
    while (peek().kind == TokenKind::kAnd) {
      const Token& op = advance();
      Node right = parse_comparison();
      left = make_binary(BinaryOp::kAnd, op, std::move(left), std::move(right));
    }
    return left;
  }

  // Comparisons do not associate: "a < b < c" is an error, not (a < b) < c.
  Node parse_comparison() {
    Node left = parse_additive();
    if (!is_comparison(peek().kind)) return left;
    const Token& op = advance();
    Node right = parse_additive();
    if (is_comparison(peek().kind)) {
      fail(peek(), "expected '&&' or '||' between comparisons (they do not chain), found " +
                       describe(peek()));
    }
    return make_binary(binary_op(op.kind), op, std::move(left), std::move(right));
  }

  Node parse_additive() {
    Node left = parse_multiplicative();
    while (peek().kind == TokenKind::kPlus || peek().kind == TokenKind::kMinus) {
      const Token& op = advance();
      Node right = parse_multiplicative();
      left = make_binary(binary_op(op.kind), op, std::move(left), std::move(right));
    }
    return left;
  }

  Node parse_multiplicative() {
    Node left = parse_unary();
    while (peek().kind == TokenKind::kStar || peek().kind == TokenKind::kSlash) {
      const Token& op = advance();
      Node right = parse_unary();
      left = make_binary(binary_op(op.kind), op, std::move(left), std::move(right));
    }
    return left;
  }

  Node parse_unary() {
    if (peek().kind != TokenKind::kMinus && peek().kind != TokenKind::kNot) return parse_primary();
    DepthGuard guard(*this);
    const Token& op = advance();
    Node operand = parse_unary();
    Node node;
    node.kind = op.kind == TokenKind::kMinus ? NodeKind::kNegate : NodeKind::kNot;
    node.anchor = node.begin = op.offset;
    node.end = operand.end;
    node.depth = 1 + operand.depth;
    check_depth(node, op);
    node.children.push_back(std::move(operand));
    return node;
  }

  [[noreturn]] void expected_expression() const {
    std::string message = "expected an expression";
    if (position_ > 0) message += " after '" + std::string(tokens_[position_ - 1].text) + "'";
    fail(peek(), message + ", found " + describe(peek()));
  }

  Node parse_primary() {
    const Token& token = peek();
    switch (token.kind) {
      case TokenKind::kNumber: {
        advance();
        Node node;
        node.kind = NodeKind::kNumber;
        node.number = token.number;
        node.anchor = node.begin = token.offset;
        node.end = token.offset + static_cast<int>(token.text.size());
        return node;
      }
      case TokenKind::kName:
        advance();
        if (peek().kind == TokenKind::kLeftParen) return parse_call(token);
        {
          Node node;
          node.kind = NodeKind::kName;
          node.name = std::string(token.text);
          node.anchor = node.begin = token.offset;
          node.end = token.offset + static_cast<int>(token.text.size());
          return node;
        }
      case TokenKind::kLeftParen: {
        DepthGuard guard(*this);
        advance();
        Node inner = parse_or();
        if (peek().kind != TokenKind::kRightParen) {
          fail(peek(), "expected an operator or ')' to close '(' at column " +
                           std::to_string(column_of(text_, token.offset)) + ", found " +
                           describe(peek()));
        }
        const Token& close = advance();
        // The node's text includes its parentheses, so reasons quote it as written.
        inner.begin = token.offset;
        inner.end = close.offset + 1;
        return inner;
      }
      default:
        expected_expression();
    }
  }

  Node parse_call(const Token& name) {
    DepthGuard guard(*this);
    advance();  // '('
    Node node;
    node.kind = NodeKind::kCall;
    node.name = std::string(name.text);
    node.anchor = node.begin = name.offset;
    if (peek().kind != TokenKind::kRightParen) {
      while (true) {
        Node argument = parse_or();
        node.depth = std::max(node.depth, 1 + argument.depth);
        node.children.push_back(std::move(argument));
        if (peek().kind == TokenKind::kComma) {
          advance();
          continue;
        }
        if (peek().kind == TokenKind::kRightParen) break;
        fail(peek(), "expected ',' or ')' after argument " + std::to_string(node.children.size()) +
                         " of '" + node.name + "', found " + describe(peek()));
      }
    }
    const Token& close = advance();
    node.end = close.offset + 1;
    check_depth(node, name);
    return node;
  }

  const std::string& text_;
  const std::string& where_;
  std::vector<Token> tokens_;
  size_t position_ = 0;
  int nesting_ = 0;
};

}  // namespace

Expression parse(const std::string& text, const std::string& where) {
  Parser parser(text, where);
  Node root = parser.parse_all();
  return Expression(text, where, std::move(root));
}

}  // namespace proofline::rules
