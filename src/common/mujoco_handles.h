#pragma once
// Owning handles for MuJoCo's compiled model and its data, shared by src/ffsm's
// loader and the agents' independent MuJoCo path (which uses nothing of src/ffsm).
//
// Header only: a user links MuJoCo itself (find_package(mujoco)); proofline_common
// does not.

#include <mujoco/mujoco.h>

#include <memory>

namespace proofline {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
/// mj_deleteModel / mj_deleteData on destruction.
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

}  // namespace proofline
