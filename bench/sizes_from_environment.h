#pragma once
// Benchmark sizes a referee sets from the environment ("1,2000"): each item a whole
// decimal number in [1, largest]. A bad item ends the program with exit status 2 and
// one line naming the variable, the item and what was expected.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace proofline::bench {

/// The sizes $NAME lists, or nullopt when it is unset (an empty value lists none).
inline std::optional<std::vector<std::int64_t>> sizes_from_environment(const char* name,
                                                                       std::int64_t largest) {
  const char* value = std::getenv(name);
  if (value == nullptr) return std::nullopt;
  std::vector<std::int64_t> sizes;
  const std::string list = value;
  for (std::size_t start = 0; start < list.size();) {
    std::size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    const std::string item = list.substr(start, end - start);
    start = end + 1;
    char* rest = nullptr;
    const long long size = std::strtoll(item.c_str(), &rest, 10);
    if (item.empty() || *rest != '\0' || size < 1 || size > largest) {
      std::fprintf(stderr, "%s: expected sizes 1..%lld, found '%s'\n", name,
                   static_cast<long long>(largest), item.c_str());
      std::exit(2);
    }
    sizes.push_back(size);
  }
  return sizes;
}

}  // namespace proofline::bench
