#pragma once
// The CoM-cancellation measurement of rebuild-mujoco (params: mass_law, standoff
// {"q_ref": [6]}, alpha, leg). The standoff is the camera pose, in the base frame,
// of the job's model at α = 1 with q_ref, computed by MuJoCo on the job's file.

#include "agents/common/job.h"
#include "agents/common/result.h"

namespace proofline::agents::mujoco_path {

Measurement measure_com_cancellation(const Job& job);

}  // namespace proofline::agents::mujoco_path
