#pragma once
// Build and provenance facts of this build of Proofline.
//
// The commit is stamped by src/build_info/project_commit.cmake on every build (the
// generated source changes only when the commit does), so every program, and every
// verdict's provenance, names the code it came from.

#include <string>

namespace proofline {

/// The project commit this build was built from ("-dirty" appended when tracked files
/// had uncommitted changes), or "unknown" outside a git checkout.
const std::string& project_commit();

}  // namespace proofline
