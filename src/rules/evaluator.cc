#include "src/rules/evaluator.h"

#include <cmath>
#include <memory>
#include <string>

#include "src/rules/functions.h"

namespace proofline::rules {
namespace {

std::string not_finite_phrase(double v) { return std::isnan(v) ? "NaN" : "not finite"; }

class Evaluator {
 public:
  Evaluator(const Expression& expression, const Environment& environment)
      : expression_(expression), environment_(environment) {}

  Value visit(const Node& node) const {
    switch (node.kind) {
      case NodeKind::kNumber:
        return Value::of_scalar(node.number);
      case NodeKind::kName:
        return name(node);
      case NodeKind::kNegate:
        return negate(node);
      case NodeKind::kNot: {
        Value operand = visit(node.children[0]);
        if (!operand.defined) return operand;
        if (operand.type != Type::kBoolean)
          return type_error(node.children[0], "a boolean", operand);
        return Value::of_boolean(!operand.boolean);
      }
      case NodeKind::kBinary:
        if (node.op == BinaryOp::kAnd || node.op == BinaryOp::kOr) return logical(node);
        if (node.op <= BinaryOp::kDivide) return arithmetic(node);
        return comparison(node);
      case NodeKind::kCall:
        return call(node);
    }
    return Value::undefined("unknown expression");
  }

 private:
  std::string text(const Node& node) const { return std::string(expression_.source(node)); }

  Value failure(const Node& node, const std::string& detail) const {
    return Value::undefined(text(node) + ": " + detail);
  }

  Value type_error(const Node& node, const char* expected, const Value& found) const {
    return failure(node,
                   std::string("expected ") + expected + ", found " + type_phrase(found.type));
  }

  // A binary operand of the wrong type, phrased like the static check.
  Value operand_error(const Node& node, int side, const char* expected, const Value& found) const {
    return failure(node, std::string("expected ") + expected + " on the " +
                             (side == 0 ? "left" : "right") + " of '" + spelling(node.op) +
                             "', found " + type_phrase(found.type));
  }

  Value name(const Node& node) const {
    if (node.binding == NameBinding::kMetric) {
      return fetch_metric(*environment_.metrics, node.name, node.metric_kind);
    }
    if (environment_.lets != nullptr) {
      for (const auto& [let, value] : *environment_.lets) {
        if (let == node.name) return value;
      }
    }
    return Value::undefined("let '" + node.name + "' is not defined by this rule");
  }

  Value negate(const Node& node) const {
    Value operand = visit(node.children[0]);
    if (!operand.defined) return operand;
    if (operand.type == Type::kScalar) return Value::of_scalar(-operand.scalar);
    if (operand.type != Type::kSeries) {
      return type_error(node.children[0], "a scalar or a series", operand);
    }
    auto result = std::make_shared<Series>(*operand.series);
    for (double& y : result->y) y = -y;
    return Value::of_series(std::move(result));
  }

  // Three-valued: a determined answer wins over an undefined operand.
  Value logical(const Node& node) const {
    const bool is_and = node.op == BinaryOp::kAnd;
    const bool decisive = !is_and;  // false decides &&, true decides ||
    Value left = visit(node.children[0]);
    if (left.defined && left.type != Type::kBoolean) {
      left = operand_error(node, 0, "a boolean", left);
    }
    if (left.defined && left.boolean == decisive) return left;
    Value right = visit(node.children[1]);
    if (right.defined && right.type != Type::kBoolean) {
      right = operand_error(node, 1, "a boolean", right);
    }
    if (right.defined && right.boolean == decisive) return right;
    if (!left.defined) return left;
    return right;  // left is the neutral value, so the answer is right's
  }

  static double apply(BinaryOp op, double a, double b) {
    switch (op) {
      case BinaryOp::kAdd:
        return a + b;
      case BinaryOp::kSubtract:
        return a - b;
      case BinaryOp::kMultiply:
        return a * b;
      default:
        return a / b;
    }
  }

  Value arithmetic(const Node& node) const {
    Value left = visit(node.children[0]);
    if (!left.defined) return left;
    Value right = visit(node.children[1]);
    if (!right.defined) return right;
    if (left.type != Type::kScalar && left.type != Type::kSeries) {
      return operand_error(node, 0, "a scalar or a series", left);
    }
    if (right.type != Type::kScalar && right.type != Type::kSeries) {
      return operand_error(node, 1, "a scalar or a series", right);
    }
    const bool divide = node.op == BinaryOp::kDivide;
    if (left.type == Type::kScalar && right.type == Type::kScalar) {
      if (divide && right.scalar == 0.0) return failure(node, "division by zero");
      const double result = apply(node.op, left.scalar, right.scalar);
      if (!std::isfinite(result)) return failure(node, "result is not finite");
      return Value::of_scalar(result);
    }
    const Series& shape = left.type == Type::kSeries ? *left.series : *right.series;
    if (left.type == Type::kSeries && right.type == Type::kSeries) {
      const Series& a = *left.series;
      const Series& b = *right.series;
      const std::string names = text(node.children[0]) + " and " + text(node.children[1]);
      if (a.x_name != b.x_name) {
        return failure(node, "the x names of " + names + " differ ('" + a.x_name + "' and '" +
                                 b.x_name + "')");
      }
      if (a.x.size() != b.x.size()) {
        return failure(node, "the x values of " + names + " differ (" + std::to_string(a.x.size()) +
                                 " and " + std::to_string(b.x.size()) + " points)");
      }
      for (size_t i = 0; i < a.x.size(); ++i) {
        if (a.x[i] != b.x[i]) {
          return failure(node, "the x values of " + names + " differ at index " +
                                   std::to_string(i) + " (" + format_number(a.x[i]) + " and " +
                                   format_number(b.x[i]) + ")");
        }
      }
    }
    auto result = std::make_shared<Series>();
    result->x_name = shape.x_name;
    result->x = shape.x;
    result->y.resize(shape.y.size());
    for (size_t i = 0; i < shape.y.size(); ++i) {
      const double a = left.type == Type::kSeries ? left.series->y[i] : left.scalar;
      const double b = right.type == Type::kSeries ? right.series->y[i] : right.scalar;
      auto at_x = [&] { return " at " + x_label(shape) + " = " + format_number(shape.x[i]); };
      if (divide && b == 0.0) return failure(node, "division by zero" + at_x());
      result->y[i] = apply(node.op, a, b);
      if (!std::isfinite(result->y[i])) return failure(node, "result is not finite" + at_x());
    }
    return Value::of_series(std::move(result));
  }

