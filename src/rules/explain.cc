#include "src/rules/explain.h"

#include <functional>

namespace proofline::rules {
namespace {

bool is_comparison(const Node& node) {
  return node.kind == NodeKind::kBinary && node.op >= BinaryOp::kLess &&
         node.op <= BinaryOp::kNotEqual;
}

void walk(const Node& node, const std::function<void(const Node&)>& visit) {
  visit(node);
  for (const Node& child : node.children) walk(child, visit);
}

// The value of a sub-expression, evaluated on its own.
Value value_of(const Expression& expression, const Node& node, const Environment& environment) {
  const Expression part(std::string(expression.text()), expression.where(), node);
  // Offsets of `node` point into the whole text, which `part` keeps.
  return evaluate(part, environment);
}

}  // namespace

void collect_comparisons(const Expression& expression, const std::string& branch,
                         const Environment& environment, std::vector<Comparison>* out) {
  walk(expression.root(), [&](const Node& node) {
    if (!is_comparison(node)) return;
    Comparison comparison;
    comparison.branch = branch;
    comparison.left = std::string(expression.source(node.children[0]));
    comparison.op = spelling(node.op);
    comparison.right = std::string(expression.source(node.children[1]));
    const Value left = value_of(expression, node.children[0], environment);
    const Value right = value_of(expression, node.children[1], environment);
    if (left.defined && left.type == Type::kScalar) comparison.left_value = left.scalar;
    if (right.defined && right.type == Type::kScalar) comparison.right_value = right.scalar;
    if (!left.defined) {
      comparison.reason = left.reason;
    } else if (!right.defined) {
      comparison.reason = right.reason;
    }
    const Value whole = value_of(expression, node, environment);
    if (whole.defined && whole.type == Type::kBoolean) comparison.holds = whole.boolean;
    if (comparison.left_value && comparison.right_value) {
      const double a = *comparison.left_value;
      const double b = *comparison.right_value;
      if (node.op == BinaryOp::kGreater || node.op == BinaryOp::kGreaterEqual) {
        comparison.margin = a - b;
      } else if (node.op == BinaryOp::kLess || node.op == BinaryOp::kLessEqual) {
        comparison.margin = b - a;
      }
    }
    out->push_back(std::move(comparison));
  });
}

void collect_metric_names(const Expression& expression, std::set<std::string>* out) {
  walk(expression.root(), [&](const Node& node) {
    if (node.kind == NodeKind::kName && node.binding == NameBinding::kMetric)
      out->insert(node.name);
  });
}

void collect_let_names(const Expression& expression, std::set<std::string>* out) {
  walk(expression.root(), [&](const Node& node) {
    if (node.kind == NodeKind::kName && node.binding == NameBinding::kLet) out->insert(node.name);
  });
}

}  // namespace proofline::rules
