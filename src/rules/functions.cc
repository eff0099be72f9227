#include "src/rules/functions.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace proofline::rules {
namespace {

std::string quoted(std::string_view text) { return std::string(text); }

std::string points_phrase(size_t n) { return n == 1 ? "1 point" : std::to_string(n) + " points"; }

// The reason a series is too short for a function that needs `needed` points,
// or an empty string when it is long enough.
std::string too_short(const Series& s, size_t needed, std::string_view text) {
  if (s.y.size() >= needed) return {};
  if (s.y.empty()) return "series " + quoted(text) + " is empty";
  return "series " + quoted(text) + " has " + points_phrase(s.y.size()) + ", needs at least " +
         std::to_string(needed);
}

// --- values at the ends

// The y (kAxis = &Series::y) or x of the first (kFirst) or last point.
template <std::vector<double> Series::*kAxis, bool kFirst>
Value end_point(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 1, t[0]); !why.empty()) return Value::undefined(why);
  const std::vector<double>& values = s.*kAxis;
  return Value::of_scalar(kFirst ? values.front() : values.back());
}

constexpr auto first = end_point<&Series::y, true>;
constexpr auto last = end_point<&Series::y, false>;
constexpr auto first_x = end_point<&Series::x, true>;
constexpr auto last_x = end_point<&Series::x, false>;

Value ratio(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 1, t[0]); !why.empty()) return Value::undefined(why);
  if (s.y.front() == 0.0) return Value::undefined("first value of " + quoted(t[0]) + " is 0");
  return Value::of_scalar(s.y.back() / s.y.front());
}

// --- extremes and averages

size_t index_of_max(const Series& s) {
  return static_cast<size_t>(std::max_element(s.y.begin(), s.y.end()) - s.y.begin());
}
size_t index_of_min(const Series& s) {
  return static_cast<size_t>(std::min_element(s.y.begin(), s.y.end()) - s.y.begin());
}

// y (kAxis = &Series::y) or x (&Series::x) at the largest (kLargest) or smallest y.
template <std::vector<double> Series::*kAxis, bool kLargest>
Value at_extreme(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 1, t[0]); !why.empty()) return Value::undefined(why);
  return Value::of_scalar((s.*kAxis)[kLargest ? index_of_max(s) : index_of_min(s)]);
}

constexpr auto max = at_extreme<&Series::y, true>;
constexpr auto min = at_extreme<&Series::y, false>;
constexpr auto argmax = at_extreme<&Series::x, true>;
constexpr auto argmin = at_extreme<&Series::x, false>;

double sum_of(const Series& s) {
  double sum = 0.0;
  for (double y : s.y) sum += y;
  return sum;
}

Value mean(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 1, t[0]); !why.empty()) return Value::undefined(why);
  return Value::of_scalar(sum_of(s) / static_cast<double>(s.y.size()));
}

Value spread(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 1, t[0]); !why.empty()) return Value::undefined(why);
  const double average = sum_of(s) / static_cast<double>(s.y.size());
  if (average == 0.0) return Value::undefined("mean of " + quoted(t[0]) + " is 0");
  return Value::of_scalar((s.y[index_of_max(s)] - s.y[index_of_min(s)]) / std::fabs(average));
}

Value count(const Value* a, int, const std::string_view*) {
  return Value::of_scalar(static_cast<double>(a[0].series->y.size()));
}

// Exact match or linear interpolation between the two neighbouring points; x
// outside [first_x, last_x] is undefined, never extrapolated. The series' x is
// strictly increasing (the evaluator refuses any other series).
Value at(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  const double x = a[1].scalar;
  if (auto why = too_short(s, 1, t[0]); !why.empty()) return Value::undefined(why);
  if (x < s.x.front() || x > s.x.back()) {
    return Value::undefined(x_label(s) + " = " + format_number(x) + " is outside the range [" +
                            format_number(s.x.front()) + ", " + format_number(s.x.back()) +
                            "] of " + quoted(t[0]) + " (at does not extrapolate)");
  }
  const size_t upper =
      static_cast<size_t>(std::lower_bound(s.x.begin(), s.x.end(), x) - s.x.begin());
  if (s.x[upper] == x) return Value::of_scalar(s.y[upper]);
  const size_t lower = upper - 1;  // x > x[0], so upper >= 1
  const double w = (x - s.x[lower]) / (s.x[upper] - s.x[lower]);
  return Value::of_scalar(s.y[lower] + w * (s.y[upper] - s.y[lower]));
}

Value absolute(const Value* a, int, const std::string_view*) {
  if (a[0].type == Type::kScalar) return Value::of_scalar(std::fabs(a[0].scalar));
  auto result = std::make_shared<Series>(*a[0].series);
  for (double& y : result->y) y = std::fabs(y);
  return Value::of_series(std::move(result));
}

// --- steps and shape

// The tolerance argument, or the reason it is unusable.
bool tolerance(const Value* a, int count, double* tol, std::string* why) {
  *tol = count > 1 ? a[1].scalar : 0.0;
  if (*tol < 0.0) {
    *why = "tolerance " + format_number(*tol) + " is negative";
    return false;
  }
  return true;
}

