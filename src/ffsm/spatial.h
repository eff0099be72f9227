#pragma once
// Rigid-body placements and the small spatial helpers every ffsm algorithm shares.
//
// Conventions (docs/design.md §3): a Pose maps coordinates of a child frame into its parent
// frame, x_parent = rotation · x_child + translation. Twists and Jacobian rows are
// stacked linear-first (v, ω).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace proofline::ffsm {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// Placement of a frame in its parent: rotation (orthonormal, det +1) and
/// translation (m) of the child origin, both in parent coordinates.
struct Pose {
  Matrix3 rotation = Matrix3::Identity();
  Vector3 translation = Vector3::Zero();

  static Pose identity() { return Pose{}; }
  /// Parent-of-this ∘ this: (*this) * child places `child` in this pose's parent.
  Pose operator*(const Pose& child) const {
    return Pose{rotation * child.rotation, rotation * child.translation + translation};
  }
  Vector3 act(const Vector3& point) const { return rotation * point + translation; }
  Pose inverse() const { return Pose{rotation.transpose(), -(rotation.transpose() * translation)}; }
};

/// How a Jacobian's rows are expressed (Pinocchio's ReferenceFrame):
/// - LOCAL: velocity of the frame origin and angular velocity, in the frame's axes;
/// - WORLD: spatial velocity at the world origin, in world axes (linear part is the
///   velocity of the body point that coincides with the world origin);
/// - LOCAL_WORLD_ALIGNED: velocity of the frame origin and angular velocity, in
///   world axes (what MuJoCo's mj_jacSite returns).
enum class ReferenceFrame { LOCAL, WORLD, LOCAL_WORLD_ALIGNED };

/// [v]×, the cross-product matrix: skew(v) · w = v × w.
inline Matrix3 skew(const Vector3& v) {
  Matrix3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// Rotation by `angle` (rad) about the unit vector `axis` (Rodrigues).
inline Matrix3 axis_angle_rotation(const Vector3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

}  // namespace proofline::ffsm