  Value comparison(const Node& node) const {
    Value left = visit(node.children[0]);
    if (!left.defined) return left;
    Value right = visit(node.children[1]);
    if (!right.defined) return right;
    const bool equality = node.op == BinaryOp::kEqual || node.op == BinaryOp::kNotEqual;
    if (equality && left.type == Type::kBoolean && right.type == Type::kBoolean) {
      return Value::of_boolean((left.boolean == right.boolean) == (node.op == BinaryOp::kEqual));
    }
    if (left.type != Type::kScalar) return operand_error(node, 0, "a scalar", left);
    if (right.type != Type::kScalar) return operand_error(node, 1, "a scalar", right);
    const double a = left.scalar;
    const double b = right.scalar;
    switch (node.op) {
      case BinaryOp::kLess:
        return Value::of_boolean(a < b);
      case BinaryOp::kLessEqual:
        return Value::of_boolean(a <= b);
      case BinaryOp::kGreater:
        return Value::of_boolean(a > b);
      case BinaryOp::kGreaterEqual:
        return Value::of_boolean(a >= b);
      case BinaryOp::kEqual:
        return Value::of_boolean(a == b);
      default:
        return Value::of_boolean(a != b);
    }
  }

  static bool fits(ParamType param, Type t) {
    switch (param) {
      case ParamType::kSeries:
        return t == Type::kSeries;
      case ParamType::kScalar:
        return t == Type::kScalar;
      case ParamType::kNumeric:
        return t == Type::kScalar || t == Type::kSeries;
    }
    return false;
  }

  Value call(const Node& node) const {
    const Function* function = node.function;
    if (function == nullptr) return failure(node, "unknown function '" + node.name + "'");
    const int count = static_cast<int>(node.children.size());
    if (count < function->min_arity || count > function->max_arity) {
      return failure(node, "wrong number of arguments");
    }
    Value args[kMaxArity];
    std::string_view texts[kMaxArity];
    for (int i = 0; i < count; ++i) {
      args[i] = visit(node.children[i]);
      if (!args[i].defined) return std::move(args[i]);
      if (!fits(function->params[i], args[i].type)) {
        return type_error(node.children[i], param_phrase(function->params[i]), args[i]);
      }
      texts[i] = expression_.source(node.children[i]);
    }
    Value result = function->apply(args, count, texts);
    if (!result.defined) return failure(node, result.reason);
    if (result.type == Type::kScalar && !std::isfinite(result.scalar)) {
      return failure(node, "result is not finite");
    }
    return result;
  }

  const Expression& expression_;
  const Environment& environment_;
};

}  // namespace

Value fetch_metric(const MetricSet& metrics, const std::string& name, MetricKind kind) {
  auto it = metrics.find(name);
  if (it == metrics.end()) return Value::undefined("metric " + name + " is missing");
  if (kind == MetricKind::kScalar) {
    const double* scalar = std::get_if<double>(&it->second);
    if (scalar == nullptr) {
      return Value::undefined("metric " + name + " is a series, declared a scalar");
    }
    if (!std::isfinite(*scalar)) {
      return Value::undefined("metric " + name + " is " + not_finite_phrase(*scalar));
    }
    return Value::of_scalar(*scalar);
  }
  const Series* series = std::get_if<Series>(&it->second);
  if (series == nullptr)
    return Value::undefined("metric " + name + " is a scalar, declared a series");
  if (series->x.size() != series->y.size()) {
    return Value::undefined("metric " + name + " has " + std::to_string(series->x.size()) +
                            " x values and " + std::to_string(series->y.size()) + " y values");
  }
  for (size_t i = 0; i < series->x.size(); ++i) {
    if (!std::isfinite(series->x[i])) {
      return Value::undefined("metric " + name + " has x[" + std::to_string(i) + "] " +
                              not_finite_phrase(series->x[i]));
    }
    if (!std::isfinite(series->y[i])) {
      return Value::undefined("metric " + name + " has y[" + std::to_string(i) + "] " +
                              not_finite_phrase(series->y[i]));
    }
    if (i > 0 && !(series->x[i] > series->x[i - 1])) {
      return Value::undefined("metric " + name + " has an x that is not strictly increasing (x[" +
                              std::to_string(i) + "] = " + format_number(series->x[i]) + " after " +
                              format_number(series->x[i - 1]) + ")");
    }
  }
  // Referenced, not copied: the metric set outlives the evaluation.
  return Value::of_series(std::shared_ptr<const Series>(std::shared_ptr<const Series>(), series));
}

Value evaluate(const Expression& expression, const Environment& environment) {
  return Evaluator(expression, environment).visit(expression.root());
}

}  // namespace proofline::rules
