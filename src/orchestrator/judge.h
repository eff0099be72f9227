#pragma once
// Judging one job: the frozen rule applied to what an agent reported (docs/design.md §5).
//
// The judge records facts only. A rebuild's verdict is the rule's decision on its
// metrics. A skeptic's record holds the rule's decision on its top-level metrics
// (when it reports any), on each variant, its own refutes_if on each, and its
// checks; whether the skeptic refutes the claim depends on the rebuild consensus
// and is decided by the synthesis, not here. An agent that did not measure
// (spawn failure, non-zero exit, signal, timeout, empty, oversized or invalid
// output) gives ERROR with the reason — never a decisive verdict.

#include <string>
#include <utility>
#include <vector>

#include "src/claims/verdict_record.h"
#include "src/orchestrator/process.h"
#include "src/orchestrator/protocol.h"
#include "src/rules/rule.h"

namespace proofline::orchestrator {

/// What the judge needs of a claim: the compiled rule and, for a skeptic that
/// declared one, its compiled refutes_if (null otherwise).
struct JudgeContext {
  const rules::Rule* rule = nullptr;
  const rules::Condition* refutes_if = nullptr;
  const rules::MetricDeclarations* declared = nullptr;
};

/// Fills the verdict fields of `record` (whose identity and provenance the caller
/// has set) from a validated result document; also sets the agent name and
/// version in its provenance.
claims::VerdictRecord judge_result(const JudgeContext& context, const ResultDocument& result,
                                   claims::VerdictRecord record);

/// Marks `record` ERROR with `reason`; the other verdict fields are cleared.
claims::VerdictRecord error_record(std::string reason, claims::VerdictRecord record);

/// Why a finished process did not measure, or the empty string when it exited 0.
/// E.g. "timed out after 1s", "killed by signal SIGSEGV (Segmentation fault)",
/// "exited with status 3; stderr: boom", "result document exceeds 16777216 bytes".
std::string failure_reason(const ProcessResult& run);

/// The whole judgement of a finished process: ERROR for a failure or a protocol
/// violation (the reason names the JSON path), else judge_result(). Sets the exit
/// status, times and stderr tail in the record's provenance.
claims::VerdictRecord judge_run(const JudgeContext& context, const ProcessResult& run,
                                claims::VerdictRecord record);

/// `reason` with each of `job_paths` (AgentOutcome::job_paths: a path that is gone once
/// the job ends, and the name to show instead) replaced, in the order given.
std::string with_job_paths_named(std::string reason,
                                 const std::vector<std::pair<std::string, std::string>>& job_paths);

}  // namespace proofline::orchestrator