// Every step y[i+1] - y[i], times kDirection (+1: increasing, -1: decreasing), is
// above -tol.
template <int kDirection>
Value monotone(const Value* a, int count, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 2, t[0]); !why.empty()) return Value::undefined(why);
  double tol;
  std::string why;
  if (!tolerance(a, count, &tol, &why)) return Value::undefined(why);
  for (size_t i = 1; i < s.y.size(); ++i) {
    if (!(kDirection * (s.y[i] - s.y[i - 1]) > -tol)) return Value::of_boolean(false);
  }
  return Value::of_boolean(true);
}

constexpr auto increasing = monotone<+1>;
constexpr auto decreasing = monotone<-1>;

// The largest (kLargest) or smallest step y[i+1] - y[i].
template <bool kLargest>
Value extreme_step(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 2, t[0]); !why.empty()) return Value::undefined(why);
  double best = s.y[1] - s.y[0];
  for (size_t i = 2; i < s.y.size(); ++i) {
    const double step = s.y[i] - s.y[i - 1];
    best = kLargest ? std::max(best, step) : std::min(best, step);
  }
  return Value::of_scalar(best);
}

constexpr auto max_step = extreme_step<true>;
constexpr auto min_step = extreme_step<false>;

// True iff some interior point is strictly above (kAbove) or below both end points:
// a plateau that reaches an end is not an interior extreme.
template <bool kAbove>
Value interior_extreme(const Value* a, int, const std::string_view* t) {
  const Series& s = *a[0].series;
  if (auto why = too_short(s, 3, t[0]); !why.empty()) return Value::undefined(why);
  if (kAbove) {
    const double inner = *std::max_element(s.y.begin() + 1, s.y.end() - 1);
    return Value::of_boolean(inner > s.y.front() && inner > s.y.back());
  }
  const double inner = *std::min_element(s.y.begin() + 1, s.y.end() - 1);
  return Value::of_boolean(inner < s.y.front() && inner < s.y.back());
}

constexpr auto interior_max = interior_extreme<true>;
constexpr auto interior_min = interior_extreme<false>;

constexpr ParamType S = ParamType::kSeries;
constexpr ParamType X = ParamType::kScalar;
constexpr ParamType N = ParamType::kNumeric;

}  // namespace

const std::vector<Function>& functions() {
  static const std::vector<Function> table = {
      {"abs",
       1,
       1,
       {N, X},
       ResultType::kSameAsFirstArgument,
       absolute,
       "absolute value of a scalar, or of every y of a series"},
      {"argmax",
       1,
       1,
       {S, X},
       ResultType::kScalar,
       argmax,
       "x at the largest y (the first such x on ties)"},
      {"argmin",
       1,
       1,
       {S, X},
       ResultType::kScalar,
       argmin,
       "x at the smallest y (the first such x on ties)"},
      {"at",
       2,
       2,
       {S, X},
       ResultType::kScalar,
       at,
       "y at x: exact match or linear interpolation; undefined outside [first_x, last_x]"},
      {"count", 1, 1, {S, X}, ResultType::kScalar, count, "number of points (0 for empty)"},
      {"decreasing",
       1,
       2,
       {S, X},
       ResultType::kBoolean,
       decreasing,
       "every step y[i+1] - y[i] < tol (tol defaults to 0: strictly decreasing)"},
      {"first", 1, 1, {S, X}, ResultType::kScalar, first, "y of the first point"},
      {"first_x", 1, 1, {S, X}, ResultType::kScalar, first_x, "x of the first point"},
      {"increasing",
       1,
       2,
       {S, X},
       ResultType::kBoolean,
       increasing,
       "every step y[i+1] - y[i] > -tol (tol defaults to 0: strictly increasing)"},
      {"interior_max",
       1,
       1,
       {S, X},
       ResultType::kBoolean,
       interior_max,
       "some interior y is above both end values"},
      {"interior_min",
       1,
       1,
       {S, X},
       ResultType::kBoolean,
       interior_min,
       "some interior y is below both end values"},
      {"last", 1, 1, {S, X}, ResultType::kScalar, last, "y of the last point"},
      {"last_x", 1, 1, {S, X}, ResultType::kScalar, last_x, "x of the last point"},
      {"max", 1, 1, {S, X}, ResultType::kScalar, max, "largest y"},
      {"max_step",
       1,
       1,
       {S, X},
       ResultType::kScalar,
       max_step,
       "largest step y[i+1] - y[i] (needs 2 points)"},
      {"mean", 1, 1, {S, X}, ResultType::kScalar, mean, "arithmetic mean of y"},
      {"min", 1, 1, {S, X}, ResultType::kScalar, min, "smallest y"},
      {"min_step",
       1,
       1,
       {S, X},
       ResultType::kScalar,
       min_step,
       "smallest step y[i+1] - y[i] (needs 2 points)"},
      {"ratio", 1, 1, {S, X}, ResultType::kScalar, ratio, "last(s) / first(s)"},
      {"spread",
       1,
       1,
       {S, X},
       ResultType::kScalar,
       spread,
       "relative spread (max(s) - min(s)) / |mean(s)|"},
  };
  return table;
}

const Function* find_function(std::string_view name) {
  const auto& table = functions();
  auto it = std::lower_bound(table.begin(), table.end(), name,
                             [](const Function& f, std::string_view n) { return f.name < n; });
  if (it == table.end() || it->name != name) return nullptr;
  return &*it;
}

const char* param_phrase(ParamType type) {
  switch (type) {
    case ParamType::kSeries:
      return "a series";
    case ParamType::kScalar:
      return "a scalar";
    case ParamType::kNumeric:
      return "a scalar or a series";
  }
  return "?";
}

}  // namespace proofline::rules
