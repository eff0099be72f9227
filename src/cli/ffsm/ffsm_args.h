#pragma once
// Options shared by the ffsm commands: the model (--model, --frame), joint values
// (--q) and the base pose (--base-pose), converted with one-line errors (InputError,
// exit status 2) that name the option, the value's position and what was expected.

#include <string>
#include <vector>

#include "src/ffsm/model.h"
#include "src/ffsm/spatial.h"

namespace CLI {
class App;
}

namespace proofline::cli::ffsm_args {

struct ModelOptions {
  std::string path;           ///< empty: the embedded default model
  std::string frame = "cam";  ///< camera site
};

/// Adds --model FILE and --frame SITE to `command`.
void add_model_options(CLI::App& command, ModelOptions& options);

/// Loads the model the options name (InputError on a bad file or shape).
ffsm::Model load(const ModelOptions& options);

/// Parses one finite number; `what` names it in the error ("--q value 3").
double parse_finite(const std::string& text, const std::string& what);

/// Exactly `expected` finite values (rad) of the option `option`; the error names the
/// expected count (the model's joints).
ffsm::JointVector parse_joints(const std::vector<std::string>& values, const std::string& option,
                               int expected);

/// x,y,z,qw,qx,qy,qz: position (m) and a non-zero quaternion, normalized. Empty: identity.
ffsm::Pose parse_base_pose(const std::vector<std::string>& values, const std::string& option);

/// A human name for the model in summaries: "NAME (FILE)".
std::string describe(const ffsm::Model& model);

}  // namespace proofline::cli::ffsm_args
