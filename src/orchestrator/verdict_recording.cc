#include "src/orchestrator/verdict_recording.h"

#include <limits>
#include <optional>
#include <vector>

#include "src/common/canonical_json.h"
#include "src/common/parallel_for.h"
#include "src/ledger/status_error.h"
#include "src/orchestrator/runner.h"

namespace proofline::orchestrator {

using nlohmann::json;

JudgeContext judge_context(const claims::Claim& claim, const claims::Job& job) {
  JudgeContext context;
  context.rule = &claim.compiled->rule;
  context.declared = &claim.metrics;
  if (job.role == claims::Role::kSkeptic) {
    context.refutes_if = claim.compiled->refutes_if_of(job.roster_index);
  }
  return context;
}

namespace {

// One verdict entry's part of its claim's PriorVerdicts (entries in ledger order).
// `job_verdicts_only`: a verdict without an inputs_key belongs to no job and is left
// out, as the claim index leaves it out.
// The three top-level fields a prior needs, read by nlohmann's SAX parser without
// building the document (at 10^4 verdicts the parse was most of a run's reading).
// complete() only when the payload is an object holding each of them once with the
// expected type; anything else is decided by the full parse, as before.
class PriorFields : public json::json_sax_t {
 public:
  bool complete() const { return claim_version_ && inputs_key_ && verdict_ && !odd_; }
  int claim_version() const { return *claim_version_; }
  const std::string& inputs_key() const { return *inputs_key_; }
  const std::string& verdict() const { return *verdict_; }

  bool null() override { return other(); }
  bool boolean(bool) override { return other(); }
  bool number_integer(number_integer_t value) override { return integer(value); }
  bool number_unsigned(number_unsigned_t value) override {
    if (value > static_cast<number_unsigned_t>(std::numeric_limits<int>::max())) return other();
    return integer(static_cast<number_integer_t>(value));
  }
  bool number_float(number_float_t, const string_t&) override { return other(); }
  bool string(string_t& value) override {
    if (depth_ == 1 && field_ == Field::kInputsKey) return take(inputs_key_, std::move(value));
    if (depth_ == 1 && field_ == Field::kVerdict) return take(verdict_, std::move(value));
    return other();
  }
  bool binary(binary_t&) override { return other(); }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t& name) override {
    if (depth_ == 1) {
      field_ = name == "claim_version" ? Field::kClaimVersion
               : name == "inputs_key"  ? Field::kInputsKey
               : name == "verdict"     ? Field::kVerdict
                                       : Field::kNone;
    }
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    odd_ = true;
    return false;
  }

 private:
  enum class Field { kNone, kClaimVersion, kInputsKey, kVerdict };
  template <typename T>
  bool take(std::optional<T>& slot, T value) {
    if (slot) odd_ = true;  // a repeated key: the full parse decides
    slot = std::move(value);
    field_ = Field::kNone;
    return true;
  }
  bool integer(number_integer_t value) {
    if (depth_ == 1 && field_ == Field::kClaimVersion && value >= std::numeric_limits<int>::min() &&
        value <= std::numeric_limits<int>::max()) {
      return take(claim_version_, static_cast<int>(value));
    }
    return other();
  }
  // A value of another type, or one of the three where it is not expected.
  bool other() {
    if (depth_ == 0 || (depth_ == 1 && field_ != Field::kNone)) odd_ = true;
    if (depth_ == 1) field_ = Field::kNone;
    return true;
  }
  bool open() {
    if (depth_ == 0 && top_level_seen_) odd_ = true;
    if (depth_ == 1 && field_ != Field::kNone) odd_ = true;
    if (depth_ == 1) field_ = Field::kNone;
    top_level_seen_ = true;
    ++depth_;
    return true;
  }
  bool close() {
    --depth_;
    return true;
  }
  std::size_t depth_ = 0;
  bool top_level_seen_ = false;
  Field field_ = Field::kNone;
  bool odd_ = false;
  std::optional<int> claim_version_;
  std::optional<std::string> inputs_key_;
  std::optional<std::string> verdict_;
};

void add_prior(const ledger::Entry& entry, bool job_verdicts_only, PriorVerdicts* priors) {
  PriorFields fields;
  if (json::sax_parse(entry.payload, &fields) && fields.complete()) {
    PriorVerdict& prior = (*priors)[{fields.claim_version(), fields.inputs_key()}];
    prior.any = true;
    const std::optional<claims::Verdict> verdict = claims::parse_verdict(fields.verdict());
    if (verdict && verdict != claims::Verdict::kError) {
      prior = PriorVerdict{true, true, verdict, entry.seq};
    }
    return;
  }
  try {
    const json payload = entry.payload_json();
    if (job_verdicts_only && payload.value("inputs_key", json()).is_null()) return;
    PriorVerdict& prior =
        (*priors)[{payload.value("claim_version", 0), payload.value("inputs_key", "")}];
    prior.any = true;
    const std::optional<claims::Verdict> verdict =
        claims::parse_verdict(payload.value("verdict", std::string()));
    if (verdict && verdict != claims::Verdict::kError) {
      prior = PriorVerdict{true, true, verdict, entry.seq};
    }
  } catch (const json::exception&) {
    // An unreadable payload is verify's business; it does not count here.
  }
}

}  // namespace

