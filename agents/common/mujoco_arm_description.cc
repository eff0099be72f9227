#include "agents/common/mujoco_arm_description.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include "src/common/angles.h"

namespace proofline::agents::mujoco_path {
namespace {

constexpr double kShapeTolerance = 1e-9;

// No description: the model is not in DH form, for the reason `why`.
std::nullopt_t not_dh_form(std::string* why_not, std::string why) {
  if (why_not != nullptr) *why_not = std::move(why);
  return std::nullopt;
}

std::string body_label(const mjModel& m, int body) {
  const char* name = mj_id2name(&m, mjOBJ_BODY, body);
  return name != nullptr ? "body \"" + std::string(name) + "\"" : "body #" + std::to_string(body);
}

// A placement (pos, quat) that must be (a, 0, d) with a rotation about x.
std::optional<DhRow> dh_row(const mjtNum* pos, const mjtNum* quat, const std::string& source,
                            const std::string& what, std::string* why_not) {
  const double norm =
      std::sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
  if (std::abs(pos[1]) > kShapeTolerance || std::abs(quat[2]) > kShapeTolerance * norm ||
      std::abs(quat[3]) > kShapeTolerance * norm) {
    return not_dh_form(
        why_not, source + ": " + what +
                     ": expected a DH placement (a, 0, d) with a rotation about x, found pos (" +
                     std::to_string(pos[0]) + ", " + std::to_string(pos[1]) + ", " +
                     std::to_string(pos[2]) + ")");
  }
  DhRow row;
  row.a = pos[0];
  row.d = pos[2];
  row.alpha = 2.0 * std::atan2(quat[1], quat[0]);
  if (row.alpha > kPi) row.alpha -= 2.0 * kPi;
  if (row.alpha <= -kPi) row.alpha += 2.0 * kPi;
  return row;
}

Inertial inertial_of(const mjModel& m, int body) {
  Inertial inertial;
  inertial.mass = m.body_mass[body];
  for (int k = 0; k < 3; ++k) {
    inertial.com[k] = m.body_ipos[3 * body + k];
    inertial.principal_inertia[k] = m.body_inertia[3 * body + k];
  }
  for (int k = 0; k < 4; ++k) inertial.principal_quat[k] = m.body_iquat[4 * body + k];
  return inertial;
}

}  // namespace

std::optional<ArmDescription> describe_arm(const mjModel& m, const std::string& source,
                                           std::string* why_not) {
  ArmDescription arm;
  arm.source = source;

  int base = -1;
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] != mjJNT_FREE) continue;
    if (base >= 0) return not_dh_form(why_not, source + ": expected one free joint, found several");
    base = m.jnt_bodyid[j];
  }
  if (base < 0)
    return not_dh_form(why_not, source + ": expected a free joint on the base, found none");
  if (m.body_parentid[base] != 0) {
    return not_dh_form(why_not, source + ": expected the free joint's " + body_label(m, base) +
                                    " to be a child of the world body");
  }
  const int site = mj_name2id(&m, mjOBJ_SITE, kCameraSite);
  if (site < 0) {
    return not_dh_form(why_not, source + ": expected a site named \"" + std::string(kCameraSite) +
                                    "\", found none");
  }

  // The chain, tip to base.
  std::vector<int> chain;
  for (int body = m.site_bodyid[site]; body != base; body = m.body_parentid[body]) {
    if (body == 0) {
      return not_dh_form(why_not,
                         source + ": expected the site \"cam\" to sit on a descendant of the base");
    }
    chain.push_back(body);
  }
  if (chain.size() != 6) {
    return not_dh_form(why_not,
                       source + ": expected 6 bodies from the base to the site \"cam\", found " +
                           std::to_string(chain.size()));
  }
  std::reverse(chain.begin(), chain.end());

  for (int i = 0; i < 6; ++i) {
    const int body = chain[i];
    if (m.body_jntnum[body] != 1) {
      return not_dh_form(why_not, source + ": " + body_label(m, body) +
                                      ": expected one hinge joint, found " +
                                      std::to_string(m.body_jntnum[body]) + " joints");
    }
    const int joint = m.body_jntadr[body];
    const mjtNum* axis = m.jnt_axis + 3 * joint;
    const mjtNum* anchor = m.jnt_pos + 3 * joint;
    if (m.jnt_type[joint] != mjJNT_HINGE || std::abs(axis[0]) > kShapeTolerance ||
        std::abs(axis[1]) > kShapeTolerance || std::abs(axis[2] - 1.0) > kShapeTolerance ||
        Eigen::Vector3d(anchor[0], anchor[1], anchor[2]).norm() > kShapeTolerance ||
        std::abs(m.qpos0[m.jnt_qposadr[joint]]) > kShapeTolerance) {
      return not_dh_form(why_not,
                         source + ": " + body_label(m, body) +
                             ": expected a hinge about +z through the body origin with ref 0");
    }
    arm.links[i] = inertial_of(m, body);
    if (i == 0) {
      for (int k = 0; k < 3; ++k) arm.mount_position[k] = m.body_pos[3 * body + k];
      for (int k = 0; k < 4; ++k) arm.mount_quat[k] = m.body_quat[4 * body + k];
    } else {
      const std::optional<DhRow> row = dh_row(m.body_pos + 3 * body, m.body_quat + 4 * body, source,
                                              body_label(m, body) + " in its parent", why_not);
      if (!row) return std::nullopt;
      arm.dh[i - 1] = *row;
    }
  }
  const std::optional<DhRow> site_row = dh_row(m.site_pos + 3 * site, m.site_quat + 4 * site,
                                               source, "site \"cam\" in its body", why_not);
  if (!site_row) return std::nullopt;
  arm.dh[5] = *site_row;
  arm.base = inertial_of(m, base);
  return arm;
}

}  // namespace proofline::agents::mujoco_path
