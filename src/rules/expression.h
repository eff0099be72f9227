#pragma once
// The syntax tree of one rule expression, with source positions kept so that
// errors give a column and undefined results quote the sub-expression.

#include <string>
#include <string_view>
#include <vector>

#include "src/rules/rule.h"
#include "src/rules/value.h"

namespace proofline::rules {

struct Function;  // functions.h

enum class NodeKind { kNumber, kName, kNegate, kNot, kBinary, kCall };

enum class BinaryOp {
  kAdd,
  kSubtract,
  kMultiply,
  kDivide,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kEqual,
  kNotEqual,
  kAnd,
  kOr,
};

/// The operator as written: "+", "<=", "&&", ...
const char* spelling(BinaryOp op);

/// Where a name points after the static check.
enum class NameBinding { kUnresolved, kMetric, kLet };

struct Node {
  NodeKind kind = NodeKind::kNumber;
  /// [begin, end): byte offsets of the node's text in Expression::text().
  int begin = 0;
  int end = 0;
  /// Byte offset of the token that names the node (the operator of a binary node,
  /// the function name of a call); errors point here.
  int anchor = 0;
  /// Height of the subtree (a leaf is 1); bounded by kMaxDepth.
  int depth = 1;

  double number = 0.0;           // kNumber
  std::string name;              // kName, kCall (function name)
  BinaryOp op = BinaryOp::kAdd;  // kBinary
  std::vector<Node> children;    // operands or arguments, in order

  // Filled in by the static check (check.h).
  Type type = Type::kAny;
  NameBinding binding = NameBinding::kUnresolved;
  MetricKind metric_kind = MetricKind::kScalar;  // declared kind, when kMetric
  const Function* function = nullptr;            // kCall
};

/// Deepest expression tree accepted, so that parsing, checking, evaluating and
/// destroying a hostile expression cannot exhaust the stack.
inline constexpr int kMaxDepth = 200;

/// A parsed (and, once check() ran, typed) expression and the text it came from.
class Expression {
 public:
  Expression(std::string text, std::string where, Node root)
      : text_(std::move(text)), where_(std::move(where)), root_(std::move(root)) {}

  const std::string& text() const { return text_; }
  /// Names the expression in errors, e.g. "rule.confirmed".
  const std::string& where() const { return where_; }
  const Node& root() const { return root_; }
  Node& mutable_root() { return root_; }
  /// The source text of a node, e.g. "first(y)".
  std::string_view source(const Node& node) const {
    return std::string_view(text_).substr(node.begin, node.end - node.begin);
  }
  /// 1-based character column of a byte offset in text().
  int column(int offset) const;

 private:
  std::string text_;
  std::string where_;
  Node root_;
};

}  // namespace proofline::rules
