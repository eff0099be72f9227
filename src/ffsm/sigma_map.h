#pragma once
// σ_min of J, J⊕ and Γ (and optionally J*) on an N×N grid of two joints, the others
// fixed: the computation behind `ffsm map`. Cell (i, j) puts joint axis_i at
// map_cell_centre(i, N) and joint axis_j at map_cell_centre(j, N); the base is at the
// identity. Rows are shared among threads (row j to thread j mod T), each with its own
// Data, so a cell allocates nothing and the result does not depend on T. Without J*,
// a row's cells go four at a time through evaluate_sigma_min_quad, with each joint's
// hinge factors (kinematics.h) computed once per row and per column angle, then in
// pairs through evaluate_sigma_min_pair (the same numbers as one at a time, faster).

#include <functional>
#include <vector>

#include "src/ffsm/conditioning.h"
#include "src/ffsm/model.h"

namespace proofline::ffsm {

struct SigmaMap {
  int resolution = 0;              ///< N
  int axis_i = 0, axis_j = 0;      ///< 0-based mapped joints
  std::vector<SigmaMinima> cells;  ///< row-major: cell (i, j) at j·N + i
};

/// The centre of cell k of n over (−π, π).
double map_cell_centre(int k, int n);

struct SigmaMapRequest {
  int axis_i = 0, axis_j = 0;  ///< 0-based, distinct, < model.joints()
  int resolution = 1;          ///< N ≥ 1
  bool with_star = false;      ///< also σ_min(J*) (evaluate_sigma_min_with_star)
  unsigned threads = 1;        ///< ≥ 1
  /// Called once per finished row, from the worker threads (must be thread-safe); may be empty.
  std::function<void()> row_done;
};

/// \pre q has model.joints() entries; the request's fields are in range.
SigmaMap compute_sigma_map(const Model& model, const JointVector& q,
                           const SigmaMapRequest& request);

}  // namespace proofline::ffsm
