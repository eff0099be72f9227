#include "agents/common/mujoco_arm.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <limits>
#include <utility>

#include "agents/common/configurations.h"
#include "agents/common/mujoco_free_floating.h"
#include "src/common/error.h"

namespace proofline::agents::mujoco_path {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d rotation_from(const mjtNum* xmat) {
  Eigen::Matrix3d r;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) r(row, col) = xmat[3 * row + col];
  }
  return r;
}

Eigen::Vector3d vector_from(const mjtNum* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

double smallest_singular_value(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
  return s[s.size() - 1];
}

double largest_singular_value(const Eigen::MatrixXd& a) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues()[0];
}

MujocoArm live_arm(const Job& job) {
  MujocoArm arm(compile_mjcf_file(job.model_path()), job.model_path(),
                job.string_param("frame", kCameraSite));
  check_posture_lengths(job, arm.joints());
  return arm;
}

MujocoArm::MujocoArm(MjModelPtr model, std::string source, std::string frame)
    : model_(std::move(model)), source_(std::move(source)), frame_(std::move(frame)) {
  const mjModel& m = *model_;
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] == mjJNT_FREE) {
      base_ = m.jnt_bodyid[j];
      free_qpos_ = m.jnt_qposadr[j];
      free_dof_ = m.jnt_dofadr[j];
      break;
    }
  }
  if (base_ < 0) throw InputError(source_ + ": expected a free joint on the base, found none");
  site_ = mj_name2id(&m, mjOBJ_SITE, frame_.c_str());
  if (site_ < 0) {
    throw InputError(source_ + ": expected a site named \"" + frame_ + "\", found none");
  }
  std::vector<int> hinges;
  for (int body = m.site_bodyid[site_]; body != base_ && body > 0; body = m.body_parentid[body]) {
    for (int k = m.body_jntnum[body] - 1; k >= 0; --k) {
      const int joint = m.body_jntadr[body] + k;
      if (m.jnt_type[joint] != mjJNT_HINGE) {
        throw InputError(source_ + ": expected only hinge joints between the base and \"" + frame_ +
                         "\"");
      }
      hinges.push_back(joint);
    }
  }
  if (hinges.empty() || hinges.size() > 16) {
    throw InputError(source_ + ": expected 1 to 16 hinges from the base to \"" + frame_ +
                     "\", found " + std::to_string(hinges.size()));
  }
  const int n = static_cast<int>(hinges.size());
  for (int i = 0; i < n; ++i) {
    const int joint = hinges[n - 1 - i];
    hinge_qpos_.push_back(m.jnt_qposadr[joint]);
    hinge_dof_.push_back(m.jnt_dofadr[joint]);
    hinge_joint_.push_back(joint);
    link_body_.push_back(m.jnt_bodyid[joint]);
  }
  data_.reset(mj_makeData(&m));
  jacp_.assign(3 * m.nv, 0.0);
  jacr_.assign(3 * m.nv, 0.0);
  full_mass_.assign(m.nv * m.nv, 0.0);
}

std::string MujocoArm::joint_name(int i) const {
  const char* name = mj_id2name(model_.get(), mjOBJ_JOINT, hinge_joint_[i]);
  return name != nullptr ? std::string(name) : "#" + std::to_string(hinge_joint_[i]);
}

void MujocoArm::run_kinematics(const JointAngles& q) {
  const mjModel& m = *model_;
  mjData& d = *data_;
  if (static_cast<int>(q.size()) != joints()) {
    throw InputError(source_ + ": expected " + std::to_string(joints()) +
                     " joint angles (one per hinge), found " + std::to_string(q.size()));
  }
  for (int k = 0; k < m.nq; ++k) d.qpos[k] = m.qpos0[k];
  for (int k = 0; k < 3; ++k) d.qpos[free_qpos_ + k] = 0.0;
  d.qpos[free_qpos_ + 3] = 1.0;
  for (int k = 4; k < 7; ++k) d.qpos[free_qpos_ + k] = 0.0;
  for (int i = 0; i < joints(); ++i) d.qpos[hinge_qpos_[i]] = q[i];
  mj_kinematics(&m, &d);
  mj_comPos(&m, &d);
}

CameraPose MujocoArm::camera_pose() const {
  const mjData& d = *data_;
  const Eigen::Matrix3d R_tb = rotation_from(d.xmat + 9 * base_);
  const Eigen::Vector3d p_tb = vector_from(d.xpos + 3 * base_);
  CameraPose pose;
  pose.rotation = R_tb.transpose() * rotation_from(d.site_xmat + 9 * site_);
  pose.position = R_tb.transpose() * (vector_from(d.site_xpos + 3 * site_) - p_tb);
  return pose;
}

