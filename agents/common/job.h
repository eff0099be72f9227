#pragma once
// The job document an agent receives (agents/PROTOCOL.md §3), read once and
// queried by typed accessors that name the offending JSON path in their errors.
//
// Every accessor throws InputError "JOB_FILE: $.params.KEY: expected ..., found ..."
// for a missing or ill-typed value: a job the agent cannot read is an error (exit
// status 2), never a measurement.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/common/json_reader.h"

namespace proofline::agents {

/// The arm's configuration: one angle (rad) per hinge of the job's model, base to
/// frame (registration checks the count against the model, src/claims/model_check.h).
using JointAngles = std::vector<double>;
/// The longest chain a job may name (src/ffsm's kMaxJoints).
inline constexpr std::size_t kMaxJointAngles = 16;

class Job {
 public:
  /// Reads and checks the job file: a JSON object with protocol 1, an object
  /// `params`, a string `model_path` naming a readable file, and an integer `seed`.
  static Job read(const std::string& path);
  /// The same on a parsed document; `origin` names it in errors.
  static Job from_json(const nlohmann::json& document, const std::string& origin);

  const std::string& origin() const { return origin_; }
  const nlohmann::json& document() const { return document_; }
  const nlohmann::json& params() const { return document_.at("params"); }
  const std::string& model_path() const { return model_path_; }
  std::uint32_t seed() const { return seed_; }

  bool has(const std::string& key) const;
  /// params[key] as a string.
  std::string string_param(const std::string& key) const;
  /// params[key] as a string, or `fallback` when absent.
  std::string string_param(const std::string& key, const std::string& fallback) const;
  /// params[key] as a finite number.
  double number_param(const std::string& key) const;
  /// params[key] as a positive integer, or `fallback` when absent.
  int positive_int_param(const std::string& key, int fallback) const;
  /// params[key] as a non-empty array of finite numbers.
  std::vector<double> number_list_param(const std::string& key) const;
  /// params[key] as a non-empty array of strings.
  std::vector<std::string> string_list_param(const std::string& key) const;
  /// params[key] as a non-empty array of positive finite numbers (an α grid, masses).
  std::vector<double> positive_list_param(const std::string& key) const;
  /// params[key] as exactly six finite numbers (rad).
  JointAngles joint_angles_param(const std::string& key) const;
  /// A standoff object {"q_ref": [6 angles]} at params[key].
  JointAngles standoff_param(const std::string& key) const;
  /// The list of standoff objects at params[key].
  std::vector<JointAngles> standoff_list_param(const std::string& key) const;

  /// The standoff object {"q_ref": [6 angles]} at `value`; errors name its whole path.
  static JointAngles standoff_from_json(const JsonReader& value);
  /// Exactly six finite numbers (rad) at `value`.
  static JointAngles joint_angles_from_json(const JsonReader& value);

  /// A reader on the whole document, and on params[key] (which must be there).
  JsonReader root() const;
  JsonReader param(const std::string& key) const;
  /// The JSON path of params[key], there or not ("$.params.KEY").
  JsonPath param_path(const std::string& key) const;
  /// Throws InputError "ORIGIN: $.params.KEY: MESSAGE" (KEY need not be there).
  [[noreturn]] void fail_param(const std::string& key, const std::string& message) const;

 private:
  std::string origin_;
  nlohmann::json document_;
  std::string model_path_;
  std::uint32_t seed_ = 0;
};

/// The mass laws an agent accepts by name ("fixed", "linear", "cubic"); an unknown
/// name is an InputError naming `path`.
void check_mass_law_name(const std::string& name, const std::string& origin, const JsonPath& path);

/// The legs of the CoM-cancellation study.
enum class Leg { kFixedBend, kFixedStandoff };
/// "fixed-bend" or "fixed-standoff"; anything else is an InputError naming `path`.
Leg parse_leg(const std::string& name, const std::string& origin, const JsonPath& path);
const char* leg_name(Leg leg);

}  // namespace proofline::agents
