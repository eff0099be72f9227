#pragma once
// The repository files of the MuJoCo computing path (agents/README.md, "Two computing
// paths"), as an agent's computing_path declares them (agents/PROTOCOL.md §4).

#include <string>
#include <vector>

namespace proofline::agents::mujoco_path {

/// The files every MuJoCo-path number goes through, plus `extra` (the agent's own
/// measurement file, the IK when it uses one).
inline std::vector<std::string> computing_sources(std::vector<std::string> extra = {}) {
  std::vector<std::string> files = {
      "agents/common/mujoco_arm.cc",         "agents/common/mujoco_arm_description.cc",
      "agents/common/mujoco_mjcf_writer.cc", "agents/common/mujoco_scaled_model.cc",
      "agents/common/mujoco_legs.cc",        "agents/common/leg_measurement.cc"};
  files.insert(files.end(), extra.begin(), extra.end());
  return files;
}

}  // namespace proofline::agents::mujoco_path
