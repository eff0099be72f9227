#pragma once
// Closed-form inverse kinematics of UR-family arms (six revolute joints in the
// standard UR Denavit–Hartenberg layout), all eight branches.
//
// The family: T_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i) with
//   d = (d1, 0, 0, d4, d5, d6), a = (0, a2, a3, 0, 0, 0), α = (π/2, 0, 0, π/2, −π/2, 0),
// a2, a3, d6 non-zero (any sign), θ_i = q_i. Joints 2, 3, 4 are parallel, so the
// position of the wrist centre decouples from the wrist angles: θ1 from the wrist
// centre's distance to the base axis, θ5 from the tool axis, θ6 from the tool's
// orientation, then a planar two-link problem for θ2, θ3 and θ4 = θ234 − θ2 − θ3.
//
// The eight branches are the three binary choices of that chain:
//   shoulder: θ1 = ψ + asin(d4/R) ("left") or ψ + π − asin(d4/R) ("right"), where
//             (R, ψ) are the polar coordinates of the wrist centre about the base axis;
//   wrist:    θ5 = +acos(·) ("not flipped", θ5 ∈ [0, π]) or −acos(·) ("flipped");
//   elbow:    θ3 = +acos(·) ("up", θ3 ∈ [0, π]) or −acos(·) ("down").
// Every returned angle is wrapped into (−π, π].

#include <array>
#include <string>

#include "src/ffsm/model.h"

namespace proofline::ffsm {

/// The six lengths of a UR-family arm (m); the other DH entries are fixed by the family.
struct UrDhParameters {
  double d1 = 0.0;
  double a2 = 0.0;
  double a3 = 0.0;
  double d4 = 0.0;
  double d5 = 0.0;
  double d6 = 0.0;
};

/// One of the eight solution branches (see the file comment).
struct UrBranch {
  bool shoulder_right = false;
  bool wrist_flipped = false;
  bool elbow_down = false;

  /// 0..7: shoulder_right·4 + wrist_flipped·2 + elbow_down·1.
  int index() const {
    return (shoulder_right ? 4 : 0) + (wrist_flipped ? 2 : 0) + (elbow_down ? 1 : 0);
  }
  static UrBranch from_index(int index) {
    return UrBranch{(index & 4) != 0, (index & 2) != 0, (index & 1) != 0};
  }
  /// "shoulder-left/elbow-up/wrist-no-flip" etc.
  std::string name() const;
  bool operator==(const UrBranch& other) const { return index() == other.index(); }
  bool operator!=(const UrBranch& other) const { return !(*this == other); }
};

/// A UR-family arm as mounted in a Model: DH frame 0 placed in the base frame, the
/// model's frame (camera) at DH frame 6, and q = θ.
struct UrGeometry {
  UrDhParameters dh;
  Pose mount;  ///< DH frame 0 in the base frame
};

/// Result of recognising a model as a UR-family arm: `geometry` is meaningful only
/// when `ok`; otherwise `reason` says, in one line, what does not fit.
struct UrGeometryRecovery {
  bool ok = false;
  std::string reason;
  UrGeometry geometry;
  double max_fk_error = 0.0;  ///< largest pose difference found by the FK check (m or rad)
};

/// Recognises `model` as a UR-family arm: six joints, its DH table (dh_table_from_model) must
/// have the family's zero entries and twist angles (tolerance 1e-9), and the DH
/// chain must reproduce the model's forward kinematics (forward_kinematics) at 64
/// pseudo-random configurations to 1e-9 (position in m, rotation entries). Never throws
/// for a model of the wrong family: the refusal is in the result.
UrGeometryRecovery ur_geometry_from_model(const Model& model);

/// T_06, DH frame 6 in DH frame 0, at the joint angles θ.
Pose ur_forward(const UrDhParameters& dh, const JointVector& theta);

/// One branch's solution; when `!valid`, `reason` says why that branch has none.
struct UrIkSolution {
  UrBranch branch;
  bool valid = false;
  JointVector q = JointVector::Zero(6);  ///< rad, wrapped into (−π, π]
  std::string reason;
};

/// All eight branches for the flange pose `t06` (DH frame 6 in DH frame 0),
/// indexed by UrBranch::index(). At a wrist singularity (sin θ5 ≈ 0) θ6 is not
/// determined; `theta6_hint` (rad) is used for it and θ4 absorbs the rest.
/// A pose out of reach gives invalid solutions with a reason, never NaN angles.
std::array<UrIkSolution, 8> ur_inverse(const UrDhParameters& dh, const Pose& t06,
                                       double theta6_hint = 0.0);

/// The eight branches for the camera pose `base_to_frame` given in the base frame.
std::array<UrIkSolution, 8> ur_inverse(const UrGeometry& geometry, const Pose& base_to_frame,
                                       double theta6_hint = 0.0);

/// The branch a configuration belongs to (the inverse of ur_inverse's labelling).
UrBranch ur_branch_of(const UrDhParameters& dh, const JointVector& q);

/// The valid solution among `solutions` closest to `reference` (angle differences
/// wrapped into (−π, π], Euclidean norm); -1 when none is valid. Used for branch
/// continuation along a sweep.
int nearest_solution(const std::array<UrIkSolution, 8>& solutions, const JointVector& reference);

/// `angle` wrapped into (−π, π].
double wrap_angle(double angle);

}  // namespace proofline::ffsm
