#pragma once
// The six studies of the journal, as pure functions: a Model and a parameter struct in,
// series out. Nothing here prints, writes files or keeps state; the `ffsm sweep`
// command and the agents format the results.
//
// One name per study across layers: the name `ffsm sweep --study`, a claim's
// `params.study` and the ffsm-study agent use is the function's, with '-' for '_'
// ("elbow" → elbow_study, "neutral" → neutral_study, "fixed-bend" → fixed_bend_leg,
// "com-bound" → com_bound); the determinant study's function says what it returns
// (determinant_factors). Names inside shipped claim files are frozen with them.
//
//   a. fixed_bend_leg        σ_min of J, J⊕, Γ and Γ/arm vs α, joint angles held;
//   b. fixed_standoff_leg    the same with the camera pose held by IK (branch
//                            continuation: each α takes the solution nearest the
//                            previous one), plus |sin θ3|(α);
//   c. elbow_study           σ_min(J)/|sin θ3| vs θ3, its coefficient k and spread,
//                            and the smallest |θ3| whose σ_min(J) clears a floor;
//   d. neutral_study         σ_min at q = 0 for every α × mass law;
//   e. determinant_factors   least-squares fit of det J/(s3·s5) onto (c2, c23, s234);
//   f. com_bound             ‖Jv_bar‖/‖J‖ and σ_min(Γ)/σ_min(J) over α × law × standoff.
//
// Conventions: the base sits at the identity (the standoff is a camera pose in the
// base frame), J is J_nu_e (LOCAL camera frame), Γ/arm = σ_min(Γ)/σ_min(J), angles in
// rad, lengths in m. Each α builds its model with scale() (scaling.h). Every
// function throws std::invalid_argument ("expected …, got …") for parameters out of
// range (α ≤ 0 or not finite, an empty grid, a floor ≤ 0, …); a pose the arm cannot
// reach is not an error but a point with ok = false and the reason.

#include <string>
#include <vector>

#include "src/ffsm/ik.h"
#include "src/ffsm/model.h"
#include "src/ffsm/scaling.h"

