#include "agents/common/job.h"

#include <cmath>
#include <fstream>
#include <limits>

#include "src/common/input_error.h"
#include "src/common/json_file.h"

namespace proofline::agents {
namespace {

std::string param_path(const std::string& key) { return "$.params." + key; }

bool is_finite_number(const nlohmann::json& value) {
  return value.is_number() && std::isfinite(value.get<double>());
}

}  // namespace

Job Job::read(const std::string& path) { return from_json(read_json_file(path), path); }

Job Job::from_json(const nlohmann::json& document, const std::string& origin) {
  Job job;
  job.origin_ = origin;
  job.document_ = document;
  if (!document.is_object()) job.fail("$", "a job document (a JSON object)", &document);
  const auto protocol = document.find("protocol");
  if (protocol == document.end()) job.fail("$.protocol", "the protocol version 1", nullptr);
  if (!protocol->is_number_integer() || protocol->get<long long>() != 1) {
    job.fail("$.protocol", "the protocol version 1", &*protocol);
  }
  const auto params = document.find("params");
  if (params == document.end() || !params->is_object()) {
    job.fail("$.params", "an object", params == document.end() ? nullptr : &*params);
  }
  const auto model = document.find("model_path");
  if (model == document.end() || !model->is_string() || model->get<std::string>().empty()) {
    job.fail("$.model_path", "the path of the robot model",
             model == document.end() ? nullptr : &*model);
  }
  job.model_path_ = model->get<std::string>();
  if (!std::ifstream(job.model_path_, std::ios::binary)) {
    throw InputError(origin + ": $.model_path: cannot read the model file " + job.model_path_);
  }
  const auto seed = document.find("seed");
  if (seed == document.end() || !seed->is_number_unsigned() ||
      seed->get<unsigned long long>() > std::numeric_limits<std::uint32_t>::max()) {
    job.fail("$.seed", "an integer in [0, 2^32)", seed == document.end() ? nullptr : &*seed);
  }
  job.seed_ = static_cast<std::uint32_t>(seed->get<unsigned long long>());
  return job;
}

void Job::fail(const std::string& path, const std::string& expected,
               const nlohmann::json* found) const {
  const std::string what = found == nullptr ? "nothing" : json_type_phrase(*found);
  throw InputError(origin_ + ": " + path + ": expected " + expected + ", found " + what);
}

bool Job::has(const std::string& key) const { return params().contains(key); }

const nlohmann::json& Job::required(const std::string& key) const {
  const auto it = params().find(key);
  if (it == params().end()) {
    throw InputError(origin_ + ": " + param_path(key) + ": expected a value, found nothing");
  }
  return *it;
}

std::string Job::string_param(const std::string& key) const {
  const nlohmann::json& value = required(key);
  if (!value.is_string()) fail(param_path(key), "a string", &value);
  return value.get<std::string>();
}

std::string Job::string_param(const std::string& key, const std::string& fallback) const {
  return has(key) ? string_param(key) : fallback;
}

double Job::number_param(const std::string& key) const {
  const nlohmann::json& value = required(key);
  if (!is_finite_number(value)) fail(param_path(key), "a finite number", &value);
  return value.get<double>();
}

int Job::positive_int_param(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  const nlohmann::json& value = required(key);
  if (!value.is_number_integer() || value.get<long long>() <= 0 ||
      value.get<long long>() > std::numeric_limits<int>::max()) {
    fail(param_path(key), "a positive integer", &value);
  }
  return static_cast<int>(value.get<long long>());
}

std::vector<double> Job::number_list_param(const std::string& key) const {
  const nlohmann::json& value = required(key);
  if (!value.is_array() || value.empty()) {
    fail(param_path(key), "a non-empty array of numbers", &value);
  }
  std::vector<double> numbers;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!is_finite_number(value[i])) {
      fail(param_path(key) + "[" + std::to_string(i) + "]", "a finite number", &value[i]);
    }
    numbers.push_back(value[i].get<double>());
  }
  return numbers;
}

