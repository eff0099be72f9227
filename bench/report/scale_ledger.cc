// scale_ledger: builds a ledger of N cheap claims with one verdict each, for the
// scale benchmarks (bench/report/scale_bench.sh).
//
//   scale_ledger --dir DIR --claims N [--agent-bytes B] [--claims-per-agent K]
//
// Writes DIR/agents/agent-J.sh (the toy agent padded to B bytes; one agent file per K
// claims), DIR/claims/claim-I.json (claims/toy-growth.json as claim "scale-I") and
// DIR/proofline.db with its key. Claims are registered through the claim registry
// (one transaction, agent identities recorded as `register` records them); each
// claim's one job then gets a CONFIRMED verdict record under the inputs key its plan
// gives, appended through the ledger API in batches, so that `run --all` finds
// nothing to do and `status` finds every claim CONFIRMED and fresh.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "src/claims/claim.h"
#include "src/claims/claim_registry.h"
#include "src/claims/plan.h"
#include "src/claims/verdict_key.h"
#include "src/claims/verdict_record.h"
#include "src/common/json_file.h"
#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"
#include "src/orchestrator/runner.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace proofline;

std::string numbered(const std::string& stem, int i) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%06d", i);
  return stem + digits;
}

void write_text(const fs::path& path, const std::string& text, bool executable) {
  std::ofstream(path, std::ios::binary) << text;
  if (executable) fs::permissions(path, fs::perms::owner_all | fs::perms::group_read);
}

int run(const fs::path& dir, int claims_count, std::size_t agent_bytes, int per_agent) {
  fs::create_directories(dir / "agents");
  fs::create_directories(dir / "claims");
  std::string agent = read_text_file(std::string(PROOFLINE_SOURCE_DIR) + "/claims/toy-agent.sh");
  while (agent.size() < agent_bytes) agent += "# padding to make the agent as large as a binary\n";
  json document = read_json_file(std::string(PROOFLINE_SOURCE_DIR) + "/claims/toy-growth.json");

  std::vector<claims::Claim> claims;
  for (int i = 0; i < claims_count; ++i) {
    const std::string agent_name = numbered("agent-", i / per_agent) + ".sh";
    if (i % per_agent == 0) write_text(dir / "agents" / agent_name, agent, true);
    document["id"] = numbered("scale-", i);
    document["title"] = "Scale claim " + std::to_string(i);
    document["rebuilds"] =
        json::array({{{"agent", "../agents/" + agent_name}, {"params", {{"k", 2}}}}});
    const fs::path file = dir / "claims" / (numbered("claim-", i) + ".json");
    write_text(file, document.dump(2) + "\n", false);
    claims.push_back(claims::load_claim_file(file.string()));
  }

  std::unique_ptr<ledger::Ledger> ledger;
  const std::string path = (dir / "proofline.db").string();
  ledger::Status status =
      ledger::open_signed(path, ledger::key_path_for(path, "", ""), {}, &ledger, nullptr);
  if (!status.ok()) {
    std::cerr << status.to_string() << "\n";
    return 1;
  }
  claims::ClaimRegistry(*ledger).register_claims(claims);

  const claims::PlanOptions options = claims::embedded_model_options();
  std::vector<ledger::NewEntry> batch;
  auto flush = [&] {
    std::vector<std::uint64_t> seqs;
    ledger::throw_unless_ok(ledger->append_batch(batch, &seqs));
    batch.clear();
  };
  for (const claims::Claim& claim : claims) {
    for (const claims::Job& job : claims::plan_jobs(claim, 1, options)) {
      // The record the runner starts from for this job, judged as the toy agent's
      // result would be.
      claims::VerdictRecord record = orchestrator::record_for(job);
      record.verdict = claims::Verdict::kConfirmed;
      record.reason = "confirmed holds: gain >= 2";
      record.lets = {{"gain", 2.5}};
      record.metrics = {{"y", {{"x_name", "alpha"}, {"x", {1, 2}}, {"y", {1.0, 2.5}}}}};
      record.provenance.agent_name = "toy";
      record.provenance.agent_version = "1";
      record.provenance.start_time = "2026-12-22T00:00:00.000000Z";
      record.provenance.end_time = "2026-12-22T00:00:00.010000Z";
      record.provenance.confinement = claims::Unconfined{};
      batch.push_back(claims::verdict_entry(job.claim_id, record));
      if (batch.size() == 1000) flush();
    }
  }
  if (!batch.empty()) flush();
  std::cout << dir.string() << "/proofline.db: " << claims_count << " claims, one verdict each\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Builds an N-claim ledger with one verdict per claim (scale benchmarks)"};
  std::string dir;
  int claims_count = 1000;
  std::size_t agent_bytes = 0;
  int per_agent = 1;
  app.add_option("--dir", dir, "Directory to create the ledger, claims and agents in")->required();
  app.add_option("--claims", claims_count, "Number of claims")->check(CLI::Range(1, 10000000));
  app.add_option("--agent-bytes", agent_bytes, "Pad each agent script to this many bytes");
  app.add_option("--claims-per-agent", per_agent, "Claims sharing one agent file")
      ->check(CLI::Range(1, 10000000));
  CLI11_PARSE(app, argc, argv);
  try {
    return run(dir, claims_count, agent_bytes, per_agent);
  } catch (const std::exception& error) {
    std::cerr << "scale_ledger: " << error.what() << "\n";
    return 1;
  }
}
