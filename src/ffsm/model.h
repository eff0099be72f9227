#pragma once
// The immutable description of a free-flying space manipulator: a base body on a
// free joint carrying a serial chain of n hinge joints (1 ≤ n ≤ kMaxJoints) that
// ends at a frame (the camera site). Built once from MuJoCo's compiled model (mjcf_loader.h).
//
// A Model is a plain struct. Algorithms take it by const reference and never
// change it; to study a variant (scaled lengths, other masses) copy it and edit the
// fields — every field is an independent physical parameter, nothing is cached or
// derived, so an edited copy is consistent by construction.
//
// Frames. Link 0 is the base; its frame is the base body frame (the free joint
// moves it; its pose in the world/target frame T is the base pose of every
// algorithm). Link i (1..n) has its frame at joint i's anchor, and in the
// configuration q it is placed in link i−1 by
//     X_{i−1,i}(q) = joint_placement[i−1] · Rot(joint_axis[i−1], q_i),
// with q_i the MuJoCo qpos of the hinge (MuJoCo's joint `ref` and `pos` are folded
// into joint_placement by the loader, so q = qpos exactly). The frame (camera
// site) is placed in the last link by frame_placement.
//
// For the default model (models/free_flyer_ur3_x118.xml) the placements are the UR
// Denavit–Hartenberg table: joint_placement[0] is the shoulder mount, (0,0,0.15)
// with identity rotation; joint_placement[i] for i ≥ 1 is Tz(d_i)·Tx(a_i)·Rx(α_i)
// of DH row i (translation (a_i, 0, d_i), rotation Rx(α_i)); every joint_axis is
// +z; frame_placement is Tz(d6). ur_dh.h recovers the table from any model whose
// axes have that structure.

#include <string>
#include <vector>

#include "src/ffsm/spatial.h"

namespace proofline::ffsm {

/// Longest chain a model may have. Every arm quantity is a dynamic-size Eigen matrix
/// with this bound as its compile-time maximum, so no algorithm allocates: J is
/// 6×n, J⊕ 6×n, Γ 12×(6+n), H (6+n)², all with inline storage.
inline constexpr int kMaxJoints = 16;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using ArmJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;  ///< 6×n
using ComJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints>;  ///< 3×n
using Gamma = Eigen::Matrix<double, 12, Eigen::Dynamic, 0, 12, 6 + kMaxJoints>;  ///< 12×(6+n)
using MassMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6 + kMaxJoints,
                                 6 + kMaxJoints>;  ///< (6+n)²

/// A joint vector of `n` entries, all `value`.
inline JointVector joint_vector(int n, double value = 0.0) {
  return JointVector::Constant(n, value);
}

/// Rigid-body inertia of one link, in that link's frame.
struct LinkInertia {
  double mass = 0.0;                  ///< kg, > 0 for the base
  Vector3 com = Vector3::Zero();      ///< centre of mass (m), link frame
  Matrix3 inertia = Matrix3::Zero();  ///< rotational inertia about the CoM (kg·m²), link axes
};

struct Model {
  std::string name;        ///< MJCF <mujoco model="...">
  std::string source;      ///< file the model was loaded from (or the embedded default's name)
  std::string base_name;   ///< the body that carries the free joint
  std::string frame_name;  ///< the site at the end of the chain (default "cam")

  /// Base inertia (the base body plus every body welded to it), base frame.
  LinkInertia base;

  /// Placement of link i+1's frame in link i's frame at q_{i+1} = 0 (index 0: in the base).
  std::vector<Pose> joint_placement;
  /// Unit hinge axis of joint i+1, in link i+1's frame (equal in its parent frame).
  std::vector<Vector3> joint_axis;
  /// Inertia of link i+1 (its body plus every body welded to it), link i+1's frame.
  std::vector<LinkInertia> link;
  /// MJCF names of the hinge joints, base to tip.
  std::vector<std::string> joint_names;

  /// Placement of the frame (camera site) in the last link's frame.
  Pose frame_placement;

  /// n, the number of hinge joints of the chain (every per-joint vector has this length).
  int joints() const { return static_cast<int>(joint_axis.size()); }

  /// Mass of the whole system (base + links), kg.
  double total_mass() const {
    double m = base.mass;
    for (const LinkInertia& l : link) m += l.mass;
    return m;
  }
};

}  // namespace proofline::ffsm
