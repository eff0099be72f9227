#include "agents/common/mujoco_scaled_model.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/common/error.h"

namespace proofline::agents::mujoco_path {
namespace {

// The chain's child of `body` toward the frame: a body id, or −1 when it is the site.
int chain_child(const mjModel& m, const MujocoArm& live, int body) {
  int child = m.site_bodyid[live.site()];
  if (child == body) return -1;
  while (child > 0 && m.body_parentid[child] != body) child = m.body_parentid[child];
  return child;
}

void scale_link(mjModel& m, const MujocoArm& live, int link, double alpha,
                const ScaledArmOptions& options) {
  const int body = live.link_body(link);
  const int child = chain_child(m, live, body);
  mjtNum* offset = child < 0 ? m.site_pos + 3 * live.site() : m.body_pos + 3 * child;
  const Eigen::Vector3d segment(offset[0], offset[1], offset[2]);
  const double length = segment.norm();
  const Eigen::Vector3d u =
      length > 0.0 ? Eigen::Vector3d(segment / length) : Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d along = u * u.transpose();
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - along;
  const double mass = m.body_mass[body];
  const double r = options.link_radius;
  const double length_1 = std::max(length, options.min_segment_length);
  const double length_alpha = std::max(alpha * length, options.min_segment_length);
  const Eigen::Matrix3d radius_part = mass * r * r * (0.5 * along + 0.25 * across);
  const Eigen::Matrix3d length_part = mass * length_1 * length_1 / 12.0 * across;
  const double mass_factor = std::pow(alpha, options.law.mass_exponent);
  const double radius_factor = std::pow(alpha, 2 * options.law.radius_exponent);
  const double length_factor = (length_alpha * length_alpha) / (length_1 * length_1);

  // The body-frame inertia tensor from MuJoCo's principal form.
  const mjtNum* q = m.body_iquat + 4 * body;
  const Eigen::Matrix3d axes = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  const Eigen::Vector3d principal(m.body_inertia[3 * body], m.body_inertia[3 * body + 1],
                                  m.body_inertia[3 * body + 2]);
  const Eigen::Matrix3d inertia = axes * principal.asDiagonal() * axes.transpose();
  const Eigen::Matrix3d scaled = mass_factor * (inertia + (radius_factor - 1.0) * radius_part +
                                                (length_factor - 1.0) * length_part);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scaled);
  Eigen::Matrix3d vectors = solver.eigenvectors();
  if (vectors.determinant() < 0.0) vectors.col(2) *= -1.0;
  const Eigen::Quaterniond rotation(vectors);
  m.body_iquat[4 * body] = rotation.w();
  m.body_iquat[4 * body + 1] = rotation.x();
  m.body_iquat[4 * body + 2] = rotation.y();
  m.body_iquat[4 * body + 3] = rotation.z();
  for (int k = 0; k < 3; ++k) {
    m.body_inertia[3 * body + k] = solver.eigenvalues()[k];
    m.body_ipos[3 * body + k] *= alpha;
    offset[k] *= alpha;
  }
  m.body_mass[body] = mass * mass_factor;
}

}  // namespace

MjModelPtr scaled_model(const MujocoArm& live, double alpha, const ScaledArmOptions& options) {
  if (!(std::isfinite(alpha) && alpha > 0.0)) {
    throw std::invalid_argument("expected α > 0 and finite, got " + std::to_string(alpha));
  }
  MjModelPtr model(mj_copyModel(nullptr, &live.model()));
  mjModel& m = *model;
  const std::vector<bool> links =
      options.scaled_links.empty() ? default_scaled_links(live.joints()) : options.scaled_links;
  if (static_cast<int>(links.size()) != live.joints()) {
    throw std::invalid_argument("expected scaled links for " + std::to_string(live.joints()) +
                                " hinges, got " + std::to_string(links.size()));
  }
  for (int link = 0; link < live.joints(); ++link) {
    if (links[link]) scale_link(m, live, link, alpha, options);
  }
  if (options.base_mass) {
    const int base = live.base_body();
    for (int k = 0; k < 3; ++k)
      m.body_inertia[3 * base + k] *= *options.base_mass / m.body_mass[base];
    m.body_mass[base] = *options.base_mass;
  }
  MjDataPtr data(mj_makeData(&m));
  mj_setConst(&m, data.get());  // body_subtreemass and the other derived constants
  return model;
}

std::vector<bool> default_scaled_links(int joints) {
  std::vector<bool> links(joints, false);
  for (int link : {1, 2}) {
    if (link < joints) links[link] = true;
  }
  return links;
}

std::vector<bool> scaled_links_of(const Job& job, const MujocoArm& live) {
  if (!job.has("scaled_links")) return default_scaled_links(live.joints());
  std::vector<bool> links(live.joints(), false);
  const std::vector<std::string> names = job.string_list_param("scaled_links");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int body = mj_name2id(&live.model(), mjOBJ_BODY, names[i].c_str());
    int link = -1;
    for (int k = 0; k < live.joints(); ++k) {
      if (body >= 0 && live.link_body(k) == body) link = k;
    }
    if (link < 0) {
      fail_at(job.origin(), job.param_path("scaled_links").index(i),
              "expected the name of a body carrying one of the " + std::to_string(live.joints()) +
                  " hinges from the base to \"" + live.frame() + "\", found \"" + names[i] + "\"");
    }
    links[link] = true;
  }
  return links;
}

}  // namespace proofline::agents::mujoco_path
