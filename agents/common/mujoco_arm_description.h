#pragma once
// The independent computing path (rebuild-mujoco, ffsm-study --engine mujoco),
// step 1: what the arm *is*, read from MuJoCo's compiled model of the job's MJCF.
//
// Nothing here uses src/ffsm. The description is the model's Denavit–Hartenberg
// table (DH: link i+1 sits in link i at Tz(d_i)·Tx(a_i)·Rx(α_i), row 6 places the
// camera site in link 6), its shoulder mount on the base, and the inertials
// (mass, CoM, principal inertia) of the base and of the six links as MuJoCo compiled
// them. The scaled MJCF (mujoco_mjcf_writer.h) is written from this.
//
// Shape required (else no description, and why, naming the model): one free joint
// on a child of the world body (the base); a site named "cam"; from the base to the
// site's body a chain of exactly six bodies, each with one hinge about its local +z
// through its origin with zero reference angle; each link body (after the first)
// placed in its parent at (a, 0, d) with a rotation about x; the site placed in
// link 6 the same way. Bodies off the chain are not described (the α = 1 check against the job's
// model would then expose the missing mass).

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "src/common/mujoco_handles.h"
#include "src/mjcf/compile.h"

namespace proofline::agents::mujoco_path {

using proofline::MjDataPtr;
using proofline::MjModelPtr;

/// The camera site's name in every model the agents read.
inline constexpr const char* kCameraSite = "cam";

/// The guarded compile of src/mjcf/compile.h (NaN and out-of-bounds geometry refused,
/// MuJoCo's warnings to stderr); InputError naming `path`.
using mjcf::compile_mjcf_file;

/// An inertial as MuJoCo stores it: mass, CoM and principal axes in the body frame.
struct Inertial {
  double mass = 0.0;                                            ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                ///< m, body frame
  Eigen::Vector4d principal_quat{1.0, 0.0, 0.0, 0.0};           ///< (w, x, y, z), body frame
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();  ///< kg·m², about the CoM
};

/// One standard DH row: translation (a, 0, d), rotation Rx(alpha).
struct DhRow {
  double a = 0.0;      ///< m
  double d = 0.0;      ///< m
  double alpha = 0.0;  ///< rad
};

struct ArmDescription {
  std::string source;  ///< the model file, for messages
  Inertial base;
  Eigen::Vector3d mount_position = Eigen::Vector3d::Zero();  ///< link 1 frame in the base
  Eigen::Vector4d mount_quat{1.0, 0.0, 0.0, 0.0};            ///< (w, x, y, z)
  /// Rows 1..6 at indices 0..5: row i places link i+1 in link i (row 6: the site).
  std::array<DhRow, 6> dh;
  /// Links 1..6 at indices 0..5.
  std::array<Inertial, 6> links;
};

/// Reads the description from a compiled model, or none when the model does not
/// have the shape of the file comment (not in DH form: the callers then scale it in
/// place), with *why_not (when given) saying why: "SOURCE: expected ...".
std::optional<ArmDescription> describe_arm(const mjModel& model, const std::string& source,
                                           std::string* why_not = nullptr);

}  // namespace proofline::agents::mujoco_path
