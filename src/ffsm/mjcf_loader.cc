#include "src/ffsm/mjcf_loader.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "src/common/error.h"
#include "src/mjcf/compile.h"
#include "src/models/default_model.h"

namespace proofline::ffsm {
namespace {

Pose mj_pose(const mjtNum* pos, const mjtNum* quat) {
  Pose pose;
  pose.rotation =
      Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
  pose.translation = Vector3(pos[0], pos[1], pos[2]);
  return pose;
}

Vector3 mj_vec(const mjtNum* v) { return Vector3(v[0], v[1], v[2]); }

// Adds `part` (expressed in the same frame) to `total`: mass, CoM and the
// rotational inertia about the combined CoM (parallel-axis theorem).
void merge_inertia(LinkInertia& total, const LinkInertia& part) {
  const double mass = total.mass + part.mass;
  if (mass <= 0.0) return;
  const Vector3 com = (total.mass * total.com + part.mass * part.com) / mass;
  auto shifted = [&com](const LinkInertia& body) {
    const Vector3 d = body.com - com;
    return Matrix3(body.inertia +
                   body.mass * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose()));
  };
  total.inertia = shifted(total) + shifted(part);
  total.com = com;
  total.mass = mass;
}

std::string body_name(const mjModel& m, int body) {
  const char* name = mj_id2name(&m, mjOBJ_BODY, body);
  return name != nullptr ? std::string(name) : "#" + std::to_string(body);
}

}  // namespace

MjModelPtr compile_mjcf_file(const std::string& path) { return mjcf::compile_mjcf_file(path); }

MjModelPtr compile_mjcf_text(const std::string& xml, const std::string& name) {
  return mjcf::compile_mjcf_text(xml, name);
}

MjModelPtr compile_default_mjcf() {
  return compile_mjcf_text(models::default_model_xml(), models::default_model_name());
}

