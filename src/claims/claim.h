#pragma once
// A claim file (claims/README.md is the user-facing specification).
//
// A Claim is the validated, immutable form of one claim file: its rule compiles,
// its metrics are declared, its agents are resolved. Its hash is the SHA-256 of
// the canonical JSON of the file's document, so white space and key order in the
// file do not change it, and any change of content does.

#include <cstddef>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/report_section.h"
#include "src/claims/verdict.h"
#include "src/rules/rule.h"

namespace proofline::claims {

struct AgentSpec {
  /// As written in the claim file: a built agent's name ("rebuild-linear") or a
  /// path relative to the claim file ("./toy-agent.sh").
  std::string agent;
  /// Absolute path of the executable for a path; empty for a built agent's name
  /// (the orchestrator finds built agents beside the proofline binary).
  std::string path;
  nlohmann::json params = nlohmann::json::object();
  /// A skeptic's own pre-registered refutation condition, if any.
  std::optional<std::string> refutes_if;
  /// Extra input files (paths or globs relative to the claim file) whose contents
  /// enter the job's inputs key, e.g. a module the agent imports.
  std::vector<std::string> inputs;
};

/// A claim's rule and its skeptics' refutes_if conditions, compiled once when the
/// claim is loaded (with every let's type known, so a refutes_if is checked as
/// strictly as at registration). Immutable and shared by every copy of the Claim,
/// as Pinocchio's Model is: the executors and the report judge with this one.
struct CompiledRule {
  rules::Rule rule;
  std::map<int, rules::Condition> refutes_if;  // by skeptic roster index

  /// The skeptic's compiled refutes_if, or null when it declared none.
  const rules::Condition* refutes_if_of(int skeptic_index) const;
};

/// What the researcher declares was known when the claim was registered
/// (claims/README.md "Prior knowledge"), as a preregistration form asks. It is a
/// declaration, not something the ledger can prove: the report labels it so.
struct PriorKnowledge {
  /// Whether results bearing on the claim (its metrics' values, a plot of them) had
  /// been seen before the rule was written: true makes the claim exploratory.
  bool results_seen = false;
  /// What was known, in words; non-empty when results_seen is true.
  std::string what;
};

struct Claim {
  std::string id;
  std::string title;
  std::string statement;
  std::string origin;                   // optional; empty when absent
  std::vector<std::string> depends_on;  // ids of ancestor claims
  /// Ids of the claims that state this claim's mechanism (its explanation). Their
  /// statuses are shown beside this claim's verdict and never change it; register
  /// and amend refuse an id that is not registered and a cycle (claim_registry.h).
  std::vector<std::string> explained_by;
  /// Declared at registration; empty when the document does not declare it.
  std::optional<PriorKnowledge> prior_knowledge;
  nlohmann::json study = nlohmann::json::object();  // params shared by every job
  rules::MetricDeclarations metrics;
  rules::RuleText rule;
  /// `rule` compiled; never null in a Claim from load_claim_file() or
  /// claim_from_document().
  std::shared_ptr<const CompiledRule> compiled;
  std::vector<AgentSpec> rebuilds;
  std::vector<AgentSpec> skeptics;
  int quorum = 1;
  /// Extra inputs of every job of the claim (as AgentSpec::inputs).
  std::vector<std::string> inputs;
  /// The "report" section, read and checked once here (empty: every series generic).
  /// Presentation only: no rule, refutes_if or verdict reads it.
  report::ReportSection report;

  std::string source_path;  // the file it was read from
  /// The document exactly as read; null in a Claim made from a stored document
  /// (claim_from_stored_document: its registered version holds it).
  nlohmann::json document;
  std::string hash;  // hex SHA-256 of canonical_json(document)
};

/// The longest claim id: ids name job directories and ledger rows, so they stay
/// well within a file name (255 bytes) with room for the job's suffix.
inline constexpr std::size_t kMaxClaimIdLength = 64;

/// Reads, parses and validates a claim file; compiles its rule and refutes_if
/// conditions. Throws InputError with "FILE:LINE:COLUMN: ..." for syntax errors and
/// "FILE: $.json.path: expected ..., found ..." for schema errors. Unknown keys,
/// duplicate keys, a file that is not regular, larger than 1 MiB or nested deeper
/// than 64 levels (common/json_file.h), an id longer than kMaxClaimIdLength and a
/// rule branch that names no metric are errors.
Claim load_claim_file(const std::string& path);

/// The same validation on a document already parsed; `origin` names it in errors
/// and `base_directory` anchors relative agent paths.
Claim claim_from_document(const nlohmann::json& document, const std::string& origin,
                          const std::string& base_directory);

/// The same validation of a document the ledger holds, whose canonical hash `hash`
/// is known (the claim registry checked it when it read the entry): the Claim takes
/// that hash, and keeps no copy of the document (`document` is null).
Claim claim_from_stored_document(const nlohmann::json& document, const std::string& hash,
                                 const std::string& origin, const std::string& base_directory);

}  // namespace proofline::claims
