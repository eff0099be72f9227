#include "src/report/synthesis.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "src/common/parallel_for.h"
#include "src/report/independence.h"

namespace proofline::report {
namespace {

using claims::ClaimState;
using claims::Role;
using claims::Verdict;
using claims::VerdictRecord;

std::string label(Role role, int index) {
  return (role == Role::kRebuild ? "rebuilds[" : "skeptics[") + std::to_string(index) + "]";
}

std::string short_hash(const std::string& hash) {
  return hash.empty() ? std::string("(none)") : hash.substr(0, 12);
}

// Why a skeptic's record refutes the rebuild consensus (empty: it does not).
std::vector<std::string> refutations_of(const VerdictRecord& record,
                                        const std::optional<Verdict>& consensus) {
  std::vector<std::string> why;
  const std::optional<Verdict> opposite =
      consensus ? claims::opposite_of(*consensus) : std::nullopt;
  if (opposite && record.verdict == opposite) {
    why.push_back(std::string("its own metrics give ") + to_string(*opposite) +
                  " against the rebuilds' " + to_string(*consensus));
  }
  if (record.refutes_if.value_or(false)) {
    why.push_back("its refutes_if holds");
  }
  for (const claims::VariantRecord& variant : record.variants) {
    if (opposite && variant.verdict == *opposite) {
      why.push_back("variant \"" + variant.label + "\" gives " + to_string(*opposite) +
                    " against the " + "rebuilds' " + to_string(*consensus));
    }
    if (variant.refutes_if.value_or(false)) {
      why.push_back("its refutes_if holds on variant \"" + variant.label + "\"");
    }
  }
  for (const claims::CheckRecord& check : record.checks) {
    if (!check.passed) why.push_back("check \"" + check.name + "\" failed");
  }
  return why;
}

class Synthesis {
 public:
  Synthesis(const std::vector<ClaimInput>& claims, const std::vector<RecordedVerdict>& verdicts)
      : claims_(claims) {
    for (const RecordedVerdict& verdict : verdicts) by_claim_[verdict.claim_id].push_back(&verdict);
  }
  // Owning the verdicts, each job's newest one is moved into its JobStatus, not copied.
  Synthesis(const std::vector<ClaimInput>& claims, std::vector<RecordedVerdict>&& verdicts)
      : claims_(claims), owned_(std::move(verdicts)), consume_(true) {
    for (const RecordedVerdict& verdict : owned_) by_claim_[verdict.claim_id].push_back(&verdict);
  }

  std::vector<ClaimStatus> run() {
    // Each claim is judged on its own, on every core, into its own slot.
    std::vector<ClaimStatus> statuses(claims_.size());
    parallel_for(0, claims_.size(), thread_count(0),
                 [&](std::size_t i) { statuses[i] = judge(claims_[i]); });
    for (std::size_t i = 0; i < statuses.size(); ++i) index_[statuses[i].id] = i;
    for (ClaimStatus& status : statuses) judge_ancestors(status, statuses);
    for (ClaimStatus& status : statuses) judge_mechanism(status, statuses);
    return statuses;
  }

