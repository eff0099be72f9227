#pragma once
// Numerical inverse kinematics of the camera frame: damped least squares with
// Levenberg–Marquardt damping control, reporting like a Ceres Solver Summary.
//
// The target is the camera pose in the base frame (the standoff of docs/design.md §3); the
// base is held at the identity. The residual is the camera-frame pose error
// e = (R_eᵀ(p* − p_e), log(R_eᵀ R*)) (m, rad), linear-first like every twist, and the
// step solves (JᵀJ + λ·I)·δq = Jᵀe with J the LOCAL camera Jacobian (n ≤ 6). For a
// redundant chain (n > 6) the step is the damped minimum-norm δq = Jᵀ(JJᵀ + λ·I)⁻¹e plus
// a null-space posture term (I − J⁺J)·k·(q_posture − q), which pulls the free joints
// toward a posture without moving the camera to first order; a step keeps the
// posture term only when it still halves the residual (else it is retried without),
// so convergence to the tolerance is never traded for the posture. λ shrinks after
// an accepted step and grows after a rejected one, so the solver behaves like
// Gauss–Newton near a solution and like gradient descent far from one.

#include <optional>
#include <string>

#include "src/ffsm/data.h"
#include "src/ffsm/model.h"

namespace proofline::ffsm {

struct IkOptions {
  int max_iterations = 100;
  /// Converged when ‖e‖ ≤ tolerance (position m and rotation rad, joint norm). The
  /// same for every n: the posture term does not enter it.
  double tolerance = 1e-12;
  /// Redundant chains (n > 6): the posture the null-space term pulls toward
  /// (default: the seed) and its gain k per iteration (0 turns it off).
  std::optional<JointVector> posture;
  double posture_gain = 0.1;
  /// Initial damping λ (m², relative to ‖J‖² ≈ 1 for a UR3-sized arm).
  double initial_damping = 1e-3;
  /// Give up when λ exceeds this: no step lowers the residual any more.
  double max_damping = 1e8;
  /// Give up when an accepted step lowers ‖e‖ by less than this fraction (Ceres'
  /// function tolerance): the solver sits in a minimum that is not a solution.
  double function_tolerance = 1e-8;
};

/// Why the solver stopped.
enum class IkTermination {
  kConverged,      ///< residual ≤ tolerance
  kNoProgress,     ///< no step lowers the residual (a local minimum: unreachable pose?)
  kMaxIterations,  ///< iteration budget spent
  kInvalidInput,   ///< non-finite target or seed
};

/// What happened and why (Ceres-style).
struct IkSummary {
  IkTermination termination = IkTermination::kInvalidInput;
  bool converged = false;
  int iterations = 0;
  double initial_residual = 0.0;  ///< ‖e‖ at the seed
  double residual = 0.0;          ///< ‖e‖ at the returned q
  JointVector q;                  ///< best configuration found (rad, wrapped into (−π, π])
  std::string reason;             ///< one line: why it stopped

  /// One line, e.g. "IK converged: 6 iterations, residual 3.1e-15 (from 0.42)".
  std::string brief_report() const;
};

/// Solves FK(q).frame_pose = target from `seed`. Never throws for an unreachable
/// or non-finite target: the summary says so. `data` is the workspace.
IkSummary solve_ik(const Model& model, Data& data, const Pose& target, const JointVector& seed,
                   const IkOptions& options = {});

/// The camera-frame pose error e = (R_eᵀ(p* − p_e), log(R_eᵀ R*)) of `current` with
/// respect to `target` (6-vector, m then rad).
Vector6 pose_error(const Pose& current, const Pose& target);

}  // namespace proofline::ffsm
