#pragma once
// Registration's check of a claim against the robot it names, so that a claim whose
// model, frame, scaled links or postures could never run is refused before anything
// is appended (an impossible claim frozen in the ledger would fail only at `run`).
//
// For every job of the claim (study overlaid by the agent's params, as the plan
// merges them) that names a robot — a `model`, `frame`, `scaled_links`,
// `elbow_joint` or a posture vector — the model file (relative to the claim file;
// without `model`, the embedded default) must:
// - compile (src/mjcf/compile.h) and load as a free-flying chain (src/ffsm/mjcf_loader.h)
//   ending at `frame` (default "cam");
// - have a body carrying a hinge of that chain for each `scaled_links` entry;
// - have a hinge of that chain named by `elbow_joint` (a joint name, or a 1-based index);
// - give every posture vector (`q`, `q_ref`, `posture`, `postures[i]`,
//   `standoff_postures[i]`, `standoffs[i].q_ref`, anywhere in the params) one angle per
//   hinge of the chain.
// A claim that names no robot (no study, no such key) is not checked.

#include "src/claims/claim.h"

namespace proofline::claims {

/// Throws InputError "FILE: $.JSON.PATH: expected ..., found ..." (one line; the
/// path is where the offending value was written, in the study or an agent's params).
void require_models_fit(const Claim& claim);

}  // namespace proofline::claims
