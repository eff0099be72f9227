#pragma once
// The closed-loop resolved-rate study (claims/elbow-parks-near-zero.json), the part
// both engines share: the controller's definition, its parameters, the initial
// postures and the aggregation of the elbow's histories. What moves the system —
// kinematics, J*, the base's reaction and the integrator — is each engine's own
// (mujoco_main.cc: mj_step on the free base; ffsm_main.cc: src/ffsm and RK4).
//
// The controller (free-floating system: base unactuated, zero momentum):
//   e     = [R_eᵀ(p* − p_e); log(R_eᵀ R*)]   the camera's pose error, camera frame;
//   q̇_cmd = K·J*ᵀ(J*J*ᵀ + λ²I)⁻¹ e,           scaled down to ‖q̇_cmd‖ ≤ max_joint_speed,
// with J* the generalized Jacobian (camera frame, LOCAL) at the current state and
// (R*, p*) the camera pose of params.standoff.q_ref with the base at the identity.
//
// Params: standoff {q_ref}, gain K (1/s), damping λ, max_joint_speed (rad/s),
// duration (s), sample_every (s); initial postures from `walks` random walks from
// q = 0 (`walk_steps` steps, each joint + N(0, walk_step_rad), std::mt19937_64 of the
// job's seed) or, instead, an explicit `initial_postures` list (one angle per hinge).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "agents/common/job.h"
#include "agents/common/result.h"

namespace proofline::agents::resolved_rate {

using Twist = Eigen::Matrix<double, 6, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct Controller {
  double gain = 1.0;
  double damping = 0.01;
  double max_joint_speed = 0.5;
  double duration = 30.0;
  double sample_every = 0.5;
};

/// The controller's params; InputError naming the path for a missing or
/// out-of-range value (gain, max_joint_speed, duration, sample_every > 0; damping ≥ 0;
/// sample_every ≤ duration).
Controller controller_of(const Job& job);

/// The initial postures (`joints` angles each): params.initial_postures if given,
/// else the random walks. InputError naming the path for a posture of another length.
std::vector<JointAngles> initial_postures(const Job& job, int joints);

/// The computing_path's sampling: how many runs, from where, sampled how often.
std::string sampling_description(const Job& job, std::size_t runs);

/// e, the camera's pose error in the camera frame (linear rows first).
Twist pose_error(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                 const Eigen::Matrix3d& target_rotation, const Eigen::Vector3d& target_position);

/// q̇_cmd of the controller for J* and e.
Eigen::VectorXd commanded_rates(const Jacobian& j_star, const Twist& error,
                                const Controller& controller);

/// θ wrapped to (−180°, 180°], absolute, in degrees.
double abs_wrapped_degrees(double radians);

/// One run: the samples at t = 0, sample_every, … (the engine records them).
struct History {
  std::vector<double> t;
  std::vector<double> elbow_abs_deg;
  std::vector<double> task_error;  ///< ‖e‖
  double com_drift = 0.0;          ///< ‖p_com(t) − p_com(0)‖ at the end (m)
};

/// The sample times the engines record at: round(sample_every / dt) steps apart.
int steps_per_sample(const Controller& controller, double dt);
int total_steps(const Controller& controller, double dt);

/// The metrics elbow_abs_deg(t) and task_error(t), each the median over the runs at
/// every sample time, the CoM check (`com_tolerance`, m) and per-run notes.
Measurement aggregate(const std::vector<History>& runs, double com_tolerance,
                      const std::string& com_check_name);

}  // namespace proofline::agents::resolved_rate
