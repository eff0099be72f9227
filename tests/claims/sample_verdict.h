#pragma once
// A verdict record with every member set to a value other than its default (long
// strings, documents, a variant, a check, a sandbox description), for the tests
// that compare two ways of reading one.

#include <string>

#include "src/claims/verdict_record.h"

namespace proofline::claims::testing {

inline VerdictRecord sample_verdict() {
  VerdictRecord full;
  full.claim_hash = std::string(64, 'a');
  full.claim_version = 3;
  full.role = Role::kSkeptic;
  full.roster_index = 2;
  full.agent = "./agents/a-long-agent-name.sh";
  full.params = {{"alpha", {1, 2.5}}, {"model", "m.xml"}, {"neg", -4}};
  full.inputs_key = std::string(64, 'b');
  full.verdict = Verdict::kBroken;
  full.reason = "broken holds: a reason longer than the small-string buffer";
  full.lets = {{"gain", 2.5}};
  full.metrics = {{"y", {{"x", {1, 2}}, {"x_name", "alpha"}, {"y", {1.0, 2.5}}}}};
  full.variants = {VariantRecord{}};
  full.variants[0].label = "heavier";
  full.variants[0].refutes_if = false;
  full.checks = {CheckRecord{"finite", true, "all values finite"}};
  full.refutes_if = true;
  full.within_resolution = {{"decision", "BROKEN"}};
  full.notes = {{"seen", {"yes", nullptr, true}}};
  full.provenance.agent_path = "/abs/path/to/the/agent.sh";
  full.provenance.agent_sha256 = std::string(64, 'c');
  full.provenance.exit_status = 1;
  full.provenance.confinement = SandboxDescription{{{"landlock_abi", 7}}};
  full.provenance.computing_path = {{"engine", "mujoco"}};
  full.rerun_of = 12;
  return full;
}

}  // namespace proofline::claims::testing
