#include "src/orchestrator/slurm_queue.h"

#include <optional>
#include <set>
#include <sstream>
#include <vector>

namespace proofline::orchestrator {
namespace {

std::optional<std::int64_t> whole_number(const std::string& text) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return std::stoll(text);
}

std::vector<std::string> fields_of(const std::string& line, std::size_t count) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (fields.size() + 1 < count && std::getline(in, field, '|')) fields.push_back(field);
  if (std::getline(in, field)) fields.push_back(field);  // the name may hold '|'
  return fields;
}

// "4-9,12" (a "%2" throttle already cut off) → its indices; empty when malformed.
std::vector<int> indices_of(const std::string& ranges) {
  std::vector<int> out;
  std::stringstream in(ranges);
  std::string range;
  while (std::getline(in, range, ',')) {
    const std::size_t dash = range.find('-');
    const auto first = whole_number(range.substr(0, dash));
    const auto last = dash == std::string::npos ? first : whole_number(range.substr(dash + 1));
    if (!first || !last || *last < *first || *last - *first > 10000000) return {};
    for (std::int64_t i = *first; i <= *last; ++i) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace

std::string task_text(const TaskId& task) {
  return std::to_string(task.first) + "_" + std::to_string(task.second);
}

TaskStates parse_squeue(const std::string& text) {
  TaskStates states;
  std::stringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const std::vector<std::string> fields = fields_of(line, 5);
    if (fields.size() != 5) continue;
    const auto array = whole_number(fields[0]);
    const auto index = whole_number(fields[1]);
    if (!array || !index) continue;
    states[{*array, static_cast<int>(*index)}] = TaskState{fields[2], fields[3], fields[4]};
  }
  return states;
}

TaskStates parse_sacct(const std::string& text) {
  TaskStates states;
  std::stringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const std::vector<std::string> fields = fields_of(line, 4);
    if (fields.size() != 4) continue;
    const std::string& id = fields[0];
    const std::size_t underscore = id.find('_');
    if (underscore == std::string::npos) continue;
    const auto array = whole_number(id.substr(0, underscore));
    if (!array) continue;
    std::string rest = id.substr(underscore + 1);
    std::vector<int> indices;
    if (!rest.empty() && rest.front() == '[' && rest.back() == ']') {
      rest = rest.substr(1, rest.size() - 2);
      indices = indices_of(rest.substr(0, rest.find('%')));
    } else if (const auto index = whole_number(rest)) {
      indices.push_back(static_cast<int>(*index));
    }
    const std::string state = fields[1].substr(0, fields[1].find(' '));
    const std::string reason = fields[2] == "None" ? "" : fields[2];
    for (int index : indices) states[{*array, index}] = TaskState{state, reason, fields[3]};
  }
  return states;
}

bool is_active_state(const std::string& state) {
  static const std::set<std::string> active = {
      "PENDING",     "RUNNING",      "CONFIGURING", "COMPLETING", "SUSPENDED", "REQUEUED",
      "REQUEUE_FED", "REQUEUE_HOLD", "RESIZING",    "SIGNALING",  "STAGE_OUT", "STOPPED"};
  return active.count(state) > 0;
}

bool is_node_failure_state(const std::string& state) {
  return state == "NODE_FAIL" || state == "BOOT_FAIL" || state == "PREEMPTED";
}

}  // namespace proofline::orchestrator
