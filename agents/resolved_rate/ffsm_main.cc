// resolved-rate-ffsm: the closed-loop resolved-rate study (closed_loop.h) rebuilt on
// our own kinematics. The job's model through ffsm::load_model; at each state J*
// from src/ffsm (mass_matrix, generalized_jacobian), the base's twist from zero
// momentum, ν_b = −H_b⁻¹ H_bm q̇ (free-flyer LOCAL, dynamics.h), and this file's own
// classical RK4 on (p_tb, R_tb, q) with the controller evaluated at every stage
// (R_tb integrated as nine numbers and put back on SO(3) by its polar factor).
// No MuJoCo: no simulator, no MuJoCo Jacobian.

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <vector>

#include "agents/common/agent_main.h"
#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/ffsm_path.h"
#include "agents/resolved_rate/closed_loop.h"
#include "src/ffsm/dynamics.h"
#include "src/ffsm/kinematics.h"

namespace proofline::agents::resolved_rate {
namespace {

constexpr double kDt = 2e-3;            ///< RK4 step (s)
constexpr double kComTolerance = 1e-6;  ///< m: zero momentum keeps the CoM put

struct State {
  Eigen::Vector3d p;  ///< p_tb
  Eigen::Matrix3d r;  ///< R_tb
  Eigen::VectorXd q;
};

State axpy(const State& x, double h, const State& k) {
  return {x.p + h * k.p, x.r + h * k.r, x.q + h * k.q};
}

Eigen::Matrix3d polar(const Eigen::Matrix3d& r) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

class ClosedLoop {
 public:
  ClosedLoop(const ffsm::Model& model, const ffsm::Pose& target, const Controller& controller)
      : model_(model), target_(target), controller_(controller) {}

  /// Runs the kinematics at x (R_tb as given, assumed orthonormal): J*, e, CoM.
  void place(const State& x) {
    ffsm::Pose base;
    base.rotation = x.r;
    base.translation = x.p;
    ffsm::forward_kinematics(model_, data_, base, x.q);
    ffsm::mass_matrix(model_, data_);
    ffsm::generalized_jacobian(model_, data_);
    error_ = pose_error(data_.frame_pose.rotation, data_.frame_pose.translation, target_.rotation,
                        target_.translation);
  }

  /// ẋ under the controller at x.
  State derivative(const State& x) {
    State y = x;
    y.r = polar(x.r);
    place(y);
    const int n = model_.joints();
    const Eigen::VectorXd q_dot = commanded_rates(data_.J_star, error_, controller_);
    const Eigen::Matrix<double, 6, 6> h_b = data_.M.topLeftCorner(6, 6);
    const Eigen::Matrix<double, 6, 1> nu_b =
        -h_b.ldlt().solve(data_.M.topRightCorner(6, n) * q_dot);
    return {y.r * nu_b.head<3>(), y.r * skew(nu_b.tail<3>()), q_dot};
  }

  State step(const State& x, double h) {
    const State k1 = derivative(x);
    const State k2 = derivative(axpy(x, h / 2, k1));
    const State k3 = derivative(axpy(x, h / 2, k2));
    const State k4 = derivative(axpy(x, h, k3));
    State next = axpy(x, h / 6, k1);
    next = axpy(next, h / 3, k2);
    next = axpy(next, h / 3, k3);
    next = axpy(next, h / 6, k4);
    next.r = polar(next.r);
    return next;
  }

  const Twist& error() const { return error_; }
  Eigen::Vector3d com() { return ffsm::center_of_mass(model_, data_); }

 private:
  const ffsm::Model& model_;
  ffsm::Pose target_;
  Controller controller_;
  ffsm::Data data_;
  Twist error_ = Twist::Zero();
};

History simulate(const ffsm::Model& model, const JointAngles& q0, const ffsm::Pose& target,
                 int elbow, const Controller& controller) {
  ClosedLoop loop(model, target, controller);
  State x{Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
          Eigen::Map<const Eigen::VectorXd>(q0.data(), static_cast<Eigen::Index>(q0.size()))};
  const int every = steps_per_sample(controller, kDt);
  const int steps = total_steps(controller, kDt);
  History out;
  Eigen::Vector3d com_start = Eigen::Vector3d::Zero();
  for (int k = 0;; ++k) {
    loop.place(x);
    const Eigen::Vector3d com = loop.com();
    if (k == 0) com_start = com;
    if (k % every == 0) {
      out.t.push_back(k * kDt);
      out.elbow_abs_deg.push_back(abs_wrapped_degrees(x.q[elbow]));
      out.task_error.push_back(loop.error().norm());
    }
    if (k == steps) {
      out.com_drift = (com - com_start).norm();
      break;
    }
    x = loop.step(x, kDt);
  }
  return out;
}

Measurement measure(const Job& job) {
  const Controller controller = controller_of(job);
  const ffsm::Model model = ffsm_path::load_job_model(job);
  const JointAngles q_ref = job.standoff_param("standoff");
  const int elbow = elbow_joint_index(job, model.joint_names);
  const std::vector<JointAngles> starts = initial_postures(job, model.joints());
  ffsm::Data data;
  ffsm::forward_kinematics(model, data, ffsm::Pose{}, ffsm_path::joint_vector(q_ref));
  const ffsm::Pose target = data.frame_pose;

  std::vector<History> runs;
  for (const JointAngles& q0 : starts) {
    runs.push_back(simulate(model, q0, target, elbow, controller));
  }
  Measurement out = aggregate(runs, kComTolerance,
                              "src/ffsm's zero-momentum base motion, integrated by RK4, keeps "
                              "the system's CoM (center_of_mass) in place");
  out.notes["elbow_joint"] = model.joint_names[elbow];
  out.notes["time_step"] = kDt;
  out.notes["integrator"] = "classical RK4, dt 2e-3 s, controller evaluated at every stage";
  out.computing_path = computing_path_of(
      job, "src/ffsm", sampling_description(job, starts.size()),
      "median over the runs at each sample time",
      {"agents/resolved_rate/ffsm_main.cc", "agents/resolved_rate/closed_loop.cc",
       "src/ffsm/mjcf_loader.cc", "src/ffsm/kinematics.cc", "src/ffsm/dynamics.cc"},
      "not used (the job's model as it is)");
  out.computing_path.other.push_back(
      {"dynamics",
       "kinematic: the base twist from zero momentum (src/ffsm mass_matrix), "
       "the hinges at q_dot_cmd exactly; this file's RK4, 2 ms"});
  out.computing_path.other.push_back(
      {"J*", "src/ffsm generalized_jacobian (composite rigid body inertia)"});
  return out;
}

}  // namespace
}  // namespace proofline::agents::resolved_rate

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(argc, argv, {"resolved-rate-ffsm", kAgentVersion},
                   "resolved-rate-ffsm: the closed-loop resolved-rate controller on J* driving "
                   "the camera to params.standoff's pose, integrated on src/ffsm's kinematics "
                   "(zero-momentum base, RK4). Params as resolved-rate-mujoco. Reports "
                   "elbow_abs_deg(t) and task_error(t), medians over the runs.",
                   resolved_rate::measure);
}