namespace proofline::ffsm {

/// The journal's five-point α grid (1, 1.18, 1.4, 1.7, 2).
std::vector<double> default_alpha_grid();

/// A generic inspection posture with |sin θ3| = 0.343 (the journal's fixed-bend
/// value): q = (0, −1.0, asin(0.343), −1.0, 1.2, 0). The other five angles are this
/// project's choice; the journal does not state them.
JointVector default_posture();

/// default_posture() for n = 6; for another n its six angles, cut or continued with
/// ±0.3 rad, so that every joint is off its zero.
JointVector default_posture(int joints);

/// Throws std::invalid_argument unless 0 ≤ joint < model.joints() (`what` names it).
void check_joint_index(const Model& model, int joint, const std::string& what);

/// How the arm varies with α.
struct ScalingFamily {
  MassLaw mass_law = MassLaw::kLinear;
  ScaleOptions options;  ///< every_length, base_mass override, cylinder radius
};

/// Columnar results of one leg, one entry per α of the grid (same order).
/// A point with ok[i] == false (IK failed) has NaN in every σ column and the reason
/// in note[i].
struct LegSeries {
  std::vector<double> alpha;
  std::vector<bool> ok;
  std::vector<std::string> note;       ///< IK solver, branch, or why it failed
  std::vector<JointVector> q;          ///< joint angles used (rad)
  std::vector<double> abs_sin_theta3;  ///< |sin q_e| of the elbow joint e (θ3 by default)
  std::vector<double> sigma_min_J;
  std::vector<double> sigma_min_J_plus;
  std::vector<double> sigma_min_gamma;
  std::vector<double> gamma_over_arm;  ///< σ_min(Γ)/σ_min(J)
  std::vector<double> total_mass;      ///< kg
};

// a. fixed-bend leg

struct FixedBendParameters {
  ScalingFamily family;
  std::vector<double> alphas = default_alpha_grid();
  JointVector q = default_posture();  ///< held at every α
  int elbow_joint = 2;                ///< index of the joint whose |sin| is recorded
};

LegSeries fixed_bend_leg(const Model& model, const FixedBendParameters& parameters);

// b. fixed-standoff leg

enum class IkMethod {
  kAuto,        ///< closed form when the model is a UR-family arm, else numerical
  kClosedForm,  ///< refuse (throw) a model that is not a UR-family arm
  kNumerical,   ///< damped least squares seeded from the previous point
};

struct FixedStandoffParameters {
  ScalingFamily family;
  std::vector<double> alphas = default_alpha_grid();
  /// The camera pose target in the base frame, held at every α.
  Pose standoff;
  /// The posture the first point starts from: its IK solution is the one nearest
  /// this (closed form) or is seeded from it (numerical). Usually the posture whose
  /// camera pose defined the standoff.
  JointVector reference = default_posture();
  IkMethod method = IkMethod::kAuto;
  IkOptions ik_options;
  int elbow_joint = 2;  ///< index of the joint whose |sin| is recorded
};

/// The camera pose of `q` on `model` (base at the identity): a standoff.
Pose standoff_of(const Model& model, const JointVector& q);

/// \throws std::invalid_argument for IkMethod::kClosedForm on a model that is not a
///         UR-family arm (the message is ur_geometry_from_model's reason).
LegSeries fixed_standoff_leg(const Model& model, const FixedStandoffParameters& parameters);

// c. elbow sweep

struct ElbowStudyParameters {
  JointVector q = default_posture();  ///< every joint but the elbow held
  /// Index of the swept (elbow) joint; the fields named theta3 hold its angle.
  int elbow_joint = 2;
  /// θ3 samples (rad); empty means 241 points over [−π/6, π/6]. The linear law is
  /// a statement about the neighbourhood of the straight elbow: farther out the
  /// reach factor of det J can vanish too (for default_posture() near θ3 ≈ −70°),
  /// and σ_min(J)/|sin θ3| is no longer constant.
  std::vector<double> theta3;
  double sigma_floor = 0.025;
  /// Points with |sin θ3| below this are left out of k and its spread (at 0 and ±π
  /// both σ_min and |sin θ3| vanish and their ratio is 0/0).
  double min_abs_sin_for_k = 0.02;
};

struct ElbowStudy {
  std::vector<double> theta3;  ///< rad
  std::vector<double> sigma_min_J;
  std::vector<double> ratio;  ///< σ_min(J)/|sin θ3| (NaN where sin θ3 = 0)
  double k = 0.0;             ///< mean ratio over the points with |sin θ3| ≥ min
  double k_min = 0.0;
  double k_max = 0.0;
  double spread = 0.0;  ///< (k_max − k_min)/k
  /// Smallest θ3 > 0 and largest θ3 < 0 with σ_min(J) = floor, by bracketing and
  /// bisection on the actual σ_min(J) from θ3 = 0 outward (to 1e-12 rad); NaN when the
  /// floor is never reached on that side.
  double theta3_floor_positive = 0.0;
  double theta3_floor_negative = 0.0;
  /// max(θ3_floor_positive, −θ3_floor_negative): beyond it the floor is cleared on both sides.
  double abs_theta3_floor = 0.0;
  /// asin(floor/k): what the linear law σ_min ≈ k·|sin θ3| predicts, for comparison.
  double abs_theta3_floor_from_k = 0.0;
};

ElbowStudy elbow_study(const Model& model, const ElbowStudyParameters& parameters);

// d. neutral scan

/// The grid a study over every mass law sweeps: α values, mass laws, and what α scales.
struct LawGrid {
  std::vector<double> alphas = default_alpha_grid();
  std::vector<MassLaw> laws = {MassLaw::kFixed, MassLaw::kLinear, MassLaw::kCubic};
  ScaleOptions options;
};

struct NeutralStudyParameters : LawGrid {};

/// One row per (law, α), law-major.
struct NeutralStudy {
  std::vector<MassLaw> law;
  std::vector<double> alpha;
  std::vector<double> det_J;  ///< NaN unless n = 6
  std::vector<double> sigma_min_J;
  std::vector<double> sigma_min_J_plus;
  std::vector<double> sigma_min_gamma;
};

NeutralStudy neutral_study(const Model& model, const NeutralStudyParameters& parameters);

// e. determinant factors

struct DeterminantParameters {
  std::vector<double> alphas = default_alpha_grid();
  ScalingFamily family;
  int samples = 200;  ///< random configurations per α (uniform in (−π, π]⁶)
  unsigned seed = 1;
  /// Configurations with |s3·s5| below this are skipped (the quotient is 0/0 there).
  double min_abs_s3_s5 = 0.05;
};

/// Per α: det J/(s3·s5) ≈ c·(c2 + b1·c23 + b2·s234), fitted by least squares on the
/// actual det J at random configurations. The DESIGN's claim is c = ±A2²·A3,
/// b1 = A3/A2, b2 = D5/A2; the *_expected columns hold those link-length ratios.
struct DeterminantFactors {
  std::vector<double> alpha;
  std::vector<double> constant;           ///< c (m³), sign as fitted
  std::vector<double> coefficient_c23;    ///< b1 = fitted c23 coefficient / c
  std::vector<double> coefficient_s234;   ///< b2 = fitted s234 coefficient / c
  std::vector<double> expected_constant;  ///< A2²·A3 with the model's signed DH lengths
  std::vector<double> expected_c23;       ///< A3/A2
  std::vector<double> expected_s234;      ///< D5/A2
  std::vector<double> relative_residual;  ///< ‖fit − data‖/‖data‖ over the samples
  std::vector<int> samples_used;
  /// max over α of |b − expected| for both coefficients.
  double max_coefficient_error = 0.0;
};

/// \throws std::invalid_argument on a model that is not a UR-family arm (the
///         factorization is a statement about that family).
DeterminantFactors determinant_factors(const Model& model, const DeterminantParameters& parameters);

// f. CoM-coupling bound

struct ComBoundParameters : LawGrid {
  /// Postures whose camera poses at α = 1 are the standoffs; each is also the
  /// reference of its fixed-standoff leg. Empty: three built-in postures.
  std::vector<JointVector> standoff_postures;
  IkMethod method = IkMethod::kAuto;
};

/// One row per (standoff, law, α), in that nesting order; rows whose IK failed have
/// ok = false and NaN ratios (and are left out of the extrema).
struct ComBound {
  std::vector<int> standoff;
  std::vector<MassLaw> law;
  std::vector<double> alpha;
  std::vector<bool> ok;
  std::vector<double> com_ratio;    ///< ‖Jv_bar‖₂/‖J‖₂
  std::vector<double> gamma_ratio;  ///< σ_min(Γ)/σ_min(J)
  double max_com_ratio = 0.0;
  double min_gamma_ratio = 0.0;
  double max_gamma_ratio = 0.0;
};

ComBound com_bound(const Model& model, const ComBoundParameters& parameters);

/// The three built-in standoff postures of com_bound for a chain of `joints` hinges:
/// default_posture(joints) and two others with joint `elbow_joint` (index) more folded
/// (1.2 rad) and more extended (0.15 rad).
/// \throws std::invalid_argument when elbow_joint is not an index 0..joints−1.
std::vector<JointVector> default_standoff_postures(int joints = 6, int elbow_joint = 2);

/// Throws std::invalid_argument unless every α is finite and > 0 and the grid is
/// not empty (shared by every study; `what` names the parameter in the message).
void check_alpha_grid(const std::vector<double>& alphas, const std::string& what = "alpha");

}  // namespace proofline::ffsm
