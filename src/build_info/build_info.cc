#include "src/build_info/build_info.h"

namespace proofline {

// Defined in the project_commit.cc that the build generates (CMakeLists.txt).
extern const char kProjectCommit[];

const std::string& project_commit() {
  static const std::string commit = kProjectCommit;
  return commit;
}

}  // namespace proofline