Model model_from_mujoco(const mjModel& m, const std::string& frame, const std::string& source) {
  auto fail = [&source](const std::string& what) { throw InputError(source + ": " + what); };
  mjcf::check_geometry(m, source);

  // The base: the one body carrying the one free joint.
  int base = -1;
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] != mjJNT_FREE) continue;
    if (base >= 0) fail("expected exactly one free joint, found more");
    base = m.jnt_bodyid[j];
  }
  if (base < 0) fail("expected a free joint (the base body), found none");
  if (m.body_parentid[base] != 0) {
    fail("expected the free joint's body '" + body_name(m, base) + "' to be a child of the world");
  }
  if (m.body_jntnum[base] != 1) {
    fail("expected the base body '" + body_name(m, base) + "' to carry only its free joint");
  }

  const int site = mj_name2id(&m, mjOBJ_SITE, frame.c_str());
  if (site < 0) fail("expected a site named '" + frame + "' (the camera frame), found none");

  // link_of[b]: 0 for the base, k for the k-th hinge from the base, −1 for bodies
  // not attached to the base; link_from_body[b]: body b's frame in its link frame.
  std::vector<int> link_of(m.nbody, -1);
  std::vector<Pose> link_from_body(m.nbody);
  std::vector<int> link_parent(1, -1);  // parent link of each link
  std::vector<int> link_body(1, base);  // body carrying each link's hinge
  Model model;
  std::vector<Pose> placements(1);
  std::vector<Vector3> axes(1);
  std::vector<std::string> names(1);
  link_of[base] = 0;
  for (int b = base + 1; b < m.nbody; ++b) {  // MuJoCo orders bodies parent first
    const int parent = m.body_parentid[b];
    if (link_of[parent] < 0) continue;  // another tree of the world
    const Pose in_parent_link =
        link_from_body[parent] * mj_pose(m.body_pos + 3 * b, m.body_quat + 4 * b);
    if (m.body_jntnum[b] == 0) {
      link_of[b] = link_of[parent];
      link_from_body[b] = in_parent_link;
      continue;
    }
    const int joint = m.body_jntadr[b];
    if (m.body_jntnum[b] > 1 || m.jnt_type[joint] != mjJNT_HINGE) {
      fail("expected body '" + body_name(m, b) + "' to carry at most one hinge joint");
    }
    const Vector3 axis = mj_vec(m.jnt_axis + 3 * joint).normalized();
    const Vector3 anchor = mj_vec(m.jnt_pos + 3 * joint);
    const double ref = m.qpos0[m.jnt_qposadr[joint]];
    Pose joint_frame;  // joint frame in the body: anchor, rotated back by the reference angle
    joint_frame.translation = anchor;
    joint_frame.rotation = axis_angle_rotation(axis, -ref);
    const int link = static_cast<int>(link_parent.size());
    link_of[b] = link;
    link_parent.push_back(link_of[parent]);
    link_body.push_back(b);
    placements.push_back(in_parent_link * joint_frame);
    axes.push_back(axis);
    const char* name = mj_id2name(&m, mjOBJ_JOINT, joint);
    names.emplace_back(name != nullptr ? name : "#" + std::to_string(joint));
    // The body turns about the anchor by q − ref: body = link frame · Trans(−anchor).
    link_from_body[b].translation = -anchor;
  }

  // The chain: from the site's link back to the base.
  const int site_body = m.site_bodyid[site];
  if (link_of[site_body] < 0) fail("expected site '" + frame + "' on the base's tree");
  std::vector<int> chain;
  for (int l = link_of[site_body]; l > 0; l = link_parent[l]) chain.insert(chain.begin(), l);
  const int n = static_cast<int>(chain.size());
  if (n < 1 || n > kMaxJoints) {
    fail("expected 1 to " + std::to_string(kMaxJoints) + " hinge joints from base '" +
         body_name(m, base) + "' to site '" + frame + "', found " + std::to_string(n));
  }
  if (m.njnt != n + 1 || m.nv != 6 + n) {
    fail("expected only the free joint and the " + std::to_string(n) +
         " hinges of the chain from base '" + body_name(m, base) + "' to site '" + frame +
         "', found " + std::to_string(m.njnt) + " joints (nv " + std::to_string(m.nv) + ")");
  }
  // With exactly n hinges all on the chain, chain[i] == i + 1.

  model.name = m.names;  // MuJoCo stores the model name first in the names buffer
  model.source = source;
  model.base_name = body_name(m, base);
  model.frame_name = frame;
  model.joint_placement.assign(placements.begin() + 1, placements.end());
  model.joint_axis.assign(axes.begin() + 1, axes.end());
  model.joint_names.assign(names.begin() + 1, names.end());
  model.link.assign(n, LinkInertia{});
  for (int b = base; b < m.nbody; ++b) {
    if (link_of[b] < 0) continue;
    const Pose body = link_from_body[b];
    const Matrix3 principal = Eigen::Quaterniond(m.body_iquat[4 * b], m.body_iquat[4 * b + 1],
                                                 m.body_iquat[4 * b + 2], m.body_iquat[4 * b + 3])
                                  .normalized()
                                  .toRotationMatrix();
    const Matrix3 rotation = body.rotation * principal;
    LinkInertia part;
    part.mass = m.body_mass[b];
    part.com = body.act(mj_vec(m.body_ipos + 3 * b));
    part.inertia = rotation * mj_vec(m.body_inertia + 3 * b).asDiagonal() * rotation.transpose();
    merge_inertia(link_of[b] == 0 ? model.base : model.link[link_of[b] - 1], part);
  }
  if (!(model.base.mass > 0.0)) fail("expected the base '" + model.base_name + "' to have mass");
  model.frame_placement =
      link_from_body[site_body] * mj_pose(m.site_pos + 3 * site, m.site_quat + 4 * site);
  return model;
}

Model load_model(const std::string& path, const std::string& frame) {
  MjModelPtr compiled = compile_mjcf_file(path);
  return model_from_mujoco(*compiled, frame, path);
}

Model load_default_model(const std::string& frame) {
  MjModelPtr compiled = compile_default_mjcf();
  return model_from_mujoco(*compiled, frame, models::default_model_name());
}

}  // namespace proofline::ffsm
