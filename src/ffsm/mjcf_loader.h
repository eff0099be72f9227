#pragma once
// Loading an MJCF into an ffsm::Model. The XML is compiled by MuJoCo itself
// (mj_loadXML: default classes, axis defaults, quaternion normalization, inertial
// frames are MuJoCo's business); the compiled mjModel is then converted once.
//
// Shape a model must have (else InputError naming the file and the problem):
// - exactly one free joint, on a child of the world body: that body is the base;
// - a site named `frame` (default "cam");
// - from the base to the site's body, a chain of n bodies (1 ≤ n ≤ kMaxJoints)
//   carrying one hinge each (bodies without joints may sit anywhere: they are welded to
//   their parent and their inertia is merged into it);
// - no other joints (slide, ball or hinges off the chain).
// - finite geometry within bounds: every position and offset within ±kMaxLength
//   metres, every quaternion non-zero, masses within kMaxMass kg, at most kMaxBodies
//   bodies (MuJoCo itself accepts `nan`, 1e300 and a zero quaternion).
// The conversion folds each hinge's anchor (`pos`) and reference angle (`ref`) into
// the joint placement, so q equals MuJoCo's qpos. Joint armature, damping, geoms,
// actuators and keyframes are ignored.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "src/common/mujoco_handles.h"
#include "src/ffsm/model.h"
#include "src/mjcf/compile.h"

namespace proofline::ffsm {

inline constexpr const char* kDefaultFrame = "cam";
/// Bounds on a model's geometry (src/mjcf/compile.h, which applies them).
inline constexpr double kMaxLength = mjcf::kMaxLength;  // m
inline constexpr double kMaxMass = mjcf::kMaxMass;      // kg
inline constexpr int kMaxBodies = mjcf::kMaxBodies;

using proofline::MjDataPtr;
using proofline::MjModelPtr;

/// Compiles an MJCF file with MuJoCo through the guarded mjcf::compile_mjcf_file
/// (src/mjcf/compile.h: NaN and bounds refused, warnings to stderr). Throws InputError
/// (one line, naming `path`).
MjModelPtr compile_mjcf_file(const std::string& path);

/// Compiles MJCF text held in memory through MuJoCo's virtual file system;
/// `name` (a file name) appears in errors.
MjModelPtr compile_mjcf_text(const std::string& xml, const std::string& name);

/// The embedded default model (src/models/default_model.h), compiled.
MjModelPtr compile_default_mjcf();

/// Converts a compiled model. `source` names it in errors and in Model::source.
/// Throws InputError when the model does not have the shape described above.
Model model_from_mujoco(const mjModel& mj_model, const std::string& frame,
                        const std::string& source);

/// compile_mjcf_file + model_from_mujoco.
Model load_model(const std::string& path, const std::string& frame = kDefaultFrame);

/// The embedded default model (models/free_flyer_ur3_x118.xml).
Model load_default_model(const std::string& frame = kDefaultFrame);

}  // namespace proofline::ffsm
