#pragma once
// Why a verdict came out as it did, in words a reader of CLAIMS.md follows: each
// comparison of the frozen rule with its two sides and the margin
// ("arm_gain = 2.03 ≥ 1.2 (+0.83)"), a skeptic by what its variants found
// ("9/9 variants BROKEN"), and reasons trimmed of metrics the rule never reads.
// Recomputed from the verdict record's metrics with the registered rule; the
// verdict itself is never recomputed here.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/claim_registry.h"
#include "src/claims/verdict_record.h"
#include "src/rules/rule.h"

namespace proofline::report {

struct ClaimStatus;  // synthesis.h

/// The registered version's rule, compiled; empty when it no longer compiles.
std::optional<rules::Rule> rule_of(const claims::RegisteredClaim& claim,
                                   const claims::RegisteredVersion& version);

/// Recorded metrics as the rule sees them: numbers (null → NaN) and {x,y} series.
rules::MetricSet metric_set_of(const nlohmann::json& metrics);

/// "+0.83", "−0.5", "0": a signed number with 3 significant digits.
std::string signed_number(double value);

/// A number with up to 4 significant digits; never "-0".
std::string plain_number(double value);

/// "arm_gain = 2.03 ≥ 1.2 (+0.83)"; "first(y) undefined (series y is empty)".
std::string comparison_text(const rules::Comparison& comparison);

/// The comparisons of `rule` on `metrics`, one text per branch:
/// {"confirmed: gain = 2.5 ≥ 2 (+0.5)", "broken: gain = 2.5 < 2 (−0.5)"}.
std::vector<std::string> branch_texts(const rules::Rule& rule, const nlohmann::json& metrics);

/// One line per job of `status` that has a verdict, as `status` and `show` print them
/// and CLAIMS.md writes them: "rebuilds[0] ./agent: CONFIRMED; confirmed: gain = 2.5 ≥ 2
/// (+0.5); broken: gain = 2.5 < 2 (−0.5)" (the margins of the rule of `claim`'s latest
/// version on the job's recorded metrics), a skeptic's variants summarised, an ERROR
/// with its reason. Plain text: callers escape it for where it goes.
std::vector<std::string> margin_lines(const claims::RegisteredClaim& claim,
                                      const ClaimStatus& status);

/// The same lines with the latest version's rule already compiled (null: the rule does
/// not compile, and no margins are shown), for callers that hold it.
std::vector<std::string> margin_lines(const rules::Rule* rule, const ClaimStatus& status);

/// "9/9 variants BROKEN", "7/9 variants BROKEN, 2 INCONCLUSIVE"; empty without variants.
std::string variants_summary(const claims::VerdictRecord& record);

/// `reason` with its "(not reported: a, b)" part naming only metrics in `used`
/// (dropped when none is).
std::string needed_reason(const std::string& reason, const std::vector<std::string>& used);

}  // namespace proofline::report