std::vector<double> Job::positive_list_param(const std::string& key) const {
  std::vector<double> numbers = number_list_param(key);
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    if (!(numbers[i] > 0.0)) {
      fail(param_path(key) + "[" + std::to_string(i) + "]", "a positive number",
           &params().at(key)[i]);
    }
  }
  return numbers;
}

std::vector<std::string> Job::string_list_param(const std::string& key) const {
  const nlohmann::json& value = required(key);
  if (!value.is_array() || value.empty()) {
    fail(param_path(key), "a non-empty array of strings", &value);
  }
  std::vector<std::string> strings;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_string()) {
      fail(param_path(key) + "[" + std::to_string(i) + "]", "a string", &value[i]);
    }
    strings.push_back(value[i].get<std::string>());
  }
  return strings;
}

JointAngles Job::joint_angles_param(const std::string& key) const {
  const nlohmann::json& value = required(key);
  if (!value.is_array() || value.size() != 6) {
    fail(param_path(key), "an array of 6 joint angles", &value);
  }
  JointAngles q{};
  for (std::size_t i = 0; i < 6; ++i) {
    if (!is_finite_number(value[i])) {
      fail(param_path(key) + "[" + std::to_string(i) + "]", "a finite number", &value[i]);
    }
    q[i] = value[i].get<double>();
  }
  return q;
}

JointAngles Job::standoff_from_json(const nlohmann::json& value, const std::string& origin,
                                    const std::string& path) {
  auto fail_here = [&](const std::string& where, const std::string& expected,
                       const nlohmann::json& found) {
    throw InputError(origin + ": " + where + ": expected " + expected + ", found " +
                     json_type_phrase(found));
  };
  if (!value.is_object()) fail_here(path, "a standoff object {\"q_ref\": [6 angles]}", value);
  const auto q_ref = value.find("q_ref");
  if (q_ref == value.end()) {
    throw InputError(origin + ": " + path + ".q_ref: expected 6 joint angles, found nothing");
  }
  if (!q_ref->is_array() || q_ref->size() != 6) {
    fail_here(path + ".q_ref", "an array of 6 joint angles", *q_ref);
  }
  JointAngles q{};
  for (std::size_t i = 0; i < 6; ++i) {
    if (!is_finite_number((*q_ref)[i])) {
      fail_here(path + ".q_ref[" + std::to_string(i) + "]", "a finite number", (*q_ref)[i]);
    }
    q[i] = (*q_ref)[i].get<double>();
  }
  return q;
}

JointAngles Job::standoff_param(const std::string& key) const {
  return standoff_from_json(required(key), origin_, param_path(key));
}

std::vector<JointAngles> Job::standoff_list_param(const std::string& key) const {
  const nlohmann::json& value = required(key);
  if (!value.is_array() || value.empty()) {
    fail(param_path(key), "a non-empty array of standoff objects", &value);
  }
  std::vector<JointAngles> standoffs;
  for (std::size_t i = 0; i < value.size(); ++i) {
    standoffs.push_back(
        standoff_from_json(value[i], origin_, param_path(key) + "[" + std::to_string(i) + "]"));
  }
  return standoffs;
}

void check_mass_law_name(const std::string& name, const std::string& origin,
                         const std::string& path) {
  if (name != "fixed" && name != "linear" && name != "cubic") {
    throw InputError(origin + ": " + path +
                     ": expected a mass law (\"fixed\", \"linear\" or \"cubic\"), found \"" + name +
                     "\"");
  }
}

Leg parse_leg(const std::string& name, const std::string& origin, const std::string& path) {
  if (name == "fixed-bend") return Leg::kFixedBend;
  if (name == "fixed-standoff") return Leg::kFixedStandoff;
  throw InputError(origin + ": " + path +
                   ": expected a leg (\"fixed-bend\" or \"fixed-standoff\"), found \"" + name +
                   "\"");
}

const char* leg_name(Leg leg) { return leg == Leg::kFixedBend ? "fixed-bend" : "fixed-standoff"; }

}  // namespace proofline::agents
