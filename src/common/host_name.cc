#include "src/common/host_name.h"

#include <unistd.h>

namespace proofline {

const std::string& host_name() {
  static const std::string host = [] {
    char name[256] = {0};
    if (::gethostname(name, sizeof name - 1) != 0) return std::string("unknown");
    return std::string(name);
  }();
  return host;
}

}  // namespace proofline
