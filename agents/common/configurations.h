#pragma once
// Configurations for the outcome-neutral α = 1 checks, and the joint a study treats
// as the elbow.

#include <string>
#include <vector>

#include "agents/common/job.h"

namespace proofline::agents {

/// `reference` followed by `count` configurations uniform in (−π, π]ⁿ (n =
/// reference.size()) drawn from std::mt19937(seed), so a job's check is reproducible
/// from its seed.
std::vector<JointAngles> check_configurations(const JointAngles& reference, unsigned seed,
                                              int count = 4);

/// The joint a study treats as the elbow, as an index 0..n−1 into the chain whose
/// hinges are `joint_names` (base to frame): params.elbow_joint names it (a joint name
/// such as "joint4", or a 1-based number); without it, joint 3 (index 2), the shipped
/// claims' θ3. Throws InputError naming $.params.elbow_joint otherwise.
int elbow_joint_index(const Job& job, const std::vector<std::string>& joint_names);

/// The angles of `q` as "%g" numbers between `separator`s ("0 -1.2 0.35"), one per
/// hinge, for labels and declarations.
std::string angles_text(const JointAngles& q, const std::string& separator);

/// Every posture of the job's params (`posture`, `standoff.q_ref`, `standoffs[i].q_ref`)
/// must have `joints` angles, one per hinge of the job's model: InputError naming the
/// JSON path otherwise. Called where the model is loaded (ffsm_path::load_job_model,
/// mujoco_path::live_arm), since the params are read before it.
void check_posture_lengths(const Job& job, int joints);

}  // namespace proofline::agents
