#pragma once
// Hand-built ledger contents for the report's tests and benchmark: one claim with
// two rebuilds reporting α series and one skeptic with two variants, synthesized,
// as render_claims_report receives it.

#include <string>
#include <vector>

#include "src/report/claims_report.h"

namespace proofline::report {

inline nlohmann::json alpha_series(const std::vector<double>& x, const std::vector<double>& y) {
  return {{"x_name", "alpha"}, {"x", x}, {"y", y}};
}

inline ReportInput sample_input(const std::string& id, const std::string& title,
                                const std::string& statement) {
  ReportInput input;
  claims::RegisteredClaim claim;
  claim.id = id;
  claims::RegisteredVersion version;
  version.version = 1;
  version.hash = std::string(64, 'a');
  version.time = "2026-12-13T10:00:00.000000Z";
  version.seq = 0;
  version.document = {{"id", id},
                      {"title", title},
                      {"statement", statement},
                      {"origin", "journal"},
                      {"rule", {{"confirmed", "ratio(y) >= 2"}, {"broken", "ratio(y) < 2"}}}};
  claim.versions.push_back(version);
  input.contents.claims.push_back(claim);

  ClaimStatus status;
  status.id = id;
  status.status = claims::ClaimState::kBroken;
  status.rebuilds = {claims::Verdict::kBroken, false, 2, 2};
  status.skeptics = {0, 1};
  status.reasons = {"2 of 2 rebuilds give BROKEN"};
  for (int i = 0; i < 3; ++i) {
    JobStatus job;
    job.role = i < 2 ? claims::Role::kRebuild : claims::Role::kSkeptic;
    job.roster_index = i < 2 ? i : 0;
    job.agent = i < 2 ? "rebuild-" + std::to_string(i) : "skeptic-x";
    RecordedVerdict verdict;
    verdict.claim_id = id;
    verdict.seq = 1 + i;
    verdict.record.role = job.role;
    verdict.record.roster_index = job.roster_index;
    verdict.record.agent = job.agent;
    verdict.record.verdict = claims::Verdict::kBroken;
    verdict.record.reason = "broken holds";
    verdict.record.params = {{"mass_law", "linear"}};
    verdict.record.provenance.agent_sha256 = std::string(64, 'b');
    verdict.record.provenance.model_sha256 = std::string(64, 'c');
    if (i < 2) {
      verdict.record.metrics = {
          {"sigma_arm", alpha_series({1, 1.5, 2}, {0.03, 0.045, 0.06 + 0.001 * i})},
          {"sigma_gamma", alpha_series({1, 1.5, 2}, {0.02, 0.03, 0.04})},
          {"gamma_over_arm", alpha_series({1, 1.5, 2}, {0.7, 0.69, 0.68})},
          {"k", 0.107}};
    } else {
      claims::VariantRecord variant;
      variant.label = "cubic, base 50 kg";
      variant.verdict = claims::Verdict::kInconclusive;
      variant.reason = "neither branch holds";
      verdict.record.variants = {variant, variant};
    }
    job.verdict = verdict;
    status.jobs.push_back(job);
  }
  input.statuses.push_back(status);
  input.head.size = 4;
  input.ledger_path = "proofline.db";
  input.generated_time = "2026-12-13T10:00:01Z";
  input.project_commit = "abc123";
  return input;
}

/// `count` claims of sample_input's shape, ids c0, c1, ...
inline ReportInput many_claims(int count) {
  ReportInput input = sample_input("c0", "T", "S");
  for (int i = 1; i < count; ++i) {
    ReportInput next = sample_input("c" + std::to_string(i), "T", "S");
    input.contents.claims.push_back(next.contents.claims.front());
    input.statuses.push_back(next.statuses.front());
  }
  return input;
}

}  // namespace proofline::report
