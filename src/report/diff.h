#pragma once
// `proofline diff`: what changed between two versions of a claim, and between two
// states of the ledger.
//
// Between versions, the change is the JSON Patch (RFC 6902, nlohmann::json::diff)
// from one registered document to the other, each operation filed under the part
// of the claim it touches: "rule", "agents" (rebuilds, skeptics), "params" (study,
// an agent's params) or "claim" (everything else).
//
// Between ledger states, a state is the ledger's first SIZE entries (a size a
// CLAIMS.md or a tree head printed): the synthesis is run on the claims and
// verdicts of each prefix (staleness aside: it depends on today's files), and
// every claim whose status or whose jobs' verdicts differ is listed.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/report/synthesis_input.h"

namespace proofline::report {

struct DocumentChange {
  std::string section;  // "rule" | "agents" | "params" | "report" | "claim"
  std::string op;       // "add" | "remove" | "replace"
  std::string path;     // JSON pointer, e.g. "/rule/confirmed"
  nlohmann::json from;  // null for an add
  nlohmann::json to;    // null for a remove
};

/// The changes from document `from` to document `to`, in the patch's order.
std::vector<DocumentChange> diff_documents(const nlohmann::json& from, const nlohmann::json& to);

struct JobChange {
  std::string job;   // "rebuilds[0] rebuild-linear"
  std::string from;  // verdict, or "" when the job had none
  std::string to;
};

struct StatusChange {
  std::string id;
  std::string from;  // status, or "" when the claim was not registered yet
  std::string to;
  int from_version = 0;
  int to_version = 0;
  std::vector<JobChange> jobs;
};

/// The contents of the ledger's first `size` entries.
LedgerContents prefix_of(const LedgerContents& contents, std::uint64_t size);

/// Claims whose status, version or job verdicts differ between two contents.
std::vector<StatusChange> diff_statuses(const LedgerContents& from, const LedgerContents& to);

nlohmann::json to_json(const DocumentChange& change);
nlohmann::json to_json(const StatusChange& change);

}  // namespace proofline::report
