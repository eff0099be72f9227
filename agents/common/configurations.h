#pragma once
// Configurations for the outcome-neutral α = 1 checks.

#include <vector>

#include "agents/common/job.h"

namespace proofline::agents {

/// `reference` followed by `count` configurations uniform in (−π, π]⁶ drawn from
/// std::mt19937(seed), so a job's check is reproducible from its seed.
std::vector<JointAngles> check_configurations(const JointAngles& reference, unsigned seed,
                                              int count = 4);

}  // namespace proofline::agents
