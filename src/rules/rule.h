#pragma once
// Pre-registered decision rules (docs/design.md §5).
//
// A rule is text written in a claim file before any agent runs:
//   "let": {"gain": "last(y) / first(y)"}, "confirmed": "gain >= 2", "broken": "gain < 2"
// It is compiled once, at registration, against the claim's declared metrics: every
// name must be a `let` or a metric and every function must exist with the right
// arity, or compile() throws RuleError with the position. Evaluation is total: NaN,
// a missing metric or a type mismatch makes the result undefined with a reason,
// and a rule whose branches are undefined is INCONCLUSIVE, never CONFIRMED.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "src/common/error.h"

namespace proofline::rules {

/// A measured series: y over x, both the same length.
struct Series {
  std::string x_name;
  std::vector<double> x;
  std::vector<double> y;
};

enum class MetricKind { kScalar, kSeries };

/// What an agent reported: metric name -> number or series.
using MetricValue = std::variant<double, Series>;
using MetricSet = std::map<std::string, MetricValue>;
/// What the claim declares: metric name -> kind.
using MetricDeclarations = std::map<std::string, MetricKind>;

/// A syntax or static-check error at a 1-based column of one expression: bad input
/// (src/common/error.h), whose parts let the claim loader name the file and JSON
/// path. what() is "WHERE:COLUMN: expected ..., found ..." where WHERE names the
/// expression (e.g. "rule.confirmed" or "rule.let.gain").
class RuleError : public InputError {
 public:
  RuleError(const std::string& where, int column, const std::string& message)
      : InputError(where + ":" + std::to_string(column) + ": " + message),
        where_(where),
        column_(column),
        detail_(message) {}
  const std::string& where() const { return where_; }
  int column() const { return column_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string where_;
  int column_;
  std::string detail_;
};

/// The text of a rule exactly as registered. `let` definitions are evaluated in
/// the order given; a let may refer to metrics and to earlier lets.
struct RuleText {
  std::vector<std::pair<std::string, std::string>> let;
  std::string confirmed;
  std::string broken;
};

enum class Decision { kConfirmed, kBroken, kInconclusive };
/// "CONFIRMED", "BROKEN", "INCONCLUSIVE".
const char* to_string(Decision decision);

struct RuleVerdict {
  Decision decision = Decision::kInconclusive;
  /// Why: "confirmed holds", "broken holds", "neither branch holds",
  /// "both branches hold", "undefined: metric sigma_gamma is missing", ...
  std::string reason;
  /// The value of every scalar let that could be computed, for the report.
  std::map<std::string, double> lets;
};

/// The outcome of a boolean expression: a truth value, or undefined with a reason.
struct Truth {
  std::optional<bool> value;
  std::string reason;  // set when value is empty
};

class Expression;  // compiled expression (expression.h)

/// One comparison of a rule branch (`a >= b`, `x < 2`) with both sides evaluated,
/// for a report that says why a verdict came out as it did.
struct Comparison {
  std::string branch;  // "confirmed" | "broken"
  std::string left;    // source text of each side, e.g. "arm_gain", "1.2"
  std::string op;      // as written: "<", "<=", ">", ">=", "==", "!="
  std::string right;
  /// Side values; empty when undefined or not a scalar (the reason says why).
  std::optional<double> left_value;
  std::optional<double> right_value;
  /// Whether it holds; empty when a side is undefined.
  std::optional<bool> holds;
  /// How far it holds (positive) or fails (negative): left − right for > and >=,
  /// right − left for < and <=; empty for == and != and undefined sides.
  std::optional<double> margin;
  std::string reason;  // set when a side is undefined
};

/// A single compiled boolean expression, such as a skeptic's `refutes_if`.
/// It may refer to the rule's lets (pass the rule it belongs to) and metrics.
class Condition {
 public:
  Condition(const Condition&) = default;
  Condition& operator=(const Condition&) = default;
  /// `where` names the expression in errors, e.g. "skeptics[1].refutes_if".
  static Condition compile(const std::string& text, const std::string& where,
                           const MetricDeclarations& metrics,
                           const std::vector<std::string>& let_names = {});
  const std::string& text() const { return text_; }

 private:
  friend class Rule;
  Condition() = default;
  std::string text_;
  std::shared_ptr<const Expression> expression_;
};

/// A compiled rule. It is immutable: copies share the compiled expressions, and
/// evaluate() may be called from several threads at once.
class Rule {
 public:
  Rule(const Rule&) = default;
  Rule& operator=(const Rule&) = default;

  /// Parses and statically checks every part; throws RuleError on the first problem.
  static Rule compile(const RuleText& text, const MetricDeclarations& metrics);

  RuleVerdict evaluate(const MetricSet& metrics) const;
  /// Evaluates a condition compiled against this rule's lets.
  Truth evaluate(const Condition& condition, const MetricSet& metrics) const;

  /// Compiles a condition (e.g. a skeptic's `refutes_if`) against this rule's
  /// metrics and lets, with the lets' types known, so that a type error in it is
  /// caught at registration. Throws RuleError like Condition::compile.
  Condition compile_condition(const std::string& text, const std::string& where) const;

  /// The let names in definition order (for Condition::compile).
  std::vector<std::string> let_names() const;

  /// Every comparison of the confirmed branch, then of the broken branch, in
  /// source order, with both sides evaluated on `metrics` (lets computed first).
  std::vector<Comparison> comparisons(const MetricSet& metrics) const;

  /// The metric names the rule reads, directly or through its lets.
  std::vector<std::string> metrics_used() const;

  const RuleText& text() const { return text_; }

 private:
  Rule() = default;
  RuleText text_;
  MetricDeclarations metrics_;
  std::vector<std::pair<std::string, std::shared_ptr<const Expression>>> lets_;
  std::shared_ptr<const Expression> confirmed_;
  std::shared_ptr<const Expression> broken_;
};

/// Names of the built-in functions with their arity, for documentation and errors.
struct FunctionInfo {
  std::string name;
  int min_arity;
  int max_arity;
  std::string summary;
};
const std::vector<FunctionInfo>& builtin_functions();

}  // namespace proofline::rules