 private:
  ClaimStatus judge(const ClaimInput& input) {
    const claims::Claim& claim = input.claim;
    ClaimStatus status;
    status.id = claim.id;
    status.version = input.version;
    status.rebuilds.total = static_cast<int>(claim.rebuilds.size());
    status.skeptics.total = static_cast<int>(claim.skeptics.size());

    // Before collect_jobs, which may move the newest verdicts out of by_claim_.
    static const std::vector<const RecordedVerdict*> kNone;
    const auto verdicts = by_claim_.find(claim.id);
    status.prior = prior_knowledge_status(claim.prior_knowledge, input.rule_frozen,
                                          verdicts == by_claim_.end() ? kNone : verdicts->second);

    collect_jobs(input, status);
    check_disk(input, status);
    check_agent_identities(input, status);

    bool incomplete = false;
    bool contested = false;
    std::map<Verdict, int> counts;
    for (JobStatus& job : status.jobs) {
      const std::string name = label(job.role, job.roster_index) + " (" + job.agent + ")";
      if (!job.verdict) {
        incomplete = true;
        status.reasons.push_back(name + " has no verdict");
        continue;
      }
      const VerdictRecord& record = job.verdict->record;
      if (record.verdict == Verdict::kError || !record.verdict) {
        incomplete = true;
        status.reasons.push_back(name + " failed: " + record.reason);
        continue;
      }
      if (job.role != Role::kRebuild) continue;
      ++counts[*record.verdict];
      if (record.within_resolution.is_object()) {
        status.within_resolution.push_back(label(job.role, job.roster_index));
        status.reasons.push_back(name + " is not decisive: " + record.reason);
      }
      for (const claims::CheckRecord& check : record.checks) {
        if (!check.passed) {
          contested = true;
          status.reasons.push_back(name + " check \"" + check.name + "\" failed");
        }
      }
    }

    const int confirmed = counts[Verdict::kConfirmed];
    const int broken = counts[Verdict::kBroken];
    const int inconclusive = counts[Verdict::kInconclusive];
    std::optional<Verdict> consensus;  // the common decisive or inconclusive verdict, if no split
    if (confirmed > 0 && broken > 0) {
      contested = true;
      status.reasons.push_back("rebuilds disagree: " + std::to_string(confirmed) + " CONFIRMED, " +
                               std::to_string(broken) + " BROKEN");
      if (confirmed != broken) {
        status.rebuilds.verdict = confirmed > broken ? Verdict::kConfirmed : Verdict::kBroken;
      } else {
        status.rebuilds.split = true;
      }
      status.rebuilds.agree = std::max(confirmed, broken);
    } else {
      const int decisive = std::max(confirmed, broken);
      // A decisive verdict wins a tie with INCONCLUSIVE: they do not contradict it.
      if (decisive > 0 && decisive >= inconclusive) {
        consensus = confirmed > 0 ? Verdict::kConfirmed : Verdict::kBroken;
      } else if (inconclusive > 0) {
        consensus = Verdict::kInconclusive;
      }
      status.rebuilds.verdict = consensus;
      status.rebuilds.agree = consensus ? counts[*consensus] : 0;
    }

    for (JobStatus& job : status.jobs) {
      if (job.role != Role::kSkeptic || !job.verdict ||
          job.verdict->record.verdict == Verdict::kError) {
        continue;
      }
      job.refutations = refutations_of(job.verdict->record, consensus);
      job.refutes = !job.refutations.empty();
      if (job.refutes) {
        ++status.skeptics.refuted;
        contested = true;
        for (const std::string& why : job.refutations) {
          status.reasons.push_back(label(job.role, job.roster_index) + " (" + job.agent +
                                   ") refutes: " + why);
        }
      }
    }

    if (incomplete) {
      status.status = ClaimState::kIncomplete;
    } else if (contested) {
      status.status = ClaimState::kContested;
    } else if (consensus && status.rebuilds.agree >= claim.quorum) {
      status.status = claims::claim_state_of(*consensus);
      status.reasons.push_back(std::to_string(status.rebuilds.agree) + " of " +
                               std::to_string(status.rebuilds.total) + " rebuilds give " +
                               to_string(*consensus) + " (quorum " + std::to_string(claim.quorum) +
                               ")");
    } else {
      status.status = ClaimState::kInconclusive;
      status.reasons.push_back("only " + std::to_string(status.rebuilds.agree) + " of " +
                               std::to_string(status.rebuilds.total) +
                               " rebuilds agree; the quorum is " + std::to_string(claim.quorum));
    }
    status.holds = status.status == ClaimState::kConfirmed;
    status.stale = !status.stale_reasons.empty();
    return status;
  }

  // The status of each claim named in explained_by: shown, never folded into this one.
  void judge_mechanism(ClaimStatus& status, const std::vector<ClaimStatus>& statuses) {
    const claims::Claim& claim = claims_[index_.at(status.id)].claim;
    for (const std::string& id : claim.explained_by) {
      ClaimStatus::Mechanism mechanism{id, std::nullopt};
      if (const auto it = index_.find(id); it != index_.end()) {
        mechanism.status = statuses[it->second].status;
      }
      status.mechanism.push_back(std::move(mechanism));
    }
  }

