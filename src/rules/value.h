#pragma once
// The values a rule expression computes: scalar, boolean or series, or undefined
// with a reason. Evaluation never throws; anything that cannot be computed is an
// undefined Value that carries the first reason it became undefined.

#include <memory>
#include <string>

#include "src/rules/rule.h"

namespace proofline::rules {

/// Static type of an expression. kAny is a name whose type is only known at run
/// time (a let referred to by a Condition compiled with let names only).
enum class Type { kScalar, kBoolean, kSeries, kAny };

/// "a scalar", "a boolean", "a series", "a value of unknown type".
const char* type_phrase(Type type);

struct Value {
  /// Meaningful only when `defined`.
  Type type = Type::kScalar;
  bool defined = false;
  double scalar = 0.0;
  bool boolean = false;
  /// Never null for a defined series. A metric's series is referenced, not copied
  /// (aliasing pointer without ownership); computed series are owned.
  std::shared_ptr<const Series> series;
  /// Why the value is undefined, e.g. "metric sigma_gamma is missing".
  std::string reason;

  static Value of_scalar(double v) {
    Value value = defined_of(Type::kScalar);
    value.scalar = v;
    return value;
  }
  static Value of_boolean(bool b) {
    Value value = defined_of(Type::kBoolean);
    value.boolean = b;
    return value;
  }
  static Value of_series(std::shared_ptr<const Series> s) {
    Value value = defined_of(Type::kSeries);
    value.series = std::move(s);
    return value;
  }
  static Value undefined(std::string why) {
    Value value;
    value.reason = std::move(why);
    return value;
  }

 private:
  // A defined value of `type`, its payload still to be set.
  static Value defined_of(Type type) {
    Value value;
    value.type = type;
    value.defined = true;
    return value;
  }
};

/// The series' x name for reasons, "x" when the agent gave none.
inline const std::string& x_label(const Series& series) {
  static const std::string kX = "x";
  return series.x_name.empty() ? kX : series.x_name;
}

/// A number as it appears in reasons: shortest "%g"-style text ("1.5", "1e-06").
std::string format_number(double value);

}  // namespace proofline::rules
