// resolved-rate-mujoco: the closed-loop resolved-rate study (closed_loop.h) simulated
// by MuJoCo. The job's model compiled by mj_loadXML, zero gravity, no contacts, the
// base on its free joint with no force on it; each step of mj_step (RK4, kDt) the
// controller's q̇_cmd from MuJoCo's own J* (mj_fullM + mj_jacSite, agents/common/
// mujoco_free_floating.h) is enforced by a hinge torque (a servo of time constant
// kServo, from MuJoCo's mass matrix and bias forces), and MuJoCo's dynamics move the
// base. Nothing from src/ffsm.

#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "agents/common/agent_main.h"
#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/mujoco_arm.h"
#include "agents/common/mujoco_free_floating.h"
#include "agents/resolved_rate/closed_loop.h"

namespace proofline::agents::resolved_rate {
namespace {

using namespace mujoco_path;

constexpr double kDt = 2e-3;            ///< mj_step's time step (s)
constexpr double kServo = 0.02;         ///< the rate servo's time constant (s)
constexpr double kComTolerance = 1e-6;  ///< m: with no external force the CoM stays put

Eigen::Matrix3d site_rotation(const mjData& d, int site) {
  Eigen::Matrix3d r;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) r(row, col) = d.site_xmat[9 * site + 3 * row + col];
  }
  return r;
}

Eigen::Vector3d vec3(const mjtNum* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

History simulate(const MujocoArm& arm, const JointAngles& q0, const CameraPose& target, int elbow,
                 const Controller& controller) {
  MjModelPtr model = free_floating_model(arm, kDt);
  mjModel& m = *model;
  MjDataPtr data(mj_makeData(&m));
  mjData& d = *data;
  place_at_rest(arm, d, q0);

  const int n = arm.joints();
  const int every = steps_per_sample(controller, kDt);
  const int steps = total_steps(controller, kDt);
  const int base = arm.base_body();
  std::vector<mjtNum> unit(m.nv), column(m.nv), bias(m.nv);
  History out;
  Eigen::Vector3d com_start = Eigen::Vector3d::Zero();
  for (int k = 0;; ++k) {
    mj_forward(&m, &d);
    const Jacobian j_star = generalized_jacobian_of_state(arm, d);
    const Eigen::Matrix3d rotation = site_rotation(d, arm.site());
    const Eigen::Vector3d position = vec3(d.site_xpos + 3 * arm.site());
    const Twist error = pose_error(rotation, position, target.rotation, target.position);
    const Eigen::Vector3d com = vec3(d.subtree_com + 3 * base);
    if (k == 0) com_start = com;
    if (k % every == 0) {
      out.t.push_back(k * kDt);
      out.elbow_abs_deg.push_back(abs_wrapped_degrees(d.qpos[arm.hinge_qpos()[elbow]]));
      out.task_error.push_back(error.norm());
    }
    if (k == steps) {
      out.com_drift = (com - com_start).norm();
      break;
    }
    const Eigen::VectorXd command = commanded_rates(j_star, error, controller);

    // ν̇ = M⁻¹(f − bias) with f = [0; τ]: the hinge rows give q̈ = A·τ − b, A = (M⁻¹)_hh,
    // b = (M⁻¹ bias)_h; τ = A⁻¹(q̈_des + b) with q̈_des = (q̇_cmd − q̇)/kServo.
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i) {
      std::fill(unit.begin(), unit.end(), 0.0);
      unit[arm.hinge_dof()[i]] = 1.0;
      mj_solveM(&m, &d, column.data(), unit.data(), 1);
      for (int r = 0; r < n; ++r) a(r, i) = column[arm.hinge_dof()[r]];
    }
    mj_solveM(&m, &d, column.data(), d.qfrc_bias, 1);
    Eigen::VectorXd wanted(n);
    for (int i = 0; i < n; ++i) {
      const int dof = arm.hinge_dof()[i];
      wanted[i] = (command[i] - d.qvel[dof]) / kServo + column[dof];
    }
    const Eigen::VectorXd torque = a.lu().solve(wanted);
    mju_zero(d.qfrc_applied, m.nv);
    for (int i = 0; i < n; ++i) d.qfrc_applied[arm.hinge_dof()[i]] = torque[i];
    mj_step(&m, &d);
  }
  return out;
}

Measurement measure(const Job& job) {
  const Controller controller = controller_of(job);
  MujocoArm arm = live_arm(job);
  const JointAngles q_ref = job.standoff_param("standoff");
  std::vector<std::string> names;
  for (int i = 0; i < arm.joints(); ++i) names.push_back(arm.joint_name(i));
  const int elbow = elbow_joint_index(job, names);
  const std::vector<JointAngles> starts = initial_postures(job, arm.joints());
  CameraPose target;
  Matrix6 unused;
  arm.camera_and_jacobian(q_ref, target, unused);

  std::vector<History> runs;
  for (const JointAngles& q0 : starts) runs.push_back(simulate(arm, q0, target, elbow, controller));
  Measurement out = aggregate(runs, kComTolerance,
                              "MuJoCo's free-base dynamics keep the system's CoM in place "
                              "(no external force; the servo acts on the hinges only)");
  out.notes["elbow_joint"] = names[elbow];
  out.notes["servo_time_constant"] = kServo;
  out.notes["time_step"] = kDt;
  out.notes["integrator"] = "mj_step, RK4, dt 2e-3 s; hinge-rate servo time constant 0.02 s";
  out.computing_path = computing_path_of(
      job, "MuJoCo", sampling_description(job, starts.size()),
      "median over the runs at each sample time",
      {"agents/resolved_rate/mujoco_main.cc", "agents/resolved_rate/closed_loop.cc",
       "agents/common/mujoco_arm.cc", "agents/common/mujoco_free_floating.cc"},
      "not used (the job's model as it is)");
  out.computing_path.other.push_back(
      {"dynamics",
       "MuJoCo's mj_step (RK4, 2 ms) of the free-floating system; the base moves "
       "by MuJoCo's dynamics, the hinges by a torque servo on q_dot_cmd"});
  out.computing_path.other.push_back(
      {"J*", "MuJoCo's mj_fullM and mj_jacSite at the simulated state"});
  return out;
}

}  // namespace
}  // namespace proofline::agents::resolved_rate

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(argc, argv, {"resolved-rate-mujoco", kAgentVersion},
                   "resolved-rate-mujoco: the closed-loop resolved-rate controller on J* driving "
                   "the camera to params.standoff's pose, simulated by MuJoCo's mj_step with "
                   "the base free (params: standoff, gain, damping, max_joint_speed, duration, "
                   "sample_every, walks/walk_steps/walk_step_rad or initial_postures, "
                   "elbow_joint). Reports elbow_abs_deg(t) and task_error(t), medians over "
                   "the runs.",
                   resolved_rate::measure);
}
