#pragma once
// A verdict entry's payload read straight into its VerdictRecord by nlohmann's SAX
// parser, without building the payload's document first: at 10^4 verdicts building
// every document and then converting it was most of what `status` and the report
// spent reading them. Only a payload of the plain shape the orchestrator writes is
// read here; every other one is left to the full parse, which decides it as before.

#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "src/claims/verdict_record.h"

namespace proofline::claims {

/// What read_plain_verdict read: the record, and the members of the payload that
/// verdict_unique_key (verdict_key.h) reads, those present, with their values.
struct PlainVerdict {
  VerdictRecord record;
  nlohmann::json key_fields = nlohmann::json::object();
};

/// The verdict payload `payload` when it is plain: one JSON object whose members are
/// among VerdictRecord's (verdict_record.h), each once, each of the JSON type the
/// record stores (strings for strings, integers in range for integers, a known verdict
/// and role name, booleans or null for refutes_if, an unsigned integer or null for
/// rerun_of, an object for provenance, whose members are Provenance's in the same
/// way). Then `record` is verdict_record_from(nlohmann::json::parse(payload)) and
/// verdict_unique_key(key_fields) is verdict_unique_key(nlohmann::json::parse(payload)).
/// Nothing otherwise (not plain, or not JSON): the caller parses the whole document.
std::optional<PlainVerdict> read_plain_verdict(std::string_view payload);

}  // namespace proofline::claims
