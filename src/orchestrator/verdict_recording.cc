#include "src/orchestrator/verdict_recording.h"

#include <limits>
#include <optional>
#include <vector>

#include "src/claims/verdict_key.h"
#include "src/common/canonical_json.h"
#include "src/common/parallel_for.h"
#include "src/common/pipeline.h"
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

// The four top-level fields a prior needs, read by nlohmann's SAX parser without
// building the document (at 10^4 verdicts the parse was most of a run's reading).
// complete() only when the payload is an object holding each of them once with the
// expected type; anything else is decided by the full parse, as before.
class PriorFields : public json::json_sax_t {
 public:
  bool complete() const { return claim_version_ && inputs_key_ && verdict_ && !odd_; }
  int claim_version() const { return *claim_version_; }
  const std::string& inputs_key() const { return *inputs_key_; }
  const std::string& verdict() const { return *verdict_; }
  /// The fields claims::verdict_unique_key reads, as the full parse would give them.
  json key_fields() const {
    json fields = {
        {"claim_version", *claim_version_}, {"inputs_key", *inputs_key_}, {"verdict", *verdict_}};
    if (rerun_of_) fields["rerun_of"] = *rerun_of_;
    return fields;
  }

  bool null() override {
    if (depth_ == 1 && field_ == Field::kRerunOf) return take(rerun_of_, json(nullptr));
    return other();
  }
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
               : name == "rerun_of"    ? Field::kRerunOf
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
  enum class Field { kNone, kClaimVersion, kInputsKey, kVerdict, kRerunOf };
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
    if (depth_ == 1 && field_ == Field::kRerunOf) return take(rerun_of_, json(value));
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
  std::optional<json> rerun_of_;
};

// A verdict entry read for the priors of its claim: the fields of its payload
// claims::verdict_unique_key reads (through the SAX fields when they are plain, else
// the whole payload), and the check of its stored unique key against them.
struct ReadPrior {
  std::uint64_t seq = 0;
  bool readable = false;  // an unreadable payload is verify's business: it does not count
  json fields;
  ledger::Status key;  // a Corruption when the stored key is not the one the fields give
};

ReadPrior read_prior(const ledger::Entry& entry, const std::string& file) {
  ReadPrior read;
  read.seq = entry.seq;
  PriorFields fields;
  if (json::sax_parse(entry.payload, &fields) && fields.complete()) {
    read.fields = fields.key_fields();
  } else {
    try {
      read.fields = entry.payload_json();
    } catch (const json::exception&) {
      return read;
    }
  }
  read.readable = true;
  read.key = claims::check_verdict_key(entry, read.fields, file);
  return read;
}

// Notes the verdict entry `read` for its job in *priors: the Corruption of its key
// check, if any; else a verdict without an inputs_key belongs to no job and is left
// out, any other counts as tried, and one that decides its job (claims::decides_job)
// as measured. Fields of other types than a verdict's do not count.
ledger::Status note_prior(const ReadPrior& read, PriorVerdicts* priors) {
  if (!read.readable) return ledger::Status::success();
  if (!read.key.ok()) return read.key;
  const json& fields = read.fields;
  try {
    if (fields.value("inputs_key", json()).is_null()) return ledger::Status::success();
    PriorVerdict& prior =
        (*priors)[{fields.value("claim_version", 0), fields.value("inputs_key", "")}];
    prior.any = true;
    const std::optional<claims::Verdict> verdict =
        claims::parse_verdict(fields.value("verdict", std::string()));
    if (verdict && claims::decides_job(fields)) prior = PriorVerdict{true, true, verdict, read.seq};
  } catch (const json::exception&) {
    // A payload whose members are not a verdict's: verify's business.
  }
  return ledger::Status::success();
}

// One verdict entry of ledger `file` added to its claim's PriorVerdicts (entries in
// ledger order).
ledger::Status add_prior(const ledger::Entry& entry, const std::string& file,
                         PriorVerdicts* priors) {
  return note_prior(read_prior(entry, file), priors);
}

}  // namespace

