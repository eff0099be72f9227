#include "src/rules/value.h"

#include <cstdio>

namespace proofline::rules {

const char* type_phrase(Type type) {
  switch (type) {
    case Type::kScalar:
      return "a scalar";
    case Type::kBoolean:
      return "a boolean";
    case Type::kSeries:
      return "a series";
    case Type::kAny:
      return "a value of unknown type";
  }
  return "?";
}

std::string format_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace proofline::rules
