#pragma once
// The independent computing path, step 3: every Jacobian from MuJoCo's own routines
// (mj_kinematics, mj_comPos, mj_jacSite, mj_jacSubtreeCom; mj_crb + mj_fullM for the
// mass-matrix cross-check), assembled into the quantities of docs/design.md §3 with Eigen.
// Nothing here uses src/ffsm.
//
// The base sits at the identity (the standoff is a camera pose in the base frame),
// so MuJoCo's world axes are the base axes; the formulas below keep R_tb anyway.
//   J      = J_nu_e: [R_teᵀ jacp; R_teᵀ jacr] of the site "cam", hinge columns (LOCAL);
//   Jv_bar = R_tbᵀ · jacSubtreeCom(base), hinge columns (the whole system's CoM);
//   J⊕     = J − [R_eb; 0₃]·Jv_bar, R_eb = R_teᵀ R_tb;
//   Γ      = [[R_tb, −R_tb[p_bc]×, R_tb Jv_bar]; [0, I₃, 0]; [0₆ₓ₃, G_ωb, J⊕]],
//            G_ωb = [[p_ec]× R_eb; R_eb], p_bc = R_tbᵀ(p_tc − p_tb), p_ec = R_teᵀ(p_tc − p_te).
// Singular values by Eigen::JacobiSVD (two-sided Jacobi: small σ keep their accuracy).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "agents/common/job.h"
#include "agents/common/mujoco_arm_description.h"

namespace proofline::agents::mujoco_path {

/// 6×n (J, J⊕, J*), 3×n (Jv_bar) and 12×(6+n) (Γ), n the chain's hinges.
using Matrix6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3x6 = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix12 = Eigen::Matrix<double, 12, Eigen::Dynamic>;

/// The camera pose in the base frame.
struct CameraPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct ArmQuantities {
  Matrix6 J;           ///< J_nu_e, camera frame
  Matrix3x6 Jv_bar;    ///< base frame
  Matrix6 J_plus;      ///< J⊕, camera frame
  Matrix12 gamma;      ///< Γ
  double det_J = 0.0;  ///< NaN unless n = 6 (J square)
  double sigma_min_J = 0.0;
  double sigma_min_J_plus = 0.0;
  double sigma_min_gamma = 0.0;
  double norm_J = 0.0;       ///< σ_max(J)
  double norm_Jv_bar = 0.0;  ///< σ_max(Jv_bar)
  double total_mass = 0.0;   ///< kg, the base's subtree
  CameraPose camera;
};

/// One compiled model with its workspace. Not copyable; one per thread.
class MujocoArm {
 public:
  /// Finds the free-joint base, the site `frame` and the n hinges (1 ≤ n ≤ 16) from
  /// the base to it. Throws InputError naming `source` when the model lacks them.
  MujocoArm(MjModelPtr model, std::string source, std::string frame = kCameraSite);

  /// The quantities at joint angles q (rad), base at the identity.
  ArmQuantities evaluate(const JointAngles& q);
  /// Only the camera pose and J (what IK needs).
  void camera_and_jacobian(const JointAngles& q, CameraPose& camera, Matrix6& J);
  /// Jv_bar from the mass matrix instead, R_tbᵀ·M[0:3, hinges]/m (mj_crb, mj_fullM):
  /// a second MuJoCo route to the same quantity, for a consistency note.
  Matrix3x6 com_jacobian_from_mass_matrix(const JointAngles& q);
  /// The free-floating generalized Jacobian J* (camera frame, LOCAL) at q, base at the
  /// identity, from mj_fullM and mj_jacSite (mujoco_free_floating.h).
  Matrix6 generalized_jacobian(const JointAngles& q);

  const mjModel& model() const { return *model_; }
  int base_body() const { return base_; }
  int site() const { return site_; }
  int free_qpos() const { return free_qpos_; }
  int free_dof() const { return free_dof_; }
  /// n, the hinges of the chain.
  int joints() const { return static_cast<int>(hinge_qpos_.size()); }
  const std::vector<int>& hinge_qpos() const { return hinge_qpos_; }
  const std::vector<int>& hinge_dof() const { return hinge_dof_; }
  /// The MJCF name of hinge i (0..n−1).
  std::string joint_name(int i) const;
  /// The body carrying hinge i (0..n−1), link i+1.
  int link_body(int i) const { return link_body_[i]; }
  const std::string& frame() const { return frame_; }
  const std::string& source() const { return source_; }

 private:
  void run_kinematics(const JointAngles& q);
  CameraPose camera_pose() const;
  Matrix6 camera_jacobian();

  MjModelPtr model_;
  MjDataPtr data_;
  std::string source_;
  std::string frame_;
  std::vector<int> link_body_;
  int base_ = -1;
  int site_ = -1;
  int free_qpos_ = -1;
  int free_dof_ = -1;
  std::vector<int> hinge_qpos_;
  std::vector<int> hinge_dof_;
  std::vector<int> hinge_joint_;
  std::vector<mjtNum> jacp_;
  std::vector<mjtNum> jacr_;
  std::vector<mjtNum> full_mass_;
};

/// The job's model compiled by MuJoCo, with the job's `frame` (default "cam").
MujocoArm live_arm(const Job& job);

/// σ_min and σ_max by Eigen::JacobiSVD.
double smallest_singular_value(const Eigen::MatrixXd& a);
double largest_singular_value(const Eigen::MatrixXd& a);

}  // namespace proofline::agents::mujoco_path
