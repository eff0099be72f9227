#pragma once
// MuJoCo's own answers for the same model, converted to ffsm's conventions, and
// random configurations. The independent computation every ffsm test compares with.

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <random>
#include <string>
#include <vector>

#include "src/common/angles.h"
#include "src/ffsm/data.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/ffsm/model.h"
#include "src/ffsm/spatial.h"
#include "tests/support/build_paths.h"

namespace proofline::ffsm::testing {

/// A published arm of tests/arms (README there: source and licence).
inline std::string arm_path(const std::string& name) {
  return std::string(proofline::test_paths::source_dir()) + "/tests/arms/" + name;
}

inline std::string testdata(const std::string& name) {
  return std::string(proofline::test_paths::source_dir()) + "/tests/ffsm/testdata/" + name;
}
inline std::string default_model_path() {
  return std::string(proofline::test_paths::source_dir()) + "/models/free_flyer_ur3_x118.xml";
}

/// One model compiled by MuJoCo, with its ffsm conversion and an mjData.
class MujocoReference {
 public:
  MujocoReference(const std::string& path, const std::string& frame)
      : mj_model_(compile_mjcf_file(path)),
        mj_data_(mj_makeData(mj_model_.get())),
        model_(model_from_mujoco(*mj_model_, frame, path)) {
    site_ = mj_name2id(mj_model_.get(), mjOBJ_SITE, frame.c_str());
    for (int j = 0; j < mj_model_->njnt; ++j) {
      if (mj_model_->jnt_type[j] == mjJNT_FREE) {
        free_qpos_ = mj_model_->jnt_qposadr[j];
        base_body_ = mj_model_->jnt_bodyid[j];
      }
    }
    n_ = model_.joints();
    for (int i = 0; i < n_; ++i) {
      const int joint = mj_name2id(mj_model_.get(), mjOBJ_JOINT, model_.joint_names[i].c_str());
      hinge_qpos_[i] = mj_model_->jnt_qposadr[joint];
      hinge_dof_[i] = mj_model_->jnt_dofadr[joint];
      hinge_joint_[i] = joint;
    }
  }

  const Model& model() const { return model_; }
  const mjModel& mj_model() const { return *mj_model_; }
  mjData& mj_data() { return *mj_data_; }

  /// Sets qpos from (base pose, q) and runs mj_kinematics and mj_comPos.
  void set_state(const Pose& base, const JointVector& q) {
    mjData* d = mj_data_.get();
    mju_zero(d->qpos, mj_model_->nq);
    const Eigen::Quaterniond quat(base.rotation);
    for (int k = 0; k < 3; ++k) d->qpos[free_qpos_ + k] = base.translation[k];
    d->qpos[free_qpos_ + 3] = quat.w();
    d->qpos[free_qpos_ + 4] = quat.x();
    d->qpos[free_qpos_ + 5] = quat.y();
    d->qpos[free_qpos_ + 6] = quat.z();
    for (int i = 0; i < n_; ++i) d->qpos[hinge_qpos_[i]] = q[i];
    mj_kinematics(mj_model_.get(), d);
    mj_comPos(mj_model_.get(), d);
  }

  Pose site_pose() const {
    Pose pose;
    for (int r = 0; r < 3; ++r) {
      pose.translation[r] = mj_data_->site_xpos[3 * site_ + r];
      for (int c = 0; c < 3; ++c) pose.rotation(r, c) = mj_data_->site_xmat[9 * site_ + 3 * r + c];
    }
    return pose;
  }

  /// mj_jacSite, hinge columns: rows (v of the site, ω), world axes (LOCAL_WORLD_ALIGNED).
  ArmJacobian site_jacobian_world_aligned() const {
    std::vector<mjtNum> jacp(3 * mj_model_->nv), jacr(3 * mj_model_->nv);
    mj_jacSite(mj_model_.get(), mj_data_.get(), jacp.data(), jacr.data(), site_);
    ArmJacobian j(6, n_);
    for (int i = 0; i < n_; ++i) {
      for (int r = 0; r < 3; ++r) {
        j(r, i) = jacp[r * mj_model_->nv + hinge_dof_[i]];
        j(3 + r, i) = jacr[r * mj_model_->nv + hinge_dof_[i]];
      }
    }
    return j;
  }

