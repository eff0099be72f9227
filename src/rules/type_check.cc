#include "src/rules/type_check.h"

#include <string>

#include "src/common/nearest_word.h"
#include "src/rules/functions.h"

namespace proofline::rules {
namespace {

bool is_numeric(Type t) { return t == Type::kScalar || t == Type::kSeries || t == Type::kAny; }

bool fits(ParamType param, Type t) {
  switch (param) {
    case ParamType::kSeries:
      return t == Type::kSeries || t == Type::kAny;
    case ParamType::kScalar:
      return t == Type::kScalar || t == Type::kAny;
    case ParamType::kNumeric:
      return is_numeric(t);
  }
  return false;
}

std::string arguments_phrase(int n) {
  return std::to_string(n) + (n == 1 ? " argument" : " arguments");
}

class Checker {
 public:
  Checker(Expression& expression, const Scope& scope) : expression_(expression), scope_(scope) {}

  Type visit(Node& node) {
    switch (node.kind) {
      case NodeKind::kNumber:
        node.type = Type::kScalar;
        break;
      case NodeKind::kName:
        resolve(node);
        break;
      case NodeKind::kNegate: {
        const Type operand = visit(node.children[0]);
        if (!is_numeric(operand)) {
          fail(node.children[0].begin,
               std::string("expected a scalar or a series after '-', found ") +
                   type_phrase(operand));
        }
        node.type = operand;
        break;
      }
      case NodeKind::kNot: {
        const Type operand = visit(node.children[0]);
        if (operand != Type::kBoolean && operand != Type::kAny) {
          fail(node.children[0].begin,
               std::string("expected a boolean after '!', found ") + type_phrase(operand));
        }
        node.type = Type::kBoolean;
        break;
      }
      case NodeKind::kBinary:
        binary(node);
        break;
      case NodeKind::kCall:
        call(node);
        break;
    }
    return node.type;
  }

 private:
  [[noreturn]] void fail(int offset, const std::string& message) const {
    throw RuleError(expression_.where(), expression_.column(offset), message);
  }

  std::string known_names() const {
    std::string metrics;
    for (const auto& [name, kind] : *scope_.metrics)
      metrics += (metrics.empty() ? "" : ", ") + name;
    std::string lets;
    for (const auto& [name, type] : scope_.lets) lets += (lets.empty() ? "" : ", ") + name;
    return "(metrics: " + (metrics.empty() ? std::string("none") : metrics) +
           "; lets: " + (lets.empty() ? std::string("none") : lets) + ")";
  }

  void resolve(Node& node) {
    // A later let shadows nothing: let names are unique and distinct from metrics.
    for (const auto& [name, type] : scope_.lets) {
      if (name == node.name) {
        node.binding = NameBinding::kLet;
        node.type = type;
        return;
      }
    }
    auto metric = scope_.metrics->find(node.name);
    if (metric != scope_.metrics->end()) {
      node.binding = NameBinding::kMetric;
      node.metric_kind = metric->second;
      node.type = metric->second == MetricKind::kSeries ? Type::kSeries : Type::kScalar;
      return;
    }
    if (find_function(node.name) != nullptr) {
      fail(node.anchor,
           "unknown name '" + node.name + "' (a function: write " + node.name + "(...))");
    }
    std::vector<std::string> known;
    for (const auto& [name, kind] : *scope_.metrics) known.push_back(name);
    for (const auto& [name, type] : scope_.lets) known.push_back(name);
    fail(node.anchor,
         "unknown name '" + node.name + "'" + did_you_mean(node.name, known) + " " + known_names());
  }

