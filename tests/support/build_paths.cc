#include "tests/support/build_paths.h"

namespace proofline::test_paths {

std::string source_dir() { return PROOFLINE_SOURCE_DIR; }

std::string bin_dir() { return PROOFLINE_BIN_DIR; }

}  // namespace proofline::test_paths