  // The newest verdict of each job of the latest version; staleness of each job.
  void collect_jobs(const ClaimInput& input, ClaimStatus& status) {
    const claims::Claim& claim = input.claim;
    std::map<std::pair<Role, int>, const RecordedVerdict*> newest;
    std::set<int> older_versions;
    if (auto it = by_claim_.find(claim.id); it != by_claim_.end()) {
      for (const RecordedVerdict* verdict : it->second) {
        const VerdictRecord& record = verdict->record;
        if (record.claim_version != input.version || record.claim_hash != claim.hash) {
          if (record.claim_version < input.version) older_versions.insert(record.claim_version);
          continue;
        }
        const std::size_t size =
            record.role == Role::kRebuild ? claim.rebuilds.size() : claim.skeptics.size();
        if (record.roster_index < 0 || static_cast<std::size_t>(record.roster_index) >= size) {
          continue;
        }
        const auto key = std::make_pair(record.role, record.roster_index);
        auto [slot, inserted] = newest.try_emplace(key, verdict);
        if (!inserted && verdict->seq > slot->second->seq) slot->second = verdict;
      }
    }

    bool missing = false;
    status.jobs.reserve(claim.rebuilds.size() + claim.skeptics.size());
    auto add = [&](Role role, const std::vector<claims::AgentSpec>& roster) {
      for (std::size_t i = 0; i < roster.size(); ++i) {
        JobStatus job;
        job.role = role;
        job.roster_index = static_cast<int>(i);
        job.agent = roster[i].agent;
        const std::string name = label(role, job.roster_index) + " (" + job.agent + ")";
        if (auto it = newest.find({role, job.roster_index}); it != newest.end()) {
          // Each verdict is the newest of one job at most, and no other claim's judge
          // reads it; owned ones (owned_ is not const) are moved.
          if (consume_) {
            job.verdict = std::move(*const_cast<RecordedVerdict*>(it->second));
          } else {
            job.verdict = *it->second;
          }
          check_inputs(input, job, name, status);
        } else {
          missing = true;
          status.stale_reasons.push_back(name + " has no verdict for version " +
                                         std::to_string(input.version));
        }
        status.jobs.push_back(std::move(job));
      }
    };
    add(Role::kRebuild, claim.rebuilds);
    add(Role::kSkeptic, claim.skeptics);

    if (missing && !older_versions.empty()) {
      std::string versions;
      for (int v : older_versions) versions += (versions.empty() ? "" : ", ") + std::to_string(v);
      status.stale_reasons.push_back("verdicts were computed under version " + versions +
                                     "; the claim is now at version " +
                                     std::to_string(input.version));
    }
  }

  // A verdict whose recorded inputs differ from what the job would run now.
  static void check_inputs(const ClaimInput& input, const JobStatus& job, const std::string& name,
                           ClaimStatus& status) {
    const claims::Job* planned = nullptr;
    for (const claims::Job& candidate : input.planned) {
      if (candidate.role == job.role && candidate.roster_index == job.roster_index) {
        planned = &candidate;
      }
    }
    if (!planned) return;
    const VerdictRecord& record = job.verdict->record;
    if (!planned->problem.empty()) {
      status.stale_reasons.push_back(name + " cannot be planned now: " + planned->problem);
      return;
    }
    bool explained = false;
    if (planned->agent_sha256 != record.provenance.agent_sha256) {
      status.stale_reasons.push_back(name + " agent binary changed since its verdict (sha256 " +
                                     short_hash(record.provenance.agent_sha256) + " -> " +
                                     short_hash(planned->agent_sha256) + ")");
      explained = true;
    }
    const bool model_known = !planned->model_sha256.empty();
    if (model_known && planned->model_sha256 != record.provenance.model_sha256) {
      status.stale_reasons.push_back(name + " model changed since its verdict (sha256 " +
                                     short_hash(record.provenance.model_sha256) + " -> " +
                                     short_hash(planned->model_sha256) + ")");
      explained = true;
    }
    if (planned->params != record.params) {
      status.stale_reasons.push_back(name + " params changed since its verdict");
      explained = true;
    }
    // A claim with no study has no model (and no model hash) but still an inputs key.
    if (!explained && !planned->inputs_key.empty() && planned->inputs_key != record.inputs_key) {
      std::string declared;  // the extra inputs are the usual cause when there are any
      if (planned->extra_inputs.is_object()) {
        for (const auto& item : planned->extra_inputs.items()) {
          declared += (declared.empty() ? "" : ", ") + item.key();
        }
      }
      status.stale_reasons.push_back(
          name + " inputs changed since its verdict (" +
          (declared.empty() ? std::string() : "declared inputs " + declared + "; ") +
          "inputs_key " + short_hash(record.inputs_key) + " -> " + short_hash(planned->inputs_key) +
          ")");
    }
  }

  static void check_disk(const ClaimInput& input, ClaimStatus& status) {
    const std::string& path = input.claim.source_path;
    if (!input.disk_problem.empty()) {
      status.stale_reasons.push_back("claim file " + path + " no longer holds a valid claim (" +
                                     input.disk_problem + ")");
    } else if (!input.disk_hash.empty() && input.disk_hash != input.claim.hash) {
      status.stale_reasons.push_back("claim file " + path + " differs from registered version " +
                                     std::to_string(input.version) + " (run `proofline amend " +
                                     path + " --reason TEXT`)");
    }
  }

