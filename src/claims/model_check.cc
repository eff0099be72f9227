#include "src/claims/model_check.h"

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "src/common/error.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/mjcf/compile.h"
#include "src/models/default_model.h"

namespace proofline::claims {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::set<std::string> kPostureKeys = {"q", "q_ref", "posture", "q_seed", "seed_q"};
const std::set<std::string> kPostureListKeys = {"postures", "standoff_postures"};
const std::set<std::string> kRobotKeys = {"model", "frame", "scaled_links", "elbow_joint"};

// The chain a job's params name: its hinges and the bodies that carry them.
struct Chain {
  std::string source;
  std::vector<std::string> joints;  // base to frame
  std::vector<std::string> bodies;  // the body carrying each joint
};

bool names_robot(const json& params) {
  if (!params.is_object()) return false;
  for (const auto& item : params.items()) {
    if (kRobotKeys.count(item.key()) || kPostureKeys.count(item.key()) ||
        kPostureListKeys.count(item.key()) || item.key() == "standoffs") {
      return true;
    }
  }
  return false;
}

bool is_number_array(const json& value) {
  if (!value.is_array()) return false;
  for (const json& x : value) {
    if (!x.is_number()) return false;
  }
  return true;
}

class Checker {
 public:
  explicit Checker(const Claim& claim) : claim_(claim) {
    std::error_code error;
    fs::path path = fs::absolute(claim.source_path, error);
    if (error) path = claim.source_path;
    base_ = path.lexically_normal().parent_path();
  }

  void check() {
    const bool study_names_robot = names_robot(claim_.study);
    check_roster(claim_.rebuilds, "rebuilds", study_names_robot);
    check_roster(claim_.skeptics, "skeptics", study_names_robot);
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(claim_.source_path + ": " + path + ": " + what);
  }

  // Where `key` of the merged params was written.
  static std::string origin(const AgentSpec& spec, const std::string& roster,
                            const std::string& key) {
    return spec.params.contains(key) ? "$." + roster + ".params." + key : "$.study." + key;
  }

  void check_roster(const std::vector<AgentSpec>& specs, const std::string& name,
                    bool study_names_robot) {
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const AgentSpec& spec = specs[i];
      const std::string roster = name + "[" + std::to_string(i) + "]";
      if (!study_names_robot && !names_robot(spec.params)) continue;
      json params = claim_.study.is_object() ? claim_.study : json::object();
      for (const auto& item : spec.params.items()) params[item.key()] = item.value();
      const Chain& chain = chain_of(params, spec, roster);
      check_scaled_links(params, spec, roster, chain);
      check_elbow(params, spec, roster, chain);
      check_postures(claim_.study, "$.study", chain, spec.params);
      check_postures(spec.params, "$." + roster + ".params", chain, json::object());
    }
  }

  const Chain& chain_of(const json& params, const AgentSpec& spec, const std::string& roster) {
    std::string frame = ffsm::kDefaultFrame;
    if (params.contains("frame")) {
      if (!params["frame"].is_string() || params["frame"].get<std::string>().empty()) {
        fail(origin(spec, roster, "frame"),
             "expected a site name (a non-empty string), found " + params["frame"].dump());
      }
      frame = params["frame"].get<std::string>();
    }
    std::string file;  // empty: the embedded default
    std::string model_at = origin(spec, roster, "model");
    if (params.contains("model")) {
      if (!params["model"].is_string() || params["model"].get<std::string>().empty()) {
        fail(model_at,
             "expected a model file path (a non-empty string), found " + params["model"].dump());
      }
      fs::path path(params["model"].get<std::string>());
      if (path.is_relative()) path = base_ / path;
      file = path.lexically_normal().string();
    }
    const std::string key = file + "\n" + frame;
    auto found = chains_.find(key);
    if (found != chains_.end()) return found->second;
    Chain chain;
    try {
      const MjModelPtr compiled =
          file.empty() ? ffsm::compile_default_mjcf() : mjcf::compile_mjcf_file(file);
      chain.source = file.empty() ? models::default_model_name() : file;
      const ffsm::Model model = ffsm::model_from_mujoco(*compiled, frame, chain.source);
      chain.joints = model.joint_names;
      for (const std::string& joint : model.joint_names) {
        const int id = mj_name2id(compiled.get(), mjOBJ_JOINT, joint.c_str());
        const char* body =
            id >= 0 ? mj_id2name(compiled.get(), mjOBJ_BODY, compiled->jnt_bodyid[id]) : nullptr;
        chain.bodies.push_back(body != nullptr ? body : "");
      }
    } catch (const InputError& error) {
      const std::string at =
          params.contains("frame") &&
                  std::string(error.what()).find("site named") != std::string::npos
              ? origin(spec, roster, "frame")
              : model_at;
      fail(at, std::string("expected a model the agents can run, found: ") + error.what());
    }
    return chains_.emplace(key, std::move(chain)).first->second;
  }