Matrix6 MujocoArm::camera_jacobian() {
  const mjModel& m = *model_;
  mjData& d = *data_;
  mj_jacSite(&m, &d, jacp_.data(), jacr_.data(), site_);
  const Eigen::Matrix3d R_te = rotation_from(d.site_xmat + 9 * site_);
  const int n = joints();
  Matrix6 world(6, n);
  for (int i = 0; i < n; ++i) {
    for (int row = 0; row < 3; ++row) {
      world(row, i) = jacp_[row * m.nv + hinge_dof_[i]];
      world(row + 3, i) = jacr_[row * m.nv + hinge_dof_[i]];
    }
  }
  Matrix6 local(6, n);
  local.topRows<3>() = R_te.transpose() * world.topRows<3>();
  local.bottomRows<3>() = R_te.transpose() * world.bottomRows<3>();
  return local;
}

void MujocoArm::camera_and_jacobian(const JointAngles& q, CameraPose& camera, Matrix6& J) {
  run_kinematics(q);
  camera = camera_pose();
  J = camera_jacobian();
}

ArmQuantities MujocoArm::evaluate(const JointAngles& q) {
  const mjModel& m = *model_;
  mjData& d = *data_;
  run_kinematics(q);
  ArmQuantities out;
  out.camera = camera_pose();
  out.J = camera_jacobian();

  mj_jacSubtreeCom(&m, &d, jacp_.data(), base_);
  const Eigen::Matrix3d R_tb = rotation_from(d.xmat + 9 * base_);
  const int n = joints();
  Matrix3x6 com_world(3, n);
  for (int i = 0; i < n; ++i) {
    for (int row = 0; row < 3; ++row) com_world(row, i) = jacp_[row * m.nv + hinge_dof_[i]];
  }
  out.Jv_bar = R_tb.transpose() * com_world;
  out.total_mass = m.body_subtreemass[base_];

  const Eigen::Matrix3d R_te = rotation_from(d.site_xmat + 9 * site_);
  const Eigen::Matrix3d R_eb = R_te.transpose() * R_tb;
  const Eigen::Vector3d p_tb = vector_from(d.xpos + 3 * base_);
  const Eigen::Vector3d p_te = vector_from(d.site_xpos + 3 * site_);
  const Eigen::Vector3d p_tc = vector_from(d.subtree_com + 3 * base_);
  const Eigen::Vector3d p_bc = R_tb.transpose() * (p_tc - p_tb);
  const Eigen::Vector3d p_ec = R_te.transpose() * (p_tc - p_te);

  out.J_plus = out.J;
  out.J_plus.topRows<3>() -= R_eb * out.Jv_bar;

  Eigen::Matrix<double, 6, 3> G;
  G.topRows<3>() = skew(p_ec) * R_eb;
  G.bottomRows<3>() = R_eb;
  out.gamma.setZero(12, 6 + n);
  out.gamma.block<3, 3>(0, 0) = R_tb;
  out.gamma.block<3, 3>(0, 3) = -R_tb * skew(p_bc);
  out.gamma.block(0, 6, 3, n) = R_tb * out.Jv_bar;
  out.gamma.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity();
  out.gamma.block<6, 3>(6, 3) = G;
  out.gamma.block(6, 6, 6, n) = out.J_plus;

  out.det_J = n == 6 ? Eigen::Matrix<double, 6, 6>(out.J).determinant()
                     : std::numeric_limits<double>::quiet_NaN();
  out.sigma_min_J = smallest_singular_value(out.J);
  out.norm_J = largest_singular_value(out.J);
  out.sigma_min_J_plus = smallest_singular_value(out.J_plus);
  out.sigma_min_gamma = smallest_singular_value(out.gamma);
  out.norm_Jv_bar = largest_singular_value(out.Jv_bar);
  return out;
}

Matrix3x6 MujocoArm::com_jacobian_from_mass_matrix(const JointAngles& q) {
  const mjModel& m = *model_;
  mjData& d = *data_;
  run_kinematics(q);
  mj_crb(&m, &d);
  mj_fullM(&m, full_mass_.data(), d.qM);
  const Eigen::Matrix3d R_tb = rotation_from(d.xmat + 9 * base_);
  Matrix3x6 coupling(3, joints());
  for (int i = 0; i < joints(); ++i) {
    for (int row = 0; row < 3; ++row) {
      coupling(row, i) = full_mass_[(free_dof_ + row) * m.nv + hinge_dof_[i]];
    }
  }
  return R_tb.transpose() * coupling / m.body_subtreemass[base_];
}

Matrix6 MujocoArm::generalized_jacobian(const JointAngles& q) {
  run_kinematics(q);
  return generalized_jacobian_of_state(*this, *data_);
}

}  // namespace proofline::agents::mujoco_path
