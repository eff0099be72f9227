#include "agents/common/mujoco_com_held.h"

#include <algorithm>
#include <cmath>

#include "agents/common/mujoco_free_floating.h"

namespace proofline::agents::mujoco_path {
namespace {

void velocities(const mjModel& m, mjData& d) {
  mj_kinematics(&m, &d);
  mj_comPos(&m, &d);
  mj_comVel(&m, &d);
  mj_subtreeVel(&m, &d);
}

}  // namespace

ComHeldTwist com_held_twists(const MujocoArm& arm, const JointAngles& q) {
  const mjModel& m = arm.model();
  MjDataPtr data(mj_makeData(&m));
  mjData& d = *data;
  place_at_rest(arm, d, q);
  ComHeldTwist out;
  const int base = arm.base_body();
  const int fv = arm.free_dof();
  out.twists.setZero(6, arm.joints());
  for (int i = 0; i < arm.joints(); ++i) {
    mju_zero(d.qvel, m.nv);
    d.qvel[arm.hinge_dof()[i]] = 1.0;
    velocities(m, d);
    // Translating the non-rotating base by u moves every body by u: cancel the CoM's velocity.
    for (int k = 0; k < 3; ++k) d.qvel[fv + k] = -d.subtree_linvel[3 * base + k];
    velocities(m, d);
    out.com_speed =
        std::max(out.com_speed,
                 std::sqrt(mju_dot3(d.subtree_linvel + 3 * base, d.subtree_linvel + 3 * base)));
    mjtNum velocity[6];  // [ω; v], site frame
    mj_objectVelocity(&m, &d, mjOBJ_SITE, arm.site(), velocity, 1);
    out.twists.col(i) << velocity[3], velocity[4], velocity[5], velocity[0], velocity[1],
        velocity[2];
  }
  return out;
}

}  // namespace proofline::agents::mujoco_path
