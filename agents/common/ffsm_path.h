#pragma once
// The src/ffsm computing path of the agents: the job's model loaded through
// ffsm::load_model, the scaling family of scaling.h and the studies of studies.h,
// converted to the agents' LegMeasurement, and the α = 1 check of that path.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agents/common/configurations.h"
#include "agents/common/job.h"
#include "agents/common/leg_measurement.h"
#include "src/ffsm/model.h"
#include "src/ffsm/scaling.h"
#include "src/ffsm/studies.h"

namespace proofline::agents::ffsm_path {

ffsm::JointVector joint_vector(const JointAngles& q);
JointAngles joint_angles(const ffsm::JointVector& q);

/// params[key] as a mass law; InputError naming the path for an unknown name.
ffsm::MassLaw mass_law_param(const Job& job, const std::string& key);
/// The same for one string found at `path`.
ffsm::MassLaw parse_law(const std::string& name, const Job& job, const JsonPath& path);
/// params[key] as a non-empty array of mass laws; InputError naming the bad element.
std::vector<ffsm::MassLaw> mass_laws_param(const Job& job, const std::string& key);

/// The job's model file through ffsm::load_model with the job's `frame` (default
/// "cam"); InputError when unreadable.
ffsm::Model load_job_model(const Job& job);

/// The job's scaling options: params.scaled_links (body names of chain links, mapped
/// to links through the model compiled by MuJoCo), default links 2 and 3.
ffsm::ScaleOptions scale_options(const Job& job);

/// The scaling family of `law` with the job's scaling options and the base mass
/// replaced by `base_mass` (kg): one cell of a skeptic's mass law × base mass grid.
ffsm::ScalingFamily family_with_base_mass(const Job& job, ffsm::MassLaw law, double base_mass);

/// The points of a studies.h leg with σ_min of J, J⊕ and Γ re-evaluated by
/// ffsm::evaluate_conditioning (Jacobi SVD) at each point's q on scale(model, α, law).
/// Why not the legs' own evaluate_sigma_min (the fast inverse-Gram method): at commit
/// 7a88e54 it returned σ_min(J) = 0.251 where the SVD gives 0.136 (α = 1.18, q of
/// the fixed-standoff leg from q_ref (0, −1.2, 0.35, −0.9, 1.3, 0)); since b0884ff it
/// agrees on that case, but the agents' numbers should not rest on the fast path.
LegMeasurement from_leg_series(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                               const ffsm::LegSeries& series);

/// The joint whose |sin| the legs record (index): the job's elbow_joint
/// (configurations.h elbow_joint_index; joint 3 when none is named), or the first joint
/// of a chain shorter than three that names none, as the MuJoCo path's family_for_job.
int leg_elbow_joint(const Job& job, const ffsm::Model& model);

/// The fixed-bend leg: q held at every α; |sin| recorded of joint `elbow` (index).
LegMeasurement fixed_bend(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                          const std::vector<double>& alphas, const JointAngles& q, int elbow);

/// The fixed-standoff leg: the camera pose of `q_ref` on `model` (α = 1) held by IK
/// (`method`), branch continuation from q_ref; |sin| recorded of joint `elbow` (index).
LegMeasurement fixed_standoff(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                              const std::vector<double>& alphas, const JointAngles& q_ref,
                              ffsm::IkMethod method, int elbow);

/// Largest absolute difference between the two models' J, Jv_bar, J⊕, Γ, σ_min of
/// J, J⊕ and Γ, and total mass, over `configurations` (base at the identity).
double max_quantity_difference(const ffsm::Model& mine, const ffsm::Model& live,
                               const std::vector<JointAngles>& configurations);

/// The α = 1 check: for every law, scale(model, 1, law) against the loaded model.
nlohmann::json fidelity_check(const ffsm::Model& model, const std::vector<ffsm::MassLaw>& laws,
                              const std::vector<JointAngles>& configurations,
                              const std::string& live_model, double tolerance = 1e-12);

/// `requested`, except that closed-form UR IK on a model that is not UR-DH form
/// (ur_geometry_from_model) becomes numerical: closed form only where it applies.
ffsm::IkMethod ik_for_model(const ffsm::Model& model, ffsm::IkMethod requested);

/// The repository files whose code computes this path's numbers (a computing_path's
/// sources): the model loader, scaling, kinematics, Γ, conditioning and the legs of
/// src/ffsm, the IK file of `ik` (both for kAuto), and `extra`. The MuJoCo files the
/// α = 1 check compares against are not among them: they compute no reported number.
std::vector<std::string> computing_sources(ffsm::IkMethod ik, std::vector<std::string> extra = {});

/// "IK: closed form" etc., for notes.
const char* ik_method_name(ffsm::IkMethod method);

}  // namespace proofline::agents::ffsm_path
