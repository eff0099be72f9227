#include "agents/common/configurations.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "src/common/angles.h"

namespace proofline::agents {

std::string angles_text(const JointAngles& q, const std::string& separator) {
  std::string out;
  for (double angle : q) {
    char number[32];
    std::snprintf(number, sizeof number, "%g", angle);
    out += (out.empty() ? "" : separator) + number;
  }
  return out;
}

int elbow_joint_index(const Job& job, const std::vector<std::string>& joint_names) {
  const int n = static_cast<int>(joint_names.size());
  if (!job.has("elbow_joint")) {
    if (n < 3) job.fail_param("elbow_joint", "expected a joint name: the chain has no joint 3");
    return 2;
  }
  std::string names;
  for (const std::string& name : joint_names) names += (names.empty() ? "" : ", ") + name;
  const nlohmann::json& value = job.params().at("elbow_joint");
  if (value.is_number_integer()) {
    const long long number = value.get<long long>();
    if (number >= 1 && number <= n) return static_cast<int>(number - 1);
  } else if (value.is_string()) {
    for (int i = 0; i < n; ++i) {
      if (joint_names[i] == value.get<std::string>()) return i;
    }
  }
  job.fail_param("elbow_joint", "expected one of the chain's joints (" + names +
                                    ") or a number 1.." + std::to_string(n));
}

void check_posture_lengths(const Job& job, int joints) {
  const nlohmann::json& params = job.params();
  auto check = [&](const nlohmann::json& value, const JsonPath& path) {
    if (value.is_array() && static_cast<int>(value.size()) != joints) {
      fail_at(job.origin(), path,
              "expected " + std::to_string(joints) +
                  " joint angles (one per hinge of the model), " + "found " +
                  std::to_string(value.size()));
    }
  };
  if (params.contains("posture")) check(params["posture"], job.param_path("posture"));
  if (params.contains("standoff") && params["standoff"].is_object() &&
      params["standoff"].contains("q_ref")) {
    check(params["standoff"]["q_ref"], job.param_path("standoff").key("q_ref"));
  }
  if (params.contains("standoffs") && params["standoffs"].is_array()) {
    for (std::size_t i = 0; i < params["standoffs"].size(); ++i) {
      const nlohmann::json& standoff = params["standoffs"][i];
      if (standoff.is_object() && standoff.contains("q_ref")) {
        check(standoff["q_ref"], job.param_path("standoffs").index(i).key("q_ref"));
      }
    }
  }
}

std::vector<JointAngles> check_configurations(const JointAngles& reference, unsigned seed,
                                              int count) {
  std::vector<JointAngles> configurations = {reference};
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < count; ++k) {
    JointAngles q(reference.size());
    for (double& value : q) value = angle(generator);
    configurations.push_back(q);
  }
  return configurations;
}

}  // namespace proofline::agents