ledger::Status prior_verdicts(ledger::Ledger& ledger, const std::string& claim_id,
                              PriorVerdicts* priors_out) {
  PriorVerdicts priors;
  ledger::Status key_status;
  const ledger::Status status = ledger.for_each(
      [&](const ledger::Entry& entry) {
        if (entry.kind != ledger::EntryKind::kVerdict) return true;
        key_status = add_prior(entry, ledger.path(), &priors);
        return key_status.ok();
        return true;
      },
      claim_id, ledger::ClaimEntries::kClaimAndJobs);
  if (!status.ok()) return status;
  if (!key_status.ok()) return key_status;
  *priors_out = std::move(priors);
  return status;
}

ledger::Status prior_verdicts_of(ledger::Ledger& ledger, const std::vector<std::string>& claim_ids,
                                 std::vector<PriorVerdicts>* priors_out) {
  std::uint64_t size = 0;
  const ledger::Status sized = ledger.size(&size);
  if (!sized.ok()) return sized;
  std::vector<PriorVerdicts> priors(claim_ids.size());
  if (claim_ids.size() * kEntriesPerClaimRead < size) {
    for (std::size_t i = 0; i < claim_ids.size(); ++i) {
      const ledger::Status read = prior_verdicts(ledger, claim_ids[i], &priors[i]);
      if (!read.ok()) return read;
    }
    *priors_out = std::move(priors);
    return ledger::Status::success();
  }
  std::map<std::string, std::vector<std::size_t>> wanted;  // claim id -> places in claim_ids
  for (std::size_t i = 0; i < claim_ids.size(); ++i) wanted[claim_ids[i]].push_back(i);
  // The scan reads and checks the entries; their payloads are read on every core
  // while it goes on, and noted in ledger order, so the first bad entry in ledger
  // order is the one named.
  std::vector<PriorVerdicts*> of_entry;  // each read entry's claim's priors
  std::map<std::string, PriorVerdicts> by_claim;
  Pipeline<ledger::Entry, ReadPrior> read(
      thread_count(0), [&](ledger::Entry& entry) { return read_prior(entry, ledger.path()); });
  const ledger::Status status = ledger.for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kVerdict && wanted.count(entry.claim_id)) {
      of_entry.push_back(&by_claim[entry.claim_id]);
      read.push(entry);
    }
    return true;
  });
  if (!status.ok()) return status;
  const std::vector<ReadPrior> reads = read.finish();
  for (std::size_t i = 0; i < reads.size(); ++i) {
    const ledger::Status noted = note_prior(reads[i], of_entry[i]);
    if (!noted.ok()) return noted;
  }
  for (auto& [id, of_claim] : by_claim) {
    for (std::size_t place : wanted.at(id)) priors[place] = of_claim;
  }
  *priors_out = std::move(priors);
  return ledger::Status::success();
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
  json payload = verdict;
  try {
    canonical_json(payload);
  } catch (const std::exception& error) {
    // Whatever an agent reported, the job gets a verdict: this one.
    claims::VerdictRecord stored = error_record(
        std::string("the result cannot be stored in the ledger: ") + error.what(), verdict);
    stored.provenance.agent_name.clear();
    stored.provenance.agent_version.clear();
    payload = stored;
  }
  return claims::verdict_entry(job.claim_id, std::move(payload));
}

}  // namespace

ledger::Status append_verdict(ledger::Ledger& ledger, const claims::Job& job,
                              const claims::VerdictRecord& verdict, bool* recorded) {
  std::uint64_t seq = 0;
  const ledger::Status status = ledger.append(verdict_entry(job, verdict), &seq);
  *recorded = status.ok();
  return status.is_conflict() ? ledger::Status::success() : status;
}

