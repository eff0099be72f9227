#include "src/cli/ffsm/ffsm_args.h"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "src/common/error.h"
#include "src/ffsm/mjcf_loader.h"

namespace proofline::cli::ffsm_args {

void add_model_options(CLI::App& command, ModelOptions& options) {
  command.add_option("--model", options.path, "MJCF model file (default: the embedded default)");
  command.add_option("--frame", options.frame, "Camera site at the end of the arm")
      ->capture_default_str();
}

ffsm::Model load(const ModelOptions& options) {
  return options.path.empty() ? ffsm::load_default_model(options.frame)
                              : ffsm::load_model(options.path, options.frame);
}

double parse_finite(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size()) {
    throw InputError(what + ": expected a number, found '" + text + "'");
  }
  if (!std::isfinite(value) || errno == ERANGE) {
    if (std::isfinite(value)) return value;  // underflow to a tiny number is fine
    throw InputError(what + ": expected a finite number, found '" + text + "'");
  }
  return value;
}

ffsm::JointVector parse_joints(const std::vector<std::string>& values, const std::string& option,
                               int expected) {
  if (static_cast<int>(values.size()) != expected) {
    throw InputError(option + ": expected " + std::to_string(expected) +
                     " comma-separated joint angles (rad), one per joint of the model, found " +
                     std::to_string(values.size()));
  }
  ffsm::JointVector q(expected);
  for (int i = 0; i < expected; ++i) {
    q[i] = parse_finite(values[i], option + " value " + std::to_string(i + 1));
  }
  return q;
}

ffsm::Pose parse_base_pose(const std::vector<std::string>& values, const std::string& option) {
  if (values.empty()) return ffsm::Pose::identity();
  if (values.size() != 7) {
    throw InputError(option + ": expected 7 comma-separated values x,y,z,qw,qx,qy,qz, found " +
                     std::to_string(values.size()));
  }
  double v[7];
  for (int i = 0; i < 7; ++i)
    v[i] = parse_finite(values[i], option + " value " + std::to_string(i + 1));
  const Eigen::Quaterniond quat(v[3], v[4], v[5], v[6]);
  if (!(quat.norm() > 1e-12)) {
    throw InputError(option + ": expected a non-zero quaternion qw,qx,qy,qz, found zero");
  }
  ffsm::Pose pose;
  pose.translation = ffsm::Vector3(v[0], v[1], v[2]);
  pose.rotation = quat.normalized().toRotationMatrix();
  return pose;
}

std::string describe(const ffsm::Model& model) {
  return model.name + " (" + model.source + "), base '" + model.base_name + "', frame '" +
         model.frame_name + "'";
}

}  // namespace proofline::cli::ffsm_args
