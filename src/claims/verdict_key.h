#pragma once
// Which verdicts decide their job, and the key the ledger holds each decisive
// verdict unique under (ledger.h, UniqueKey): the one home of that decision. The
// ledger stores the key its writer passes and never reads the payload for it;
// the orchestrator computes it here for each verdict it appends, the lease lookup
// finds a job's decisive verdicts by the prefix here, and every reader that
// judges or reports from verdicts checks here that the key stored with an entry
// is the one its payload gives.
//
// A verdict payload (verdict_record.h) decides its job when it belongs to a job
// (its inputs_key is present and not null) and its verdict is present, not null
// and not "ERROR" (an agent that did not measure). Its key is the JSON array text
// [claim_version,inputs_key,rerun_of], each value spelled as canonical JSON (null
// when absent): one decisive verdict per job and rerun (rerun_of null for the
// first measurement, the entry a forced rerun repeats otherwise). The text is the
// one schema 3 stored for the same payload, so migrated files agree with it.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "src/ledger/ledger.h"

namespace proofline::claims {

/// Whether the verdict payload `payload` decides its job (see above). Any JSON.
bool decides_job(const nlohmann::json& payload);

/// The key a verdict entry with `payload` is unique under within its claim: its
/// job and rerun when it decides its job, else none.
std::optional<ledger::UniqueKey> verdict_unique_key(const nlohmann::json& payload);

/// The verdict entry of claim `claim_id` with `payload`, under verdict_unique_key:
/// how every verdict is appended.
ledger::NewEntry verdict_entry(const std::string& claim_id, nlohmann::json payload);

/// The prefix every decisive verdict key of the job (claim_version, inputs_key)
/// starts with, whatever its rerun (ledger::LeaseRequest::decided_key_prefix).
std::string decisive_key_prefix(int claim_version, const std::string& inputs_key);

/// For a reader of `entry`, a verdict entry of ledger file `file` whose payload
/// parses as `payload`: its stored key is verdict_unique_key(payload), else a
/// Corruption naming the entry (a writer with a modified binary, or a file edited
/// by hand: the key is not covered by the leaf hash, the payload is).
[[nodiscard]] ledger::Status check_verdict_key(const ledger::Entry& entry,
                                               const nlohmann::json& payload,
                                               const std::string& file);

}  // namespace proofline::claims