PriorVerdicts prior_verdicts(ledger::Ledger& ledger, const std::string& claim_id) {
  PriorVerdicts priors;
  const ledger::Status status = ledger.for_each(
      [&](const ledger::Entry& entry) {
        if (entry.kind == ledger::EntryKind::kVerdict) add_prior(entry, false, &priors);
        return true;
      },
      claim_id, ledger::ClaimEntries::kClaimAndJobs);
  if (!status.ok()) throw ledger::StatusError(status);
  return priors;
}

std::vector<PriorVerdicts> prior_verdicts_of(ledger::Ledger& ledger,
                                             const std::vector<std::string>& claim_ids) {
  std::uint64_t size = 0;
  const ledger::Status sized = ledger.size(&size);
  if (!sized.ok()) throw ledger::StatusError(sized);
  if (claim_ids.size() * kEntriesPerClaimRead < size) {
    std::vector<PriorVerdicts> priors;
    for (const std::string& id : claim_ids) priors.push_back(prior_verdicts(ledger, id));
    return priors;
  }
  std::map<std::string, std::vector<std::size_t>> wanted;  // claim id -> places in claim_ids
  for (std::size_t i = 0; i < claim_ids.size(); ++i) wanted[claim_ids[i]].push_back(i);
  // The scan reads and checks the entries; their payloads are parsed afterwards on
  // every core, each claim's in ledger order.
  std::vector<ledger::Entry> entries;
  const ledger::Status status = ledger.for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kVerdict && wanted.count(entry.claim_id)) {
      entries.push_back(entry);
    }
    return true;
  });
  if (!status.ok()) throw ledger::StatusError(status);
  std::map<std::string, std::vector<const ledger::Entry*>> by_claim;
  for (const ledger::Entry& entry : entries) by_claim[entry.claim_id].push_back(&entry);
  std::vector<std::pair<const std::string*, const std::vector<const ledger::Entry*>*>> claims;
  for (const auto& [id, of_claim] : by_claim) claims.emplace_back(&id, &of_claim);
  std::vector<PriorVerdicts> parsed(claims.size());
  parallel_for(0, claims.size(), thread_count(0), [&](std::size_t c) {
    for (const ledger::Entry* entry : *claims[c].second) add_prior(*entry, true, &parsed[c]);
  });
  std::vector<PriorVerdicts> priors(claim_ids.size());
  for (std::size_t c = 0; c < claims.size(); ++c) {
    for (std::size_t place : wanted.at(*claims[c].first)) priors[place] = parsed[c];
  }
  return priors;
}

claims::VerdictRecord skipped_record(const claims::Job& job, const PriorVerdict& prior) {
  claims::VerdictRecord record = record_for(job);
  record.verdict = prior.verdict;
  record.reason =
      "already recorded in ledger entry " + std::to_string(prior.seq) + " (--force runs it again)";
  return record;
}

namespace {

// `verdict` as `job`'s verdict entry; a record the ledger cannot store becomes an
// ERROR with the reason.
ledger::NewEntry verdict_entry(const claims::Job& job, const claims::VerdictRecord& verdict) {
  ledger::NewEntry entry;
  entry.kind = ledger::EntryKind::kVerdict;
  entry.claim_id = job.claim_id;
  entry.payload = verdict;
  try {
    canonical_json(entry.payload);
  } catch (const std::exception& error) {
    // Whatever an agent reported, the job gets a verdict: this one.
    claims::VerdictRecord stored = error_record(
        std::string("the result cannot be stored in the ledger: ") + error.what(), verdict);
    stored.provenance.agent_name.clear();
    stored.provenance.agent_version.clear();
    entry.payload = stored;
  }
  return entry;
}

}  // namespace

