#pragma once
// The name of the machine this process runs on.

#include <string>

namespace proofline {

/// gethostname(2), read once per process (a process does not change hosts);
/// "unknown" when it cannot be read.
const std::string& host_name();

}  // namespace proofline