  void binary(Node& node) {
    const Type left = visit(node.children[0]);
    const Type right = visit(node.children[1]);
    const std::string op = spelling(node.op);
    auto operand_error = [&](int side, const char* expected, Type found) {
      fail(node.children[side].begin, std::string("expected ") + expected + " on the " +
                                          (side == 0 ? "left" : "right") + " of '" + op +
                                          "', found " + type_phrase(found));
    };
    switch (node.op) {
      case BinaryOp::kAdd:
      case BinaryOp::kSubtract:
      case BinaryOp::kMultiply:
      case BinaryOp::kDivide:
        if (!is_numeric(left)) operand_error(0, "a scalar or a series", left);
        if (!is_numeric(right)) operand_error(1, "a scalar or a series", right);
        if (left == Type::kSeries || right == Type::kSeries) {
          node.type = Type::kSeries;
        } else if (left == Type::kScalar && right == Type::kScalar) {
          node.type = Type::kScalar;
        } else {
          node.type = Type::kAny;
        }
        return;
      case BinaryOp::kEqual:
      case BinaryOp::kNotEqual:
        // Scalars or booleans, the same on both sides.
        if (left == Type::kSeries) operand_error(0, "a scalar or a boolean", left);
        if (right == Type::kSeries) operand_error(1, "a scalar or a boolean", right);
        if (left != Type::kAny && right != Type::kAny && left != right) {
          operand_error(
              1, left == Type::kScalar ? "a scalar (as on its left)" : "a boolean (as on its left)",
              right);
        }
        node.type = Type::kBoolean;
        return;
      case BinaryOp::kLess:
      case BinaryOp::kLessEqual:
      case BinaryOp::kGreater:
      case BinaryOp::kGreaterEqual:
        if (left != Type::kScalar && left != Type::kAny) operand_error(0, "a scalar", left);
        if (right != Type::kScalar && right != Type::kAny) operand_error(1, "a scalar", right);
        node.type = Type::kBoolean;
        return;
      case BinaryOp::kAnd:
      case BinaryOp::kOr:
        if (left != Type::kBoolean && left != Type::kAny) operand_error(0, "a boolean", left);
        if (right != Type::kBoolean && right != Type::kAny) operand_error(1, "a boolean", right);
        node.type = Type::kBoolean;
        return;
    }
  }

  void call(Node& node) {
    const Function* function = find_function(node.name);
    if (function == nullptr) {
      if (scope_.metrics->count(node.name) != 0) {
        fail(node.anchor, "expected a function before '(', found metric '" + node.name + "'");
      }
      for (const auto& [name, type] : scope_.lets) {
        if (name == node.name) {
          fail(node.anchor, "expected a function before '(', found let '" + node.name + "'");
        }
      }
      std::string names;
      for (const Function& f : functions())
        names += (names.empty() ? "" : ", ") + std::string(f.name);
      fail(node.anchor, "unknown function '" + node.name + "' (functions: " + names + ")");
    }
    const int count = static_cast<int>(node.children.size());
    if (count < function->min_arity || count > function->max_arity) {
      std::string expected = function->min_arity == function->max_arity
                                 ? arguments_phrase(function->min_arity)
                                 : std::to_string(function->min_arity) + " or " +
                                       arguments_phrase(function->max_arity);
      fail(node.anchor,
           std::string(function->name) + " expects " + expected + ", got " + std::to_string(count));
    }
    for (int i = 0; i < count; ++i) {
      const Type t = visit(node.children[i]);
      if (!fits(function->params[i], t)) {
        fail(node.children[i].begin, std::string(function->name) + " expects " +
                                         param_phrase(function->params[i]) + " as argument " +
                                         std::to_string(i + 1) + ", found " + type_phrase(t));
      }
    }
    node.function = function;
    switch (function->result) {
      case ResultType::kScalar:
        node.type = Type::kScalar;
        break;
      case ResultType::kBoolean:
        node.type = Type::kBoolean;
        break;
      case ResultType::kSameAsFirstArgument:
        node.type = node.children[0].type;
        break;
    }
  }

  Expression& expression_;
  const Scope& scope_;
};

}  // namespace

Type check(Expression& expression, const Scope& scope) {
  Checker checker(expression, scope);
  return checker.visit(expression.mutable_root());
}

void require_boolean(const Expression& expression, Type type) {
  if (type == Type::kBoolean || type == Type::kAny) return;
  throw RuleError(expression.where(), 1,
                  std::string("expected a boolean expression, found ") + type_phrase(type));
}

}  // namespace proofline::rules
