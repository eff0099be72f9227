#pragma once
// The computing_path an agent declares (agents/PROTOCOL.md §4), filled from the job
// where the job says it: the mass law(s) and standoff(s) the numbers were computed
// under, as the params name them, so that two rebuilds that differ only there show it.

#include <string>
#include <vector>

#include "agents/common/job.h"
#include "agents/common/result.h"

namespace proofline::agents {

/// "linear", "fixed, linear, cubic" (params.mass_law or params.mass_laws), or
/// `fallback` when the job names none.
std::string mass_law_description(const Job& job, const std::string& fallback);

/// "q_ref (0, -1.2, 0.35, -0.9, 1.3, 0)" for params.standoff, "N standoffs: q_ref (...);
/// ..." for params.standoffs (both when both are given), or `fallback`.
std::string standoff_description(const Job& job, const std::string& fallback);

/// A declaration with the job's mass law and standoff filled in.
ComputingPath computing_path_of(const Job& job, std::string engine, std::string sampling,
                                std::string aggregation, std::vector<std::string> sources,
                                const std::string& mass_law_fallback = "not used",
                                const std::string& standoff_fallback = "none");

}  // namespace proofline::agents