  /// mj_jacSubtreeCom of the base (whole system), hinge columns, world axes.
  ComJacobian com_jacobian_world() const {
    std::vector<mjtNum> jacp(3 * mj_model_->nv);
    mj_jacSubtreeCom(mj_model_.get(), mj_data_.get(), jacp.data(), base_body_);
    ComJacobian j(3, n_);
    for (int i = 0; i < n_; ++i) {
      for (int r = 0; r < 3; ++r) j(r, i) = jacp[r * mj_model_->nv + hinge_dof_[i]];
    }
    return j;
  }

  Vector3 subtree_com() const {
    return Vector3(mj_data_->subtree_com[3 * base_body_], mj_data_->subtree_com[3 * base_body_ + 1],
                   mj_data_->subtree_com[3 * base_body_ + 2]);
  }

  /// mj_fullM after mj_crb, reordered to (free joint, hinges in chain order).
  MassMatrix mass_matrix_mujoco_order() {
    mj_crb(mj_model_.get(), mj_data_.get());
    const int nv = mj_model_->nv;
    std::vector<mjtNum> full(nv * nv);
    mj_fullM(mj_model_.get(), full.data(), mj_data_->qM);
    const std::vector<int> dof = dofs();
    MassMatrix m(6 + n_, 6 + n_);
    for (int r = 0; r < 6 + n_; ++r) {
      for (int c = 0; c < 6 + n_; ++c) m(r, c) = full[dof[r] * nv + dof[c]];
    }
    return m;
  }

  /// The free-floating generalized Jacobian J* = J_m − J_b H_b⁻¹ H_bm from MuJoCo's own
  /// matrices (mj_fullM, mj_jacSite, MuJoCo's qvel convention throughout; J* does not
  /// depend on the base's velocity coordinates), rotated into the frame (LOCAL).
  ArmJacobian generalized_jacobian_mujoco() {
    const MassMatrix h = mass_matrix_mujoco_order();
    const int nv = mj_model_->nv;
    std::vector<mjtNum> jacp(3 * nv), jacr(3 * nv);
    mj_jacSite(mj_model_.get(), mj_data_.get(), jacp.data(), jacr.data(), site_);
    const std::vector<int> dof = dofs();
    Eigen::MatrixXd j_full(6, 6 + n_);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 6 + n_; ++c) {
        j_full(r, c) = jacp[r * nv + dof[c]];
        j_full(3 + r, c) = jacr[r * nv + dof[c]];
      }
    }
    const Matrix6 h_b = h.topLeftCorner<6, 6>();
    const Eigen::MatrixXd h_bm = h.topRightCorner(6, n_);
    const ArmJacobian world =
        j_full.rightCols(n_) - j_full.leftCols<6>() * Eigen::LLT<Matrix6>(h_b).solve(h_bm);
    const Matrix3 r_et = site_pose().rotation.transpose();
    ArmJacobian local(6, n_);
    local.topRows<3>() = r_et * world.topRows<3>();
    local.bottomRows<3>() = r_et * world.bottomRows<3>();
    return local;
  }

  /// Hinge anchor and axis (world) after set_state.
  Vector3 hinge_anchor(int i) const {
    const int j = hinge_joint_[i];
    return Vector3(mj_data_->xanchor[3 * j], mj_data_->xanchor[3 * j + 1],
                   mj_data_->xanchor[3 * j + 2]);
  }
  Vector3 hinge_axis(int i) const {
    const int j = hinge_joint_[i];
    return Vector3(mj_data_->xaxis[3 * j], mj_data_->xaxis[3 * j + 1], mj_data_->xaxis[3 * j + 2]);
  }

 private:
  int free_joint() const { return mj_model_->body_jntadr[base_body_]; }
  // The free joint's six dofs, then the hinges in chain order.
  std::vector<int> dofs() const {
    std::vector<int> dof(6 + n_);
    for (int k = 0; k < 6; ++k) dof[k] = mj_model_->jnt_dofadr[free_joint()] + k;
    for (int i = 0; i < n_; ++i) dof[6 + i] = hinge_dof_[i];
    return dof;
  }

  MjModelPtr mj_model_;
  MjDataPtr mj_data_;
  Model model_;
  int site_ = -1;
  int free_qpos_ = 0;
  int base_body_ = -1;
  int n_ = 0;
  int hinge_qpos_[kMaxJoints] = {};
  int hinge_dof_[kMaxJoints] = {};
  int hinge_joint_[kMaxJoints] = {};
};

