// registered_version_of against its definition, the claim payload parsed whole: the
// same version (document value for value, agents, paths) for the payloads it reads
// member by member, and the same Corruption for those it does not.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/claims/claim_registry.h"
#include "src/common/canonical_json.h"
#include "src/common/sha256.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

// The definition: every member read from the parsed document.
ledger::Status expected_version(const ledger::Entry& entry, RegisteredVersion* out) {
  const std::string where = "ledger.db: ledger entry " + std::to_string(entry.seq) + " (claim \"" +
                            entry.claim_id + "\"): ";
  json payload;
  try {
    payload = json::parse(entry.payload);
  } catch (const json::exception&) {
    return ledger::Status::corruption(where + "expected a JSON payload, found unparsable text",
                                      entry.seq);
  }
  RegisteredVersion version;
  try {
    version.version = payload.at("version").get<int>();
    version.hash = payload.at("hash").get<std::string>();
    version.source_path = payload.value("source_path", std::string());
    version.reason = payload.value("reason", std::string());
    version.previous_hash = payload.value("previous_hash", std::string());
    if (payload.contains("agents")) version.agents = identities_from_json(payload["agents"]);
    version.document = payload.at("document");
  } catch (const json::exception&) {
    return ledger::Status::corruption(where + "expected a claim payload, found " + payload.dump(),
                                      entry.seq);
  }
  if (sha256_hex(canonical_json(version.document)) != version.hash) {
    return ledger::Status::corruption(where + "expected the stored hash " + version.hash +
                                          " to match the stored document, found a different "
                                          "digest",
                                      entry.seq);
  }
  *out = std::move(version);
  return ledger::Status::success();
}

std::string describe(const ledger::Status& status, const RegisteredVersion& v) {
  if (!status.ok()) return status.to_string();
  std::string text = std::to_string(v.version) + " " + v.hash + " " + v.source_path + " " +
                     v.reason + " " + v.previous_hash + " " + canonical_json(v.document);
  if (v.agents) {
    for (const AgentIdentity& a : *v.agents) {
      text += " [" + a.at + " " + a.agent + " " + (a.by_name ? "name" : "path") + " " + a.path +
              " " + a.sha256 + "]";
    }
  } else {
    text += " (no agents)";
  }
  return text;
}

TEST(RegisteredVersion, EachPayloadReadsAsTheWholeParseReadsIt) {
  const json document = json::parse(
      R"({"id": "c", "title": "T", "statement": "S", "metrics": {"y": "series"}, "quorum": 1,
          "rule": {"confirmed": "last(y) > 1", "broken": "last(y) <= 1"}, "x": 0.5,
          "rebuilds": [{"agent": "./a.sh", "params": {"k": 2}}], "skeptics": []})");
  const json plain = {{"id", "c"},
                      {"version", 2},
                      {"hash", sha256_hex(canonical_json(document))},
                      {"document", document},
                      {"source_path", "/abs/claims/c.json"},
                      {"reason", "a reason"},
                      {"previous_hash", std::string(64, 'e')},
                      {"agents",
                       {{{"agent", "./a.sh"},
                         {"at", "$.rebuilds[0].agent"},
                         {"found_by", "path"},
                         {"path", "/abs/claims/a.sh"},
                         {"sha256", std::string(64, 'f')}}}}};
  std::vector<std::string> payloads = {plain.dump(), "", "[]", "{", plain.dump() + "x"};
  const std::vector<json> values = {
      nullptr,        true,           7, -7, 4294967296, 2.5, "seven", json::array(),
      json::object(), plain["agents"]};
  for (const auto& [key, value] : plain.items()) {
    json without = plain;
    without.erase(key);
    payloads.push_back(without.dump());
    for (const json& other : values) {
      json changed = plain;
      changed[key] = other;
      payloads.push_back(changed.dump());
    }
    std::string text = plain.dump();
    const std::string member = "\"" + key + "\":";
    const std::size_t at = text.find(member);
    payloads.push_back(text.substr(0, at) + member + "1," + text.substr(at));  // twice
  }
  json unknown = plain;
  unknown["later_member"] = {1, 2};
  payloads.push_back(unknown.dump());
  json changed_document = plain;
  changed_document["document"]["title"] = "U";
  payloads.push_back(changed_document.dump());
  std::size_t read = 0;
  for (const std::string& payload : payloads) {
    ledger::Entry entry;
    entry.seq = 7;
    entry.kind = ledger::EntryKind::kClaimAmended;
    entry.claim_id = "c";
    entry.payload = payload;
    RegisteredVersion got;
    RegisteredVersion want;
    const ledger::Status got_status = registered_version_of(entry, "ledger.db", &got);
    const ledger::Status want_status = expected_version(entry, &want);
    EXPECT_EQ(describe(got_status, got), describe(want_status, want)) << payload;
    if (got_status.ok()) {
      ++read;
      EXPECT_TRUE(identical_json(got.document, want.document)) << payload;
      EXPECT_EQ(got.seq, 7u);
    } else {
      EXPECT_EQ(got_status.bad_seq(), std::optional<std::uint64_t>(7));
    }
  }
  EXPECT_GT(read, 3u);
}

}  // namespace
}  // namespace proofline::claims
