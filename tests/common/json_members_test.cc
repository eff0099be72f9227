// for_each_member against nlohmann::json::parse: the same members with the same
// values, in the text's order, and false for anything that is not one object with
// each key once.
#include "src/common/json_members.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace proofline {
namespace {

using nlohmann::json;

TEST(JsonMembers, EachMemberComesWithTheValueTheParserBuilds) {
  const std::string text =
      R"({"b": [1, {"x": null}, "s"], "a": -3, "c": {"d": {"e": [[]]}}, "u": 18446744073709551615,
          "f": 2.5, "t": true, "n": null, "s": "é\n", "o": {}})";
  std::vector<std::pair<std::string, json>> members;
  EXPECT_TRUE(for_each_member(text, [&](const std::string& key, json&& value) {
    members.emplace_back(key, std::move(value));
    return true;
  }));
  const json whole = json::parse(text);
  ASSERT_EQ(members.size(), whole.size());
  const std::vector<std::string> order = {"b", "a", "c", "u", "f", "t", "n", "s", "o"};
  for (std::size_t i = 0; i < members.size(); ++i) {
    EXPECT_EQ(members[i].first, order[i]);
    EXPECT_EQ(members[i].second, whole.at(members[i].first)) << members[i].first;
    EXPECT_EQ(members[i].second.type(), whole.at(members[i].first).type()) << members[i].first;
  }
  EXPECT_TRUE(for_each_member("{}", [](const std::string&, json&&) { return false; }));
}

TEST(JsonMembers, AnythingButOneObjectWithEachKeyOnceIsRefused) {
  auto accept = [](const std::string&, json&&) { return true; };
  for (const char* text : {"", "[]", "[{}]", "1", "\"x\"", "null", "{", "{} {}", "{}x",
                           R"({"a": 1, "a": 2})", R"({"a": 1,})", R"({"a": [1}})"}) {
    EXPECT_FALSE(for_each_member(text, accept)) << text;
  }
  // The same key in two nested objects is no repetition.
  EXPECT_TRUE(for_each_member(R"({"a": {"k": 1}, "b": {"k": 2}})", accept));
  // A member that says stop ends the read.
  int calls = 0;
  EXPECT_FALSE(for_each_member(R"({"a": 1, "b": 2})", [&](const std::string&, json&&) {
    ++calls;
    return false;
  }));
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace proofline