ledger::Status append_verdict_releasing_lease(ledger::JobLeases& leases, const claims::Job& job,
                                              const claims::VerdictRecord& verdict,
                                              bool* recorded) {
  std::uint64_t seq = 0;
  const ledger::Status status =
      leases.append_verdict_releasing(job_key(job), verdict_entry(job, verdict), &seq);
  *recorded = status.ok();
  if (status.ok()) return status;
  // Nothing was written and the lease is still held: give it back, and say so when
  // that fails too (the append's own failure comes first).
  const ledger::Status released = leases.release(job_key(job));
  return status.is_conflict() ? released : status;
}

ledger::Status append_verdicts_releasing_leases(ledger::JobLeases& leases,
                                                const std::vector<FinishedJob>& jobs,
                                                std::vector<bool>* recorded) {
  std::vector<ledger::JobVerdict> group;
  group.reserve(jobs.size());
  for (const FinishedJob& finished : jobs) {
    group.push_back({job_key(*finished.job), verdict_entry(*finished.job, finished.verdict)});
  }
  std::vector<std::uint64_t> seqs;
  const ledger::Status status = leases.append_verdicts_releasing(group, &seqs);
  if (status.ok()) {
    recorded->assign(jobs.size(), true);
    return status;
  }
  if (status.is_conflict()) {
    // One of them was recorded by another run meanwhile: each on its own decides.
    recorded->clear();
    recorded->reserve(jobs.size());
    for (const FinishedJob& finished : jobs) {
      bool one = false;
      const ledger::Status alone =
          append_verdict_releasing_lease(leases, *finished.job, finished.verdict, &one);
      if (!alone.ok()) return alone;
      recorded->push_back(one);
    }
    return ledger::Status::success();
  }
  // Nothing was written and every lease is still held: give them back. The
  // append's failure is the one returned; a release that fails too is said in it.
  std::string also;
  for (const ledger::JobVerdict& job : group) {
    const ledger::Status released = leases.release(job.job);
    if (!released.ok() && also.empty())
      also = "; releasing the leases failed too: " + released.message();
  }
  if (also.empty()) return status;
  return status.is_corruption()
             ? ledger::Status::corruption(status.message() + also, status.bad_seq())
         : status.is_io_error() ? ledger::Status::io_error(status.message() + also)
                                : status;
}

ledger::JobKey job_key(const claims::Job& job) {
  return {job.claim_id, job.claim_version, job.inputs_key};
}

ledger::Status lease_jobs(ledger::JobLeases& leases, const std::vector<const claims::Job*>& jobs,
                          bool force, std::int64_t ttl_seconds,
                          std::vector<ledger::LeaseGrant>* grants) {
  std::vector<ledger::JobKey> keys;
  std::vector<ledger::LeaseRequest> requests;
  for (const claims::Job* job : jobs) {
    keys.push_back(job_key(*job));
    ledger::LeaseRequest request;
    request.ttl_seconds = ttl_seconds;
    request.decided_key_prefix = claims::decisive_key_prefix(job->claim_version, job->inputs_key);
    request.even_if_decided = force;
    requests.push_back(std::move(request));
  }
  return leases.take_many(keys, requests, grants);
}

claims::VerdictRecord leased_elsewhere_record(ledger::Ledger& ledger, const claims::Job& job,
                                              const ledger::LeaseGrant& grant) {
  if (grant.outcome == ledger::LeaseGrant::Outcome::kDecided && grant.decided_seq) {
    PriorVerdict prior{true, true, std::nullopt, *grant.decided_seq};
    ledger::Entry entry;
    if (ledger.get(*grant.decided_seq, &entry).ok()) {
      const json payload = json::parse(entry.payload, nullptr, false);
      // The lease found the entry by its stored key: the payload must agree.
      const ledger::Status key = claims::check_verdict_key(entry, payload, ledger.path());
      ledger::throw_unless_ok(key);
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