bool append_verdict(ledger::Ledger& ledger, const claims::Job& job,
                    const claims::VerdictRecord& verdict) {
  std::uint64_t seq = 0;
  const ledger::Status status = ledger.append(verdict_entry(job, verdict), &seq);
  if (status.is_conflict()) return false;
  if (!status.ok()) throw ledger::StatusError(status);
  return true;
}

bool append_verdict_releasing_lease(ledger::Ledger& ledger, const claims::Job& job,
                                    const claims::VerdictRecord& verdict) {
  std::uint64_t seq = 0;
  const ledger::Status status =
      ledger.append_verdict_releasing_lease(job_key(job), verdict_entry(job, verdict), &seq);
  if (status.ok()) return true;
  // Nothing was written and the lease is still held: give it back, and say so when
  // that fails too (the append's own failure comes first).
  const ledger::Status released = ledger.release_job_lease(job_key(job));
  if (!status.is_conflict()) throw ledger::StatusError(status);
  if (!released.ok()) throw ledger::StatusError(released);
  return false;
}

std::vector<bool> append_verdicts_releasing_leases(ledger::Ledger& ledger,
                                                   const std::vector<FinishedJob>& jobs) {
  std::vector<ledger::JobVerdict> group;
  group.reserve(jobs.size());
  for (const FinishedJob& finished : jobs) {
    group.push_back({job_key(*finished.job), verdict_entry(*finished.job, finished.verdict)});
  }
  std::vector<std::uint64_t> seqs;
  const ledger::Status status = ledger.append_verdicts_releasing_leases(group, &seqs);
  if (status.ok()) return std::vector<bool>(jobs.size(), true);
  if (status.is_conflict()) {
    // One of them was recorded by another run meanwhile: each on its own decides.
    std::vector<bool> recorded;
    recorded.reserve(jobs.size());
    for (const FinishedJob& finished : jobs) {
      recorded.push_back(append_verdict_releasing_lease(ledger, *finished.job, finished.verdict));
    }
    return recorded;
  }
  // Nothing was written and every lease is still held: give them back. The
  // append's failure is the one thrown; a release that fails too is said in it.
  std::string also;
  for (const ledger::JobVerdict& job : group) {
    const ledger::Status released = ledger.release_job_lease(job.job);
    if (!released.ok() && also.empty())
      also = "; releasing the leases failed too: " + released.message();
  }
  if (also.empty()) throw ledger::StatusError(status);
  throw ledger::StatusError(
      status.is_corruption() ? ledger::Status::corruption(status.message() + also, status.bad_seq())
      : status.is_io_error() ? ledger::Status::io_error(status.message() + also)
                             : status);
}

ledger::JobKey job_key(const claims::Job& job) {
  return {job.claim_id, job.claim_version, job.inputs_key};
}

ledger::LeaseGrant lease_job(ledger::Ledger& ledger, const claims::Job& job, bool force,
                             std::int64_t ttl_seconds) {
  ledger::LeaseRequest request;
  request.ttl_seconds = ttl_seconds;
  request.even_if_decided = force;
  ledger::LeaseGrant grant;
  const ledger::Status status = ledger.take_job_lease(job_key(job), request, &grant);
  if (!status.ok()) throw ledger::StatusError(status);
  return grant;
}

claims::VerdictRecord leased_elsewhere_record(ledger::Ledger& ledger, const claims::Job& job,
                                              const ledger::LeaseGrant& grant) {
  if (grant.outcome == ledger::LeaseGrant::Outcome::kDecided && grant.decided_seq) {
    PriorVerdict prior{true, true, std::nullopt, *grant.decided_seq};
    ledger::Entry entry;
    if (ledger.get(*grant.decided_seq, &entry).ok()) {
      const json payload = json::parse(entry.payload, nullptr, false);
      if (payload.is_object() && payload.contains("verdict") && payload["verdict"].is_string())
        prior.verdict = claims::parse_verdict(payload["verdict"].get<std::string>());
    }
    return skipped_record(job, prior);
  }
  claims::VerdictRecord record = record_for(job);
  record.reason = "being run by another proofline run (" + grant.holder + ")";
  return record;
}

}  // namespace proofline::orchestrator
