#pragma once
// The independent computing path's scaling for any model (not only DH form): the
// job's compiled mjModel copied and edited in place, then mj_setConst.
//
// For each scaled link (a body carrying one of the six chain hinges):
// - the position of its child on the chain toward the frame (the next chain body's
//   body_pos, or the frame site's site_pos for the last link) is multiplied by α,
//   the whole vector: that vector is the link's segment;
// - its inertial position (body_ipos) is multiplied by α;
// - its mass by α^k, and its inertia follows the mass law as in scaling.h's
//   contract: I(α) = α^k·[I + (α^{2p} − 1)·I_radius + (L(α)²/L(1)² − 1)·I_length], with
//   I_radius, I_length the radius and length parts of a solid cylinder of the link's
//   mass along the segment (radius r0, length max(segment, min_segment_length)),
//   written as MuJoCo's principal inertia and axes (Eigen's SelfAdjointEigenSolver).
// A base-mass override scales the base inertia with its mass. Written independently
// of src/ffsm from the contract above.

#include <string>

#include "agents/common/mujoco_arm.h"
#include "agents/common/mujoco_mjcf_writer.h"

namespace proofline::agents::mujoco_path {

/// The live arm's model lengthened by α under `options`.
/// \throws std::invalid_argument "expected α > 0 and finite, got …".
MjModelPtr scaled_model(const MujocoArm& live, double alpha, const ScaledArmOptions& options);

/// params.scaled_links (body names) as link flags; the default (links 2 and 3) when
/// absent. InputError naming the path for a name that is not a chain link's body.
/// Links 2 and 3 (indices 1, 2), the shipped claims' default, for a chain of `joints`.
std::vector<bool> default_scaled_links(int joints);

std::vector<bool> scaled_links_of(const Job& job, const MujocoArm& live);

}  // namespace proofline::agents::mujoco_path
