#pragma once
// The one guarded way to compile an MJCF file with MuJoCo, for src/ffsm's loader and
// the agents' independent MuJoCo path alike (neither links the other; both link this).
//
// Guards, in order, each an InputError of one line naming the file:
// - the file must open;
// - MuJoCo must compile it (its message, folded onto one line);
// - no NaN: MuJoCo's XML reader turns a `nan` it reads into 0 and only warns, so a
//   compile that warned about NaN is refused;
// - finite geometry within bounds (check_geometry): MuJoCo accepts 1e300 and a zero
//   quaternion, and the physics would turn them into results.
//
// Warnings. MuJoCo reports warnings through the process-global hook mju_user_warning;
// without one it appends them to MUJOCO_LOG.TXT in the working directory. The first
// call of any function here installs, once per process (std::call_once), a hook that
// hands the message to the compile running on the same thread (a thread_local
// collector, so concurrent compiles never see each other's warnings) or, outside a
// compile, prints "MuJoCo warning: ..." on stderr. The hook is never swapped again,
// so nothing here races on the global. No MUJOCO_LOG.TXT is written.

#include <mujoco/mujoco.h>

#include <string>

#include "src/common/mujoco_handles.h"

namespace proofline::mjcf {

/// Bounds on a model's geometry: a space manipulator is metres across, not
/// kilometres, and has tens of bodies, not thousands.
inline constexpr double kMaxLength = 1e3;  // m
inline constexpr double kMaxMass = 1e6;    // kg
inline constexpr int kMaxBodies = 1000;

/// Compiles the MJCF file at `path` under every guard above.
MjModelPtr compile_mjcf_file(const std::string& path);

/// The same for MJCF text held in memory (MuJoCo's virtual file system); `name` (a
/// file name) appears in errors.
MjModelPtr compile_mjcf_text(const std::string& xml, const std::string& name);

/// The numbers guard alone (bodies, joints, sites): throws InputError "SOURCE: WHAT:
/// expected ..., found ..." for a non-finite or out-of-bounds value.
void check_geometry(const mjModel& model, const std::string& source);

/// Installs the warning hook described above (idempotent; the compile functions call it).
void install_warning_hook();

}  // namespace proofline::mjcf
