// Which verdicts decide their job, and their keys (src/claims/verdict_key.h), against
// an independent computation: schema 3's own rule run by SQLite's json_extract over
// the canonical payload (the rule schema-3 files were keyed by, so migrated files
// and new entries agree), and the reader's check of a stored key.
#include "src/claims/verdict_key.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <memory>
#include <optional>
#include <string>

#include "src/common/canonical_json.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

struct Closer {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};

// Schema 3's key of a verdict payload as SQLite computes it (src/ledger/schema_v3.sql's
// CHECK, kind 'verdict'): the text of json_extract's three-path array for a decisive
// verdict of a job, nothing otherwise.
std::optional<std::string> sqlite_key(const json& payload) {
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open(":memory:", &raw), SQLITE_OK);
  std::unique_ptr<sqlite3, Closer> db(raw);
  sqlite3_stmt* query = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db.get(),
                               "SELECT CASE WHEN json_extract(?1, '$.inputs_key') IS NOT NULL AND "
                               "json_extract(?1, '$.verdict') <> 'ERROR' THEN json_extract(?1, "
                               "'$.claim_version', '$.inputs_key', '$.rerun_of') END",
                               -1, &query, nullptr),
            SQLITE_OK);
  const std::string text = canonical_json(payload);
  sqlite3_bind_text(query, 1, text.c_str(), -1, SQLITE_TRANSIENT);
  EXPECT_EQ(sqlite3_step(query), SQLITE_ROW);
  std::optional<std::string> key;
  if (sqlite3_column_type(query, 0) != SQLITE_NULL) {
    key = reinterpret_cast<const char*>(sqlite3_column_text(query, 0));
  }
  sqlite3_finalize(query);
  return key;
}

TEST(VerdictKeyTest, KeysAreSchema3sRuleForEveryKindOfPayload) {
  const json payloads[] = {
      {{"claim_version", 1}, {"inputs_key", "k"}, {"verdict", "CONFIRMED"}, {"rerun_of", nullptr}},
      {{"claim_version", 2}, {"inputs_key", "k"}, {"verdict", "BROKEN"}, {"rerun_of", 17}},
      {{"claim_version", 1}, {"inputs_key", "k"}, {"verdict", "INCONCLUSIVE"}},
      {{"claim_version", 1}, {"inputs_key", "k"}, {"verdict", "ERROR"}, {"rerun_of", nullptr}},
      {{"claim_version", 1}, {"inputs_key", "k"}, {"verdict", nullptr}},
      {{"claim_version", 1}, {"inputs_key", "k"}},
      {{"claim_version", 1}, {"inputs_key", nullptr}, {"verdict", "CONFIRMED"}},
      {{"verdict", "BROKEN"}, {"note", "no job"}},
      // Keys that JSON escapes, values that are not strings, and names that are no verdict.
      {{"claim_version", 1}, {"inputs_key", "k\"\t\u00e9\\\x01"}, {"verdict", "CONFIRMED"}},
      {{"claim_version", 1},
       {"inputs_key", "k"},
       {
           "verdict",
           "ERROR",
       },
       {"rerun_of", 1.5}},
      {{"inputs_key", {{"nested", {1, 2.5, "x"}}}}, {"verdict", 7}},
      {{"claim_version", 1.5}, {"inputs_key", 3}, {"verdict", "garbage"}, {"rerun_of", true}},
      {{"claim_version", 1}, {"inputs_key", "k"}, {"verdict", "error"}},
      {{"claim_version", 1}, {"inputs_key", "k"}, {"verdict", json::array({"ERROR"})}},
      json::array({1, 2}),
      json("ERROR"),
  };
  int decisive = 0;
  for (const json& payload : payloads) {
    const std::optional<ledger::UniqueKey> key = verdict_unique_key(payload);
    const std::optional<std::string> expected = sqlite_key(payload);
    EXPECT_EQ(key.has_value(), expected.has_value()) << payload;
    EXPECT_EQ(decides_job(payload), expected.has_value()) << payload;
    if (key && expected) {
      EXPECT_EQ(key->text, *expected) << payload;
      ++decisive;
    }
  }
  EXPECT_EQ(decisive, 8);
}

TEST(VerdictKeyTest, EveryDecisiveKeyOfAJobStartsWithItsPrefixAndNoOtherJobsDoes) {
  const std::string prefix = decisive_key_prefix(1, "k\"");
  for (const json& rerun_of : {json(nullptr), json(0), json(123456)}) {
    const auto key = verdict_unique_key({{"claim_version", 1},
                                         {"inputs_key", "k\""},
                                         {"verdict", "BROKEN"},
                                         {"rerun_of", rerun_of}});
    ASSERT_TRUE(key.has_value());
    EXPECT_EQ(key->text.rfind(prefix, 0), 0u) << key->text;
  }
  for (const auto& [version, inputs] :
       {std::pair{10, "k\""}, std::pair{1, "k\"x"}, std::pair{1, "k"}, std::pair{2, "k\""}}) {
    const auto key = verdict_unique_key(
        {{"claim_version", version}, {"inputs_key", inputs}, {"verdict", "CONFIRMED"}});
    ASSERT_TRUE(key.has_value());
    EXPECT_NE(key->text.rfind(prefix, 0), 0u) << key->text;
  }
}

TEST(VerdictKeyTest, AReaderRefusesAStoredKeyTheEntrysPayloadDoesNotGive) {
  const json decisive = {
      {"claim_version", 1}, {"inputs_key", "k"}, {"verdict", "CONFIRMED"}, {"rerun_of", nullptr}};
  const json error = {{"claim_version", 1}, {"inputs_key", "k"}, {"verdict", "ERROR"}};
  ledger::Entry entry;
  entry.seq = 41;
  entry.claim_id = "c";
  entry.kind = ledger::EntryKind::kVerdict;
  entry.unique_key = verdict_unique_key(decisive);
  EXPECT_TRUE(check_verdict_key(entry, decisive, "l.db").ok());
  for (const auto& [payload, stored] :
       {std::pair{decisive, std::optional<ledger::UniqueKey>()},
        std::pair{decisive, std::optional<ledger::UniqueKey>({"[1,\"k\",7]"})},
        std::pair{error, std::optional<ledger::UniqueKey>({"[1,\"k\",null]"})}}) {
    entry.unique_key = stored;
    const ledger::Status status = check_verdict_key(entry, payload, "l.db");
    EXPECT_TRUE(status.is_corruption()) << payload;
    EXPECT_EQ(status.bad_seq(), std::optional<std::uint64_t>(41));
    EXPECT_EQ(status.message().rfind(
                  "l.db: ledger entry 41 (verdict of claim \"c\"): stored unique key", 0),
              0u)
        << status.message();
  }
  entry.unique_key.reset();
  EXPECT_TRUE(check_verdict_key(entry, error, "l.db").ok());
}

}  // namespace
}  // namespace proofline::claims