/// Random configurations from a fixed seed: q uniform in (−π, π), base position in
/// a 4 m cube, base rotation uniform (normalized Gaussian quaternion).
class RandomConfigurations {
 public:
  explicit RandomConfigurations(unsigned seed) : engine_(seed) {}
  /// n joint angles (default 6, the default model's).
  JointVector joints(int n = 6) {
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    JointVector q(n);
    for (int i = 0; i < n; ++i) q[i] = angle(engine_);
    return q;
  }
  Pose base_pose() {
    std::uniform_real_distribution<double> position(-2.0, 2.0);
    std::normal_distribution<double> gauss;
    Eigen::Quaterniond quat(gauss(engine_), gauss(engine_), gauss(engine_), gauss(engine_));
    Pose pose;
    pose.rotation = quat.normalized().toRotationMatrix();
    pose.translation = Vector3(position(engine_), position(engine_), position(engine_));
    return pose;
  }

 private:
  std::mt19937 engine_;
};

/// σ_min by Eigen::JacobiSVD (values only).
inline double smallest_singular_value(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
  return s(s.size() - 1);
}

/// Γ, J⊕ and J (LOCAL) from MuJoCo's site pose, Jacobians and subtree CoM alone, by
/// the formulas of docs/design.md §3. \pre ref.set_state(base, q) ran.
struct MujocoMatrices {
  Eigen::MatrixXd J, J_plus, gamma;
};

inline MujocoMatrices mujoco_matrices(MujocoReference& ref, const Pose& base) {
  const int n = ref.model().joints();
  const Pose site = ref.site_pose();
  const Matrix3 r_et = site.rotation.transpose();
  const ArmJacobian world = ref.site_jacobian_world_aligned();
  MujocoMatrices m;
  m.J.resize(6, n);
  m.J.topRows(3) = r_et * world.topRows<3>();
  m.J.bottomRows(3) = r_et * world.bottomRows<3>();
  const Matrix3& r_tb = base.rotation;
  const Eigen::MatrixXd jv_bar = r_tb.transpose() * ref.com_jacobian_world();
  const Matrix3 r_eb = r_et * r_tb;
  m.J_plus = m.J;
  m.J_plus.topRows(3) -= r_eb * jv_bar;
  const Vector3 p_tc = ref.subtree_com();
  const Vector3 p_bc = r_tb.transpose() * (p_tc - base.translation);
  const Vector3 p_ec = r_et * (p_tc - site.translation);
  m.gamma = Eigen::MatrixXd::Zero(12, 6 + n);
  m.gamma.block<3, 3>(0, 0) = r_tb;
  m.gamma.block<3, 3>(0, 3) = -r_tb * skew(p_bc);
  m.gamma.block(0, 6, 3, n) = r_tb * jv_bar;
  m.gamma.block<3, 3>(3, 3).setIdentity();
  m.gamma.block<3, 3>(6, 3) = skew(p_ec) * r_eb;
  m.gamma.block<3, 3>(9, 3) = r_eb;
  m.gamma.block(6, 6, 6, n) = m.J_plus;
  return m;
}

}  // namespace proofline::ffsm::testing
