#pragma once
// What J⊕ means, measured physically in MuJoCo: the camera twist when the joints move
// at q̇ while the base does not rotate (ω_b = 0) and translates so that the whole
// system's centre of mass stays still (docs/design.md §3: J⊕ is the map from q̇ to the camera
// twist at v_c = 0, ω_b = 0). Nothing here uses src/ffsm, and nothing here uses a
// Jacobian to set the state: the base velocity comes from MuJoCo's subtree velocity
// (mj_subtreeVel), the twist from mj_objectVelocity.

#include "agents/common/mujoco_arm.h"

namespace proofline::agents::mujoco_path {

struct ComHeldTwist {
  Matrix6 twists;          ///< column i: the camera twist (v, ω; LOCAL) for q̇ = e_i
  double com_speed = 0.0;  ///< largest |CoM velocity| left after the base correction
};

/// The six unit-rate camera twists at q (base at the identity, ω_b = 0, CoM held).
ComHeldTwist com_held_twists(const MujocoArm& arm, const JointAngles& q);

}  // namespace proofline::agents::mujoco_path
