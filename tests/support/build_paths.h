#pragma once
// Where a test finds the shipped files and the built programs. The two paths are
// compiled into tests/support/build_paths.cc alone, so that no other test source
// carries an absolute path on its command line and ccache can serve it to a clone
// in another folder.
#include <string>

namespace proofline::test_paths {

/// The repository root (the source tree the build was configured from).
std::string source_dir();

/// The folder of the built programs and agents (CMAKE_RUNTIME_OUTPUT_DIRECTORY).
std::string bin_dir();

}  // namespace proofline::test_paths
