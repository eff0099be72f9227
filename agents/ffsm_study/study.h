#pragma once
// ffsm-study: the shipped studies other than the CoM cancellation, one executable
// taking the study as a parameter (params.study ∈ {neutral, determinant, elbow,
// overfold}) and the computing path as another (params.engine ∈ {ffsm, mujoco}).
// The two engines share nothing but the job reader: study_ffsm.cc calls src/ffsm's
// studies.h, study_mujoco.cc computes every Jacobian with MuJoCo (agents/common/mujoco_*).
//
// Metrics (agents/README.md):
//   neutral      neutral_sigma_gamma_<law>(α) at q = 0 for every law of params.mass_laws;
//   determinant  det_fit_residual(α), coefficient_error(α), det_constant(α): least
//                squares of det J/(s3·s5) on (c2, c23, s234) over params.samples random
//                configurations from the job's seed;
//   elbow        elbow_ratio(θ3 in degrees) = σ_min(J)/|sin θ3|, theta3_floor_deg;
//   overfold     standoff_sin_theta3(α) at params.standoff;
//   haircut, jvbar, free-floating   the grid of grid.h;
//   neutral-cause, elbow-constant   journal_studies.h (elbow-constant also elbow_ratio).

#include <string>
#include <vector>

#include "agents/common/job.h"
#include "agents/common/result.h"

namespace proofline::agents::study {

enum class Study {
  kNeutral,
  kDeterminant,
  kElbow,
  kOverfold,
  kGrid,  ///< haircut, jvbar, free-floating (grid.h)
  kNeutralCause,
  kElbowConstant
};

/// The elbow sweep's samples in degrees: min, min + step, … ≤ max (+1e-9).
struct ElbowGrid {
  JointAngles posture{};
  std::vector<double> theta3_deg;
  double floor = 0.025;
};
ElbowGrid elbow_grid(const Job& job);

/// The determinant study's refusal of any arm outside the UR family, both engines
/// (the factorization and its joint indices 2 to 5 are that family's).
inline constexpr const char* kUrOnly =
    "expected a six-joint UR-family arm in Denavit-Hartenberg form (the determinant study "
    "fits det J / (sin theta3 sin theta5) on the UR reach factor of joints 2 to 4, a "
    "statement about that family only)";

/// The mass law of a study that needs one to write a model (determinant, overfold):
/// params.mass_law, "linear" when absent (lengths alone decide these quantities).
std::string study_mass_law(const Job& job);

Measurement measure_ffsm(const Job& job, Study study);
Measurement measure_mujoco(const Job& job, Study study);

}  // namespace proofline::agents::study