  std::string chain_text(const Chain& chain, const std::vector<std::string>& names) const {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
    return std::to_string(chain.joints.size()) + " hinges of " + chain.source + " (" + text + ")";
  }

  void check_scaled_links(const json& params, const AgentSpec& spec, const std::string& roster,
                          const Chain& chain) {
    if (!params.contains("scaled_links")) return;
    const std::string at = origin(spec, roster, "scaled_links");
    const json& links = params["scaled_links"];
    if (!links.is_array()) fail(at, "expected an array of body names, found " + links.dump());
    for (std::size_t k = 0; k < links.size(); ++k) {
      const std::string element = at + "[" + std::to_string(k) + "]";
      if (!links[k].is_string()) fail(element, "expected a body name, found " + links[k].dump());
      const std::string name = links[k].get<std::string>();
      bool on_chain = false;
      for (const std::string& body : chain.bodies) on_chain = on_chain || body == name;
      if (!on_chain) {
        fail(element, "expected a body carrying one of the " + chain_text(chain, chain.bodies) +
                          ", found '" + name + "'");
      }
    }
  }

  void check_elbow(const json& params, const AgentSpec& spec, const std::string& roster,
                   const Chain& chain) {
    if (!params.contains("elbow_joint")) return;
    const std::string at = origin(spec, roster, "elbow_joint");
    const json& elbow = params["elbow_joint"];
    const int n = static_cast<int>(chain.joints.size());
    if (elbow.is_number_integer()) {
      const long long index = elbow.get<long long>();
      if (index < 1 || index > n) {
        fail(at, "expected a joint number 1.." + std::to_string(n) + ", found " + elbow.dump());
      }
      return;
    }
    if (!elbow.is_string()) fail(at, "expected a joint name, found " + elbow.dump());
    for (const std::string& joint : chain.joints) {
      if (joint == elbow.get<std::string>()) return;
    }
    fail(at, "expected one of the " + chain_text(chain, chain.joints) + ", found " + elbow.dump());
  }

  // Every posture vector in `value` (at JSON path `at`) against the chain; keys the
  // agent's params override (`shadowed`, at the top level only) are not the job's.
  void check_postures(const json& value, const std::string& at, const Chain& chain,
                      const json& shadowed) {
    if (value.is_object()) {
      for (const auto& item : value.items()) {
        if (shadowed.is_object() && shadowed.contains(item.key())) continue;
        const std::string path = at + "." + item.key();
        if (kPostureKeys.count(item.key()) && is_number_array(item.value())) {
          check_length(item.value(), path, chain);
        } else if (kPostureListKeys.count(item.key()) && item.value().is_array()) {
          for (std::size_t k = 0; k < item.value().size(); ++k) {
            if (is_number_array(item.value()[k])) {
              check_length(item.value()[k], path + "[" + std::to_string(k) + "]", chain);
            }
          }
        } else if (item.value().is_structured()) {
          check_postures(item.value(), path, chain, json::object());
        }
      }
    } else if (value.is_array()) {
      for (std::size_t k = 0; k < value.size(); ++k) {
        check_postures(value[k], at + "[" + std::to_string(k) + "]", chain, json::object());
      }
    }
  }

  void check_length(const json& vector, const std::string& path, const Chain& chain) const {
    if (vector.size() != chain.joints.size()) {
      fail(path, "expected " + std::to_string(chain.joints.size()) +
                     " joint angles (one per hinge of " + chain.source + "), found " +
                     std::to_string(vector.size()));
    }
  }

  const Claim& claim_;
  fs::path base_;
  std::map<std::string, Chain> chains_;
};

}  // namespace

void require_models_fit(const Claim& claim) { Checker(claim).check(); }

}  // namespace proofline::claims
