// read_plain_verdict against its definition: for every payload it reads, the record
// verdict_record_from gives from the parsed document and the unique key
// verdict_unique_key gives from it; the payloads the orchestrator writes are read.
#include "src/claims/verdict_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/claims/verdict_key.h"
#include "src/claims/verdict_record.h"
#include "tests/claims/sample_verdict.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

std::string key_text(const std::optional<ledger::UniqueKey>& key) {
  return key ? key->text : "(none)";
}

// Whether the payload was read; when it was, that it agrees with the full parse.
bool read_agrees(const std::string& payload) {
  const std::optional<PlainVerdict> plain = read_plain_verdict(payload);
  if (!plain) return false;
  const json document = json::parse(payload);
  EXPECT_EQ(json(plain->record).dump(), json(verdict_record_from(json(document))).dump())
      << payload;
  EXPECT_EQ(key_text(verdict_unique_key(plain->key_fields)), key_text(verdict_unique_key(document)))
      << payload;
  return true;
}

json full_record() { return testing::sample_verdict(); }

TEST(PlainVerdict, WhatTheOrchestratorWritesIsReadAsTheFullParseReadsIt) {
  EXPECT_TRUE(read_agrees(full_record().dump()));
  EXPECT_TRUE(read_agrees(json(VerdictRecord{}).dump()));  // defaults: verdict null, no key
  // The scale ledger's payload, as stored.
  EXPECT_TRUE(read_agrees(
      R"({"agent":"../agents/agent-000000.sh","checks":[],"claim_hash":"3ca4","claim_version":1,)"
      R"("inputs_key":"7bc3","lets":{"gain":2.5},"metrics":{"y":{"x":[1,2],"x_name":"alpha",)"
      R"("y":[1.0,2.5]}},"notes":null,"params":{"k":2},"provenance":{"agent_name":"toy",)"
      R"("agent_path":"/a.sh","agent_sha256":"a4d9","agent_version":"1","claim_commit":"",)"
      R"("computing_path":null,"confinement":"unconfined","end_time":"2026-12-22T00:00:00Z",)"
      R"("exit_status":0,"host":"vm","job_sha256":"","model_path":"","model_sha256":"",)"
      R"("project_commit":"fb7a","start_time":"2026-12-22T00:00:00Z","stderr_tail":""},)"
      R"("reason":"confirmed holds: gain >= 2","refutes_if":null,)"
      R"("refutes_if_within_resolution":null,"rerun_of":null,"role":"rebuild","roster_index":0,)"
      R"("variants":[],"verdict":"CONFIRMED","within_resolution":null})"));
  for (const char* verdict : {"CONFIRMED", "INCONCLUSIVE", "ERROR"}) {
    json payload = full_record();
    payload["verdict"] = verdict;
    EXPECT_TRUE(read_agrees(payload.dump())) << verdict;
  }
  json empty_provenance = full_record();
  empty_provenance["provenance"] = json::object();
  EXPECT_TRUE(read_agrees(empty_provenance.dump()));
}

TEST(PlainVerdict, AnyOtherPayloadIsLeftToTheFullParseOrReadAsIt) {
  const json full = full_record();
  std::vector<std::string> payloads = {
      "", "null", "[]", "\"x\"", "{", "{} {}", full.dump() + " x", full.dump() + "{}"};
  // Each member missing, of every other JSON type, and twice.
  const std::vector<json> values = {
      nullptr, true, 7, -7, 4294967296, 2.5, "seven", json::array({1}), json::object({{"a", 1}})};
  auto mutate = [&](const json& base, const std::string& key, bool in_provenance) {
    json without = base;
    (in_provenance ? without["provenance"] : without).erase(key);
    payloads.push_back(without.dump());
    for (const json& value : values) {
      json changed = base;
      (in_provenance ? changed["provenance"] : changed)[key] = value;
      payloads.push_back(changed.dump());
    }
    std::string text = base.dump();
    const std::string member = "\"" + key + "\":";
    const std::size_t at = text.find(member);
    payloads.push_back(text.substr(0, at) + member + "null," + text.substr(at));
  };
  for (const auto& [key, value] : full.items()) mutate(full, key, false);
  for (const auto& [key, value] : full["provenance"].items()) mutate(full, key, true);
  for (const char* name : {"MAYBE", "confirmed", "rebuilder"}) {
    json verdict = full;
    verdict["verdict"] = name;
    payloads.push_back(verdict.dump());
    json role = full;
    role["role"] = name;
    payloads.push_back(role.dump());
  }
  json unknown = full;
  unknown["unknown_member"] = 1;
  payloads.push_back(unknown.dump());
  json unknown_provenance = full;
  unknown_provenance["provenance"]["unknown_member"] = 1;
  payloads.push_back(unknown_provenance.dump());
  int read = 0;
  for (const std::string& payload : payloads) {
    if (read_agrees(payload)) ++read;
  }
  // Some of them are plain (a member missing, a JSON member of another type).
  EXPECT_GT(read, 0);
  EXPECT_LT(read, static_cast<int>(payloads.size()));
  EXPECT_FALSE(read_plain_verdict("").has_value());
  EXPECT_FALSE(read_plain_verdict(unknown.dump()).has_value());
}

}  // namespace
}  // namespace proofline::claims
