#pragma once
// Recovering the Denavit–Hartenberg table of a model written in DH form.
//
// Standard DH: link i is placed in link i−1 by Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i).
// A Model is "in DH form" when every joint axis is +z and every placement after
// the first is Tz(d)·Tx(a)·Rx(α) (translation (a, 0, d), rotation about x), as in
// the default model (see its MJCF header): then
//   row i (1..5) = joint_placement[i]   (the placement of link i+1 in link i),
//   row 6        = frame_placement      (flange/camera in link 6),
//   mount        = joint_placement[0]   (DH frame 0 in the base).
// For the default UR arm: d = (d1, 0, 0, d4, d5, d6), a = (0, a2, a3, 0, 0, 0),
// α = (π/2, 0, 0, π/2, −π/2, 0), with a2, a3 negative (UR sign convention) and
// θ_i = q_i (no joint offsets).

#include <array>

#include "src/ffsm/model.h"

namespace proofline::ffsm {

struct DhTable {
  Pose mount;                     ///< DH frame 0 in the base frame
  std::array<double, 6> d{};      ///< d_i (m), i = 1..6 at index i−1
  std::array<double, 6> a{};      ///< a_i (m)
  std::array<double, 6> alpha{};  ///< α_i (rad), in (−π, π]
};

/// The DH table of a model in DH form. Throws std::invalid_argument ("expected …,
/// got …") naming the first joint whose axis or placement is not of that form
/// (tolerance 1e-9).
DhTable dh_table_from_model(const Model& model);

}  // namespace proofline::ffsm
