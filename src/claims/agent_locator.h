#pragma once
// Finding the executable behind an agent named in a claim file.
//
// An agent is either a path (already made absolute against the claim file's
// directory in AgentSpec::path) or the name of a built agent. A built agent is
// looked up beside the running proofline binary first (the build puts every
// agent in the same bin/ directory), then in each directory of
// $PROOFLINE_AGENT_PATH (colon-separated), so a user can install their own.

#include <string>
#include <vector>

#include "src/claims/claim.h"

namespace proofline::claims {

/// The directories searched for built agents, in order: the directory of the
/// running program (/proc/self/exe), then $PROOFLINE_AGENT_PATH's entries.
std::vector<std::string> default_agent_directories();

/// Resolves `spec` to the absolute path of an executable regular file.
/// `claim_file` and `json_path` (e.g. "$.rebuilds[0].agent") name the spec in errors.
/// Throws InputError "CLAIM_FILE: JSON_PATH: expected ..., found ..." when the agent
/// is missing, not a regular file or not executable.
std::string locate_agent(const AgentSpec& spec, const std::string& claim_file,
                         const std::string& json_path,
                         const std::vector<std::string>& directories = default_agent_directories());

}  // namespace proofline::claims
