#include "agents/common/job.h"

#include <fstream>
#include <limits>

#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/common/json_reader.h"

namespace proofline::agents {

Job Job::read(const std::string& path) { return from_json(read_json_file(path), path); }

Job Job::from_json(const nlohmann::json& document, const std::string& origin) {
  Job job;
  job.origin_ = origin;
  job.document_ = document;
  const JsonReader root = job.root();
  root.expect_object("a job document (a JSON object)");
  if (root.require<std::int64_t>("protocol", "the protocol version 1") != 1) {
    root.at("protocol")
        .fail("expected the protocol version 1, found " + root.at("protocol").json().dump());
  }
  root.at("params").expect_object();
  const JsonReader model = root.at("model_path");
  job.model_path_ = model.get<std::string>("the path of the robot model");
  if (job.model_path_.empty()) model.fail("expected the path of the robot model, found \"\"");
  if (!std::ifstream(job.model_path_, std::ios::binary)) {
    model.fail("cannot read the model file " + job.model_path_);
  }
  const JsonReader seed = root.at("seed");
  const std::string seed_range = "an integer in [0, 2^32)";
  const std::int64_t seed_value = seed.get<std::int64_t>(seed_range);
  if (seed_value < 0 || seed_value > std::numeric_limits<std::uint32_t>::max()) {
    seed.fail("expected " + seed_range + ", found " + std::to_string(seed_value));
  }
  job.seed_ = static_cast<std::uint32_t>(seed_value);
  return job;
}

JsonReader Job::root() const { return JsonReader(document_, origin_); }

JsonReader Job::param(const std::string& key) const { return root().at("params").at(key); }

JsonPath Job::param_path(const std::string& key) const { return JsonPath().key("params").key(key); }

void Job::fail_param(const std::string& key, const std::string& message) const {
  fail_at(origin_, param_path(key), message);
}

bool Job::has(const std::string& key) const { return params().contains(key); }

std::string Job::string_param(const std::string& key) const {
  return param(key).get<std::string>();
}

std::string Job::string_param(const std::string& key, const std::string& fallback) const {
  return has(key) ? string_param(key) : fallback;
}

double Job::number_param(const std::string& key) const { return param(key).get<double>(); }

int Job::positive_int_param(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  const JsonReader value = param(key);
  const std::string expected = "a positive integer";
  const std::int64_t number = value.get<std::int64_t>(expected);
  if (number <= 0 || number > std::numeric_limits<int>::max()) {
    value.fail("expected " + expected + ", found " + std::to_string(number));
  }
  return static_cast<int>(number);
}

namespace {

// The non-empty array at `value`; `expected` names it ("a non-empty array of numbers").
const JsonReader& non_empty_array(const JsonReader& value, const std::string& expected) {
  if (!value.json().is_array() || value.size() == 0) value.fail_expected(expected);
  return value;
}

}  // namespace

std::vector<double> Job::number_list_param(const std::string& key) const {
  const JsonReader value = non_empty_array(param(key), "a non-empty array of numbers");
  std::vector<double> numbers;
  for (std::size_t i = 0; i < value.size(); ++i) numbers.push_back(value[i].get<double>());
  return numbers;
}

std::vector<double> Job::positive_list_param(const std::string& key) const {
  std::vector<double> numbers = number_list_param(key);
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    if (!(numbers[i] > 0.0)) param(key)[i].fail_expected("a positive number");
  }
  return numbers;
}

std::vector<std::string> Job::string_list_param(const std::string& key) const {
  const JsonReader value = non_empty_array(param(key), "a non-empty array of strings");
  std::vector<std::string> strings;
  for (std::size_t i = 0; i < value.size(); ++i) strings.push_back(value[i].get<std::string>());
  return strings;
}

JointAngles Job::joint_angles_from_json(const JsonReader& value) {
  if (!value.json().is_array() || value.size() < 1 || value.size() > kMaxJointAngles) {
    value.fail_expected("an array of 1 to " + std::to_string(kMaxJointAngles) +
                        " joint angles (one per hinge)");
  }
  JointAngles q(value.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = value[i].get<double>();
  return q;
}

JointAngles Job::joint_angles_param(const std::string& key) const {
  return joint_angles_from_json(param(key));
}

JointAngles Job::standoff_from_json(const JsonReader& value) {
  value.expect_object("a standoff object {\"q_ref\": [n angles]}");
  return joint_angles_from_json(value.at("q_ref"));
}

JointAngles Job::standoff_param(const std::string& key) const {
  return standoff_from_json(param(key));
}

std::vector<JointAngles> Job::standoff_list_param(const std::string& key) const {
  const JsonReader value = non_empty_array(param(key), "a non-empty array of standoff objects");
  std::vector<JointAngles> standoffs;
  for (std::size_t i = 0; i < value.size(); ++i) standoffs.push_back(standoff_from_json(value[i]));
  return standoffs;
}

void check_mass_law_name(const std::string& name, const std::string& origin, const JsonPath& path) {
  if (name != "fixed" && name != "linear" && name != "cubic") {
    fail_at(origin, path,
            "expected a mass law (\"fixed\", \"linear\" or \"cubic\"), found \"" + name + "\"");
  }
}

Leg parse_leg(const std::string& name, const std::string& origin, const JsonPath& path) {
  if (name == "fixed-bend") return Leg::kFixedBend;
  if (name == "fixed-standoff") return Leg::kFixedStandoff;
  fail_at(origin, path,
          "expected a leg (\"fixed-bend\" or \"fixed-standoff\"), found \"" + name + "\"");
}

const char* leg_name(Leg leg) { return leg == Leg::kFixedBend ? "fixed-bend" : "fixed-standoff"; }

}  // namespace proofline::agents