  // A moved, changed or missing agent, or one whose identity was never recorded, is
  // stale until `proofline amend` records what it is now.
  static void check_agent_identities(const ClaimInput& input, ClaimStatus& status) {
    if (!input.check_agents) return;
    status.agents = claims::check_agents(input.registered_agents, input.planned);
    const std::string remedy =
        "run `proofline amend " + input.claim.source_path + " --reason TEXT` to re-record it";
    for (const claims::AgentCheck& check : status.agents) {
      const std::string name = check.label + " (" + check.agent + ")";
      if (check.stale()) {
        status.stale_agent = true;
        status.stale_reasons.push_back(name + " agent STALE (" + claims::to_string(check.state) +
                                       " since registration): " + check.comparison() + "; " +
                                       remedy);
      } else if (check.state == claims::AgentState::kNotRecorded) {
        status.stale_reasons.push_back(name + " agent " + check.comparison() + "; " + remedy);
      }
    }
  }

  void judge_ancestors(ClaimStatus& status, std::vector<ClaimStatus>& statuses) {
    const claims::Claim& claim = claims_[index_.at(status.id)].claim;
    for (const std::string& id : claim.depends_on) {
      auto it = index_.find(id);
      if (it == index_.end()) {
        status.unknown_ancestors.push_back(id);
        status.ancestors_hold = false;
        continue;
      }
      std::set<std::string> visiting{status.id};
      if (!holds_with_ancestors(id, statuses, visiting)) {
        status.failing_ancestors.push_back(id);
        status.ancestors_hold = false;
      }
    }
  }

  // A cycle cannot hold: no claim in it can be established first.
  bool holds_with_ancestors(const std::string& id, const std::vector<ClaimStatus>& statuses,
                            std::set<std::string>& visiting) {
    auto it = index_.find(id);
    if (it == index_.end()) return false;
    if (!visiting.insert(id).second) return false;
    bool holds = statuses[it->second].holds;
    for (const std::string& parent : claims_[it->second].claim.depends_on) {
      if (!holds) break;
      holds = holds_with_ancestors(parent, statuses, visiting);
    }
    visiting.erase(id);
    return holds;
  }

  const std::vector<ClaimInput>& claims_;
  std::vector<RecordedVerdict> owned_;
  bool consume_ = false;
  std::map<std::string, std::vector<const RecordedVerdict*>> by_claim_;
  std::map<std::string, std::size_t> index_;
};

}  // namespace

std::vector<ClaimStatus> synthesize(const std::vector<ClaimInput>& claims,
                                    const std::vector<RecordedVerdict>& verdicts) {
  return Synthesis(claims, verdicts).run();
}

std::vector<ClaimStatus> synthesize(const std::vector<ClaimInput>& claims,
                                    std::vector<RecordedVerdict>&& verdicts) {
  return Synthesis(claims, std::move(verdicts)).run();
}

std::string ClaimStatus::mechanism_text() const {
  if (mechanism.empty()) return "";
  std::string text = "stated mechanism: ";
  for (std::size_t i = 0; i < mechanism.size(); ++i) {
    text += (i ? ", " : "") +
            (mechanism[i].status ? std::string(claims::to_string(*mechanism[i].status))
                                 : std::string("NOT REGISTERED")) +
            " (" + mechanism[i].id + ")";
  }
  return text;
}

std::string ClaimStatus::Rebuilds::verdict_name() const {
  if (split) return "SPLIT";
  return claims::to_string(verdict);
}

nlohmann::json status_json(const ClaimStatus& status) {
  nlohmann::json rebuild_verdict = nullptr;
  if (status.rebuilds.split || status.rebuilds.verdict) {
    rebuild_verdict = status.rebuilds.verdict_name();
  }
  nlohmann::json agents = nlohmann::json::array();
  for (const claims::AgentCheck& check : status.agents) agents.push_back(check.to_json());
  nlohmann::json mechanism = nlohmann::json::array();
  for (const ClaimStatus::Mechanism& m : status.mechanism) {
    mechanism.push_back(
        {{"id", m.id},
         {"status", m.status ? nlohmann::json(claims::to_string(*m.status)) : nlohmann::json()}});
  }
  return {{"id", status.id},
          {"status", status.status},
          {"version", status.version},
          {"rebuilds",
           {{"verdict", rebuild_verdict},
            {"agree", status.rebuilds.agree},
            {"total", status.rebuilds.total}}},
          {"skeptics", {{"refuted", status.skeptics.refuted}, {"total", status.skeptics.total}}},
          {"stale", status.stale},
          {"stale_reasons", status.stale_reasons},
          {"reasons", status.reasons},
          {"ancestors",
           {{"hold", status.ancestors_hold},
            {"unknown", status.unknown_ancestors},
            {"failing", status.failing_ancestors}}},
          {"stale_agent", status.stale_agent},
          {"agents", agents},
          {"mechanism", mechanism},
          {"mechanism_text", status.mechanism_text()},
          {"prior_knowledge", prior_knowledge_json(status.prior)},
          {"within_resolution", status.within_resolution},
          {"independence", independence_json(independence_of(status.jobs))}};
}

}  // namespace proofline::report
