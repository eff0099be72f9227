#include "src/common/json_reader.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "src/common/error.h"

namespace proofline {
namespace {

using nlohmann::json;

// The message of the InputError `read` throws, or "no error".
template <typename Read>
std::string error_of(Read read) {
  try {
    read();
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(JsonPath, SpellsPlainKeysWithDotsAndOthersQuotedInBrackets) {
  const JsonPath path = JsonPath().key("rebuilds").index(0).key("agent");
  EXPECT_EQ(path.text(), "$.rebuilds[0].agent");
  EXPECT_EQ(JsonPath().key("sigma-min_2").text(), "$.sigma-min_2");
  EXPECT_EQ(JsonPath().key("odd key").text(), "$[\"odd key\"]");
  EXPECT_EQ(JsonPath().key("2x").text(), "$[\"2x\"]");
  EXPECT_EQ(JsonPath().key("").text(), "$[\"\"]");
  EXPECT_EQ(JsonPath().key("a\"b").text(), "$[\"a\\\"b\"]");
}

TEST(JsonReader, MissingKeyNamesTheObjectAndTheKey) {
  const json document = json::parse(R"({"rule": {"confirmed": "x > 1"}})");
  const JsonReader root(document, "c.json");
  EXPECT_EQ(error_of([&] { root.at("rule").at("broken"); }),
            "c.json: $.rule: expected the key \"broken\", found no such key");
}

TEST(JsonReader, WrongTypeNamesThePathWhatWasExpectedAndWhatWasFound) {
  const json document = json::parse(R"({"rebuilds": [{"agent": 7}], "ok": "yes"})");
  const JsonReader root(document, "c.json");
  EXPECT_EQ(error_of([&] { root.at("rebuilds")[0].require<std::string>("agent"); }),
            "c.json: $.rebuilds[0].agent: expected a string, found an integer");
  EXPECT_EQ(error_of([&] { root.require<bool>("ok"); }),
            "c.json: $.ok: expected true or false, found a string");
  EXPECT_EQ(error_of([&] { root.require<double>("ok", "the gain"); }),
            "c.json: $.ok: expected the gain, found a string");
  EXPECT_EQ(error_of([&] { root.at("rebuilds").expect_object("a roster object"); }),
            "c.json: $.rebuilds: expected a roster object, found an array");
}

TEST(JsonReader, ReadsTypedValuesAndOptionalMembers) {
  const json document = json::parse(
      R"({"name": "arm", "on": true, "gain": 0.25, "count": -3, "big": 9007199254740993})");
  const JsonReader root(document, "j.json");
  EXPECT_EQ(root.require<std::string>("name"), "arm");
  EXPECT_TRUE(root.require<bool>("on"));
  EXPECT_EQ(root.require<double>("gain"), 0.25);
  EXPECT_EQ(root.require<double>("count"), -3.0);  // an integer is a number too
  EXPECT_EQ(root.require<std::int64_t>("count"), -3);
  EXPECT_EQ(root.require<std::int64_t>("big"), std::int64_t{9007199254740993});
  EXPECT_EQ(root.optional<std::string>("absent"), std::nullopt);
  EXPECT_EQ(root.optional<std::string>("name"), std::optional<std::string>("arm"));
  EXPECT_FALSE(root.find("absent").has_value());
  EXPECT_EQ(root.find("gain")->path().text(), "$.gain");
}

TEST(JsonReader, NumberAsIntegerIsRefused) {
  const json document = json::parse(R"({"n": 2.5})");
  EXPECT_EQ(error_of([&] { JsonReader(document, "j.json").require<std::int64_t>("n"); }),
            "j.json: $.n: expected an integer, found a number");
}

TEST(JsonReader, IntegerBeyondInt64IsRefused) {
  const json document = json::parse(R"({"n": 18446744073709551615})");
  EXPECT_EQ(error_of([&] { JsonReader(document, "j.json").require<std::int64_t>("n"); }),
            "j.json: $.n: expected an integer below 2^63, found 18446744073709551615");
}

TEST(JsonReader, NonFiniteNumberIsRefusedAsADouble) {
  // Not from JSON text, but a document built in memory can hold one.
  const json document = {{"x", std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(error_of([&] { JsonReader(document, "m").require<double>("x"); }),
            "m: $.x: expected a finite number, found a number");
}

TEST(JsonReader, UnknownKeyIsNamedWithTheAllowedOnes) {
  const json document = json::parse(R"({"confirmed": "a", "confimed": "b"})");
  EXPECT_EQ(error_of([&] {
              JsonReader(document, "c.json").expect_keys({"let", "confirmed"});
            }),
            "c.json: $.confimed: expected one of the keys let, confirmed, found an unknown key "
            "\"confimed\"");
  EXPECT_EQ(error_of([&] {
              JsonReader(document, "c.json").expect_keys({"confirmed", "confimed"});
            }),
            "no error");
}

TEST(JsonReader, KeysThatAreNotPlainNamesAreQuotedInMessages) {
  const json document = json::parse(R"({"metrics": {"sigma arm": "x"}})");
  EXPECT_EQ(error_of([&] { JsonReader(document, "r").at("metrics").require<double>("sigma arm"); }),
            "r: $.metrics[\"sigma arm\"]: expected a finite number, found a string");
}

TEST(JsonReader, FailPrefixesOriginAndPath) {
  const json document = json::parse(R"([1, [2, 3]])");
  EXPECT_EQ(error_of([&] { JsonReader(document, "a.json")[1][0].fail("too small"); }),
            "a.json: $[1][0]: too small");
}

}  // namespace
}  // namespace proofline
