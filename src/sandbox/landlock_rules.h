#pragma once
// Internal to src/sandbox: the Landlock ruleset of a Policy (sandbox.h).

#include <string>

#include "src/sandbox/sandbox.h"

namespace proofline::sandbox::internal {

/// Creates a Landlock ruleset for `policy` under ABI `abi` (>= 1): every file-system
/// access right the ABI knows is handled; the policy's paths are granted; TCP bind and
/// connect (ABI >= 4) are handled and granted nowhere; abstract unix sockets and
/// signals are scoped (ABI >= 6). Returns the ruleset's descriptor (O_CLOEXEC), or
/// -1 with `error` set. A readable path that no longer exists is skipped.
int create_ruleset(const Policy& policy, int abi, std::string* error);

/// The Landlock ABI version (0 when absent).
int landlock_abi();

}  // namespace proofline::sandbox::internal
