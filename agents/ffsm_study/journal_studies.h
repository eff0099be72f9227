#pragma once
// The engine-neutral halves of two ffsm-study studies: the configurations they sample
// and the numbers they derive. Each engine supplies σ_min(J) or det J at a
// configuration of the job's model (α = 1).
//
// neutral-cause (params samples, escape_deg, walks, walk_steps, walk_step_rad):
//   zero_set_sigma      max σ_min(J) over `samples` configurations of each zero family
//                       of s3·s5·(reach factor): θ3 = 0, θ5 = 0, and (UR-DH models only,
//                       with the signed reach coefficients r3 = A3/A2, r5 = D5/A2) θ4 solving
//                       c2 + r3·c23 + r5·s234 = 0; the other joints uniform in (−π, π]
//   off_zero_sigma      min σ_min(J) over `samples` configurations with
//                       |s3·s5·reach| ≥ 0.05 (|s3·s5| ≥ 0.05 without reach coefficients)
//   escape_theta3_only  σ_min(J) at q = (0, 0, escape_deg, 0, 0, 0)
//   escape_theta5_only  σ_min(J) at q = (0, 0, 0, 0, escape_deg, 0)
//   walk_sigma          median σ_min(J) at the end of `walks` random walks from q = 0
//                       (`walk_steps` steps, each joint + N(0, walk_step_rad))
//   walk_theta3_reset   the same median with θ3 set back to 0 at the end
//   walk_theta5_reset   the same median with θ5 set back to 0
//   walk_rank_corr_theta3, walk_rank_corr_theta5   Spearman's rank correlation over the
//                       walks of σ_min(J) at the walk's end with |sin θ3| (resp. |sin θ5|)
//                       there: which factor's distance from zero governs the escape
//   All random numbers from std::mt19937_64(seed).
//
// elbow-constant's determinant in the journal's angles (φ2,3,4 = −q2,3,4; φ1,5,6 = q1,5,6):
//   least squares of det J(q)/(sin φ3·sin φ5) on (cos φ2, cos φ23, sin φ234) over `samples`
//   configurations (|sin φ3 sin φ5| ≥ 0.05): journal_det_constant = the cos φ2 coefficient,
//   journal_reach_c23 and journal_reach_s234 the other two divided by it.

#include <array>
#include <functional>
#include <optional>

#include "agents/common/job.h"
#include "agents/common/result.h"

namespace proofline::agents::study {

using SigmaAt = std::function<double(const JointAngles&)>;

/// The neutral-cause metrics on a chain of `joints` hinges, which must be six (θ3 and
/// θ5 are joints 3 and 5 of the journal's six-joint arm): InputError naming the model
/// otherwise. `reach` is (r3, r5) for a UR-DH model, else nullopt.
Measurement neutral_cause(const Job& job, int joints, const SigmaAt& sigma_min_J,
                          const std::optional<std::array<double, 2>>& reach);

/// The elbow-constant determinant metrics (added to `out.metrics`; the fit's relative
/// residual and sample count to `out.notes`).
/// `joints` must be six, as for neutral_cause.
void journal_determinant(const Job& job, int joints, const SigmaAt& det_J, Measurement& out);

}  // namespace proofline::agents::study
