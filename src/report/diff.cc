#include "src/report/diff.h"

#include <map>

namespace proofline::report {
namespace {

using nlohmann::json;

std::string section_of(const std::string& path) {
  auto starts = [&](const char* prefix) { return path.rfind(prefix, 0) == 0; };
  if (starts("/rule")) return "rule";
  if (starts("/report")) return "report";  // presentation: never read by the rule
  if (starts("/study")) return "params";
  if (starts("/rebuilds/") || starts("/skeptics/")) {
    return path.find("/params") != std::string::npos ? "params" : "agents";
  }
  if (path == "/rebuilds" || path == "/skeptics") return "agents";
  return "claim";
}

std::vector<ClaimStatus> statuses_of(const LedgerContents& contents) {
  std::vector<ClaimInput> inputs;
  for (const claims::RegisteredClaim& registered : contents.claims) {
    ClaimInput input;
    input.claim = claims::claim_from_registered(registered, registered.latest());
    input.version = registered.latest().version;
    inputs.push_back(std::move(input));
  }
  return synthesize(inputs, contents.verdicts);
}

std::string job_name(const JobStatus& job) {
  return (job.role == claims::Role::kRebuild ? "rebuilds[" : "skeptics[") +
         std::to_string(job.roster_index) + "] " + job.agent;
}

}  // namespace

std::vector<DocumentChange> diff_documents(const json& from, const json& to) {
  std::vector<DocumentChange> changes;
  for (const json& operation : json::diff(from, to)) {
    DocumentChange change;
    change.op = operation.at("op").get<std::string>();
    change.path = operation.at("path").get<std::string>();
    change.section = section_of(change.path);
    const json::json_pointer pointer(change.path);
    if (change.op != "add" && from.contains(pointer)) change.from = from.at(pointer);
    if (operation.contains("value")) change.to = operation.at("value");
    changes.push_back(std::move(change));
  }
  return changes;
}

LedgerContents prefix_of(const LedgerContents& contents, std::uint64_t size) {
  LedgerContents prefix;
  for (const claims::RegisteredClaim& claim : contents.claims) {
    claims::RegisteredClaim kept{claim.id, {}};
    for (const claims::RegisteredVersion& version : claim.versions) {
      if (version.seq < size) kept.versions.push_back(version);
    }
    if (!kept.versions.empty()) prefix.claims.push_back(std::move(kept));
  }
  for (const RecordedVerdict& verdict : contents.verdicts) {
    if (verdict.seq < size) prefix.verdicts.push_back(verdict);
  }
  return prefix;
}

std::vector<StatusChange> diff_statuses(const LedgerContents& from, const LedgerContents& to) {
  std::map<std::string, ClaimStatus> before;
  for (ClaimStatus& status : statuses_of(from)) before[status.id] = std::move(status);
  std::vector<StatusChange> changes;
  for (const ClaimStatus& after : statuses_of(to)) {
    StatusChange change;
    change.id = after.id;
    change.to = to_string(after.status);
    change.to_version = after.version;
    std::map<std::string, std::string> old_jobs;
    if (auto it = before.find(after.id); it != before.end()) {
      change.from = to_string(it->second.status);
      change.from_version = it->second.version;
      for (const JobStatus& job : it->second.jobs) {
        old_jobs[job_name(job)] = job.verdict ? to_string(job.verdict->record.verdict) : "";
      }
    }
    for (const JobStatus& job : after.jobs) {
      const std::string now = job.verdict ? to_string(job.verdict->record.verdict) : "";
      const std::string name = job_name(job);
      const std::string then = old_jobs.count(name) ? old_jobs[name] : "";
      if (then != now) change.jobs.push_back({name, then, now});
    }
    if (change.from != change.to || change.from_version != change.to_version ||
        !change.jobs.empty()) {
      changes.push_back(std::move(change));
    }
  }
  return changes;
}

json to_json(const DocumentChange& change) {
  return {{"section", change.section},
          {"op", change.op},
          {"path", change.path},
          {"from", change.from},
          {"to", change.to}};
}

json to_json(const StatusChange& change) {
  json jobs = json::array();
  for (const JobChange& job : change.jobs) {
    jobs.push_back({{"job", job.job},
                    {"from", job.from.empty() ? json() : json(job.from)},
                    {"to", job.to.empty() ? json() : json(job.to)}});
  }
  return {{"id", change.id},
          {"from", change.from.empty() ? json() : json(change.from)},
          {"to", change.to},
          {"from_version", change.from_version},
          {"to_version", change.to_version},
          {"jobs", jobs}};
}

}  // namespace proofline::report
