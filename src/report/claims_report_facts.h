#pragma once
// The parts of CLAIMS.md shown beside a claim's status and never changing it
// (docs/design.md §5): its stated mechanism, what was known when its rule was
// written (the ledger's proof apart from the researcher's declaration), the
// independence of its rebuilds, and the verdicts decided within resolution.
// Each function returns Markdown with every claim-supplied text escaped.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/report/synthesis.h"

namespace proofline::report {

/// " · stated mechanism: BROKEN (jvbar-ceiling)", or "" without explained_by; the
/// ids link to their sections.
std::string mechanism_suffix(const ClaimStatus& status);

/// The summary's paragraphs after its table: the claims grouped as confirmatory,
/// exploratory and undeclared, and every independence warning. "" when no claim.
std::string design_and_independence_summary(const std::vector<ClaimStatus>& statuses);

/// "### Prior knowledge": what the ledger proves (rule frozen at T, entry; first
/// verdict at T′; a verdict before the rule) and, labelled, the declaration.
std::string prior_knowledge_section(const ClaimStatus& status);

/// "### Independence of rebuilds": one column per pair of rebuilds, one row per
/// compared aspect, and the warning for a pair that shares everything but a label.
/// "" when fewer than two rebuilds have a verdict.
std::string independence_section(const ClaimStatus& status);

/// "Stated resolution: peak ± 0.0001; s: x ± 0.05, y ± 1e-09.", naming each metric of
/// `metrics` (a verdict record's, as reported) that states a tolerance or resolution;
/// "" when none does.
std::string resolution_note(const nlohmann::json& metrics);

}  // namespace proofline::report
