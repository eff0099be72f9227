#include "agents/common/mujoco_free_floating.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <vector>

namespace proofline::agents::mujoco_path {
namespace {

Eigen::Matrix3d site_rotation(const mjData& d, int site) {
  Eigen::Matrix3d r;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) r(row, col) = d.site_xmat[9 * site + 3 * row + col];
  }
  return r;
}

Eigen::MatrixXd full_mass(const mjModel& m, const mjData& d) {
  std::vector<mjtNum> dense(static_cast<std::size_t>(m.nv) * m.nv);
  mj_fullM(&m, dense.data(), d.qM);
  Eigen::MatrixXd out(m.nv, m.nv);
  for (int i = 0; i < m.nv; ++i) {
    for (int j = 0; j < m.nv; ++j) out(i, j) = dense[static_cast<std::size_t>(i) * m.nv + j];
  }
  return out;
}

// Camera Jacobian in the camera frame, linear rows first, every dof (6 × nv).
Eigen::MatrixXd local_camera_jacobian(const mjModel& m, mjData& d, int site) {
  std::vector<mjtNum> jacp(3 * m.nv), jacr(3 * m.nv);
  mj_jacSite(&m, &d, jacp.data(), jacr.data(), site);
  Eigen::MatrixXd world(6, m.nv);
  for (int row = 0; row < 3; ++row) {
    for (int k = 0; k < m.nv; ++k) {
      world(row, k) = jacp[row * m.nv + k];
      world(row + 3, k) = jacr[row * m.nv + k];
    }
  }
  const Eigen::Matrix3d R_te = site_rotation(d, site);
  Eigen::MatrixXd local(6, m.nv);
  local.topRows(3) = R_te.transpose() * world.topRows(3);
  local.bottomRows(3) = R_te.transpose() * world.bottomRows(3);
  return local;
}

}  // namespace

void place_at_rest(const MujocoArm& arm, mjData& d, const JointAngles& q) {
  const mjModel& m = arm.model();
  for (int k = 0; k < m.nq; ++k) d.qpos[k] = m.qpos0[k];
  const int fq = arm.free_qpos();
  for (int k = 0; k < 7; ++k) d.qpos[fq + k] = k == 3 ? 1.0 : 0.0;
  for (int i = 0; i < arm.joints(); ++i) d.qpos[arm.hinge_qpos()[i]] = q[i];
  mju_zero(d.qvel, m.nv);
}

Matrix6 generalized_jacobian_of_state(const MujocoArm& arm, mjData& d) {
  const mjModel& m = arm.model();
  mj_kinematics(&m, &d);
  mj_comPos(&m, &d);
  mj_crb(&m, &d);
  const Eigen::MatrixXd H = full_mass(m, d);
  const Eigen::MatrixXd J = local_camera_jacobian(m, d, arm.site());
  const int b = arm.free_dof();
  const int n = arm.joints();
  Eigen::Matrix<double, 6, 6> h_b = H.block(b, b, 6, 6);
  Eigen::MatrixXd h_bm(6, n), j_m(6, n);
  const Eigen::Matrix<double, 6, 6> j_b = J.block(0, b, 6, 6);
  for (int i = 0; i < n; ++i) {
    const int dof = arm.hinge_dof()[i];
    h_bm.col(i) = H.block(b, dof, 6, 1);
    j_m.col(i) = J.col(dof);
  }
  return j_m - j_b * h_b.ldlt().solve(h_bm);
}

MjModelPtr free_floating_model(const MujocoArm& arm, double dt) {
  MjModelPtr model(mj_copyModel(nullptr, &arm.model()));
  mjModel& m = *model;
  m.opt.gravity[0] = m.opt.gravity[1] = m.opt.gravity[2] = 0.0;
  m.opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT | mjDSBL_GRAVITY | mjDSBL_ACTUATION;
  m.opt.integrator = mjINT_RK4;
  m.opt.timestep = dt;
  return model;
}

FreeFloatingSimulation free_floating_simulation(const MujocoArm& arm, const JointAngles& q,
                                                const JointAngles& qdot, int steps, double dt) {
  MjModelPtr model = free_floating_model(arm, dt);
  mjModel& m = *model;
  MjDataPtr data(mj_makeData(&m));
  mjData& d = *data;
  place_at_rest(arm, d, q);
  mj_forward(&m, &d);

  // The hinge torque τ with (M⁻¹)_hh τ = qdot / T at rest: columns of M⁻¹ by mj_solveM.
  const int n = arm.joints();
  Eigen::MatrixXd inverse_hh(n, n);
  std::vector<mjtNum> unit(m.nv), column(m.nv);
  for (int i = 0; i < n; ++i) {
    std::fill(unit.begin(), unit.end(), 0.0);
    unit[arm.hinge_dof()[i]] = 1.0;
    mj_solveM(&m, &d, column.data(), unit.data(), 1);
    for (int r = 0; r < n; ++r) inverse_hh(r, i) = column[arm.hinge_dof()[r]];
  }
  Eigen::VectorXd rates(n);
  for (int i = 0; i < n; ++i) rates[i] = qdot[i];
  const Eigen::VectorXd torque = inverse_hh.lu().solve(rates / (steps * dt));
  for (int s = 0; s < steps; ++s) {
    mju_zero(d.qfrc_applied, m.nv);
    for (int i = 0; i < n; ++i) d.qfrc_applied[arm.hinge_dof()[i]] = torque[i];
    mj_step(&m, &d);
  }
  mju_zero(d.qfrc_applied, m.nv);
  mj_forward(&m, &d);

  Eigen::VectorXd reached(n);
  for (int i = 0; i < n; ++i) reached[i] = d.qvel[arm.hinge_dof()[i]];
  mjtNum velocity[6];  // [ω; v] in the site frame
  mj_objectVelocity(&m, &d, mjOBJ_SITE, arm.site(), velocity, 1);
  Eigen::Matrix<double, 6, 1> twist;
  twist << velocity[3], velocity[4], velocity[5], velocity[0], velocity[1], velocity[2];
  const Eigen::Matrix<double, 6, 1> predicted = generalized_jacobian_of_state(arm, d) * reached;

  const Eigen::MatrixXd H = full_mass(m, d);
  Eigen::VectorXd qvel(m.nv);
  for (int k = 0; k < m.nv; ++k) qvel[k] = d.qvel[k];
  FreeFloatingSimulation out;
  out.relative_error = (twist - predicted).norm() / predicted.norm();
  out.momentum = (H.block(arm.free_dof(), 0, 6, m.nv) * qvel).norm();
  out.joint_speed = reached.norm();
  out.steps = steps;
  return out;
}

}  // namespace proofline::agents::mujoco_path
