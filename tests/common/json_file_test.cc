#include "src/common/json_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/json_reader.h"

namespace proofline {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_json_text(text, "claim.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(JsonFile, SyntaxErrorNamesLineAndColumnOfTheOffendingCharacter) {
  // Line 3 is `  "title": 1 r`; its 14th character (1-based) is the 'r' that should
  // have been a ',' or '}'.
  const std::string line3 = "  \"title\": 1 r";
  ASSERT_EQ(line3.find('r') + 1, 14u);
  const std::string message = error_of("{\n  \"id\": \"x\",\n" + line3 + "\n}");
  EXPECT_EQ(message.rfind("claim.json:3:14: ", 0), 0u) << message;
  EXPECT_NE(message.find("found 'r'"), std::string::npos) << message;
}

TEST(JsonFile, TruncatedDocumentSaysEndOfInput) {
  const std::string message = error_of("{\"id\": ");
  EXPECT_EQ(message.rfind("claim.json:1:", 0), 0u) << message;
  EXPECT_NE(message.find("end of input"), std::string::npos) << message;
}

TEST(JsonFile, TrailingCommaSaysWhatWasExpectedOnce) {
  const std::string message = error_of("{\"id\": 1,}");
  EXPECT_EQ(message.rfind("claim.json:1:", 0), 0u) << message;
  EXPECT_NE(message.find(": expected string literal, found '}'"), std::string::npos) << message;
  EXPECT_EQ(message.find("unexpected"), std::string::npos) << message;
}

TEST(JsonFile, MissingFileNamesIt) {
  try {
    read_json_file("/nonexistent/claim.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/claim.json: ", 0), 0u);
  }
}

TEST(JsonFile, DuplicateKeyIsNamedWithItsObjectsPath) {
  const std::string message = error_of(R"({"rule": {"confirmed": "a", "confirmed": "b"}})");
  EXPECT_EQ(message.rfind("claim.json: $.rule: expected each key once", 0), 0u) << message;
  EXPECT_NE(message.find("\"confirmed\" again"), std::string::npos) << message;
}

TEST(JsonFile, DuplicateKeyPathSpellsOddKeysAsJsonReaderDoes) {
  const std::string message = error_of(R"({"odd key": [0, {"": {"x": 1, "x": 2}}]})");
  const std::string path = JsonPath().key("odd key").index(1).key("").text();
  EXPECT_EQ(path, "$[\"odd key\"][1][\"\"]");
  EXPECT_EQ(message.rfind("claim.json: " + path + ": expected each key once", 0), 0u) << message;
}

TEST(JsonFile, SameKeyInTwoObjectsIsNoDuplicate) {
  EXPECT_EQ(error_of(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})"), "");
}

TEST(JsonFile, NestingBeyondTheBoundIsRefusedWithItsPath) {
  EXPECT_EQ(error_of(std::string(64, '[') + std::string(64, ']')), "");
  const std::string message = error_of(std::string(65, '[') + std::string(65, ']'));
  EXPECT_EQ(message.rfind("claim.json: $[0][0]", 0), 0u) << message;
  EXPECT_NE(message.find("expected at most 64 levels"), std::string::npos) << message;
  // 20 000 levels (what crashed register) take the same path, without recursion.
  EXPECT_NE(error_of(std::string(20000, '[') + std::string(20000, ']')).find("at most 64"),
            std::string::npos);
}

TEST(JsonFile, NumberBeyondADoubleIsRefused) {
  // DBL_MAX is about 1.797e308: 1.7e308 fits, 1e309 does not.
  EXPECT_EQ(error_of(R"({"x": [1.7e308]})"), "");
  const std::string message = error_of(R"({"x": [1, -1e999]})");
  EXPECT_EQ(message.rfind("claim.json: $.x[1]: expected a number within the range", 0), 0u)
      << message;
  EXPECT_NE(message.find("found -1e999"), std::string::npos) << message;
}

// json_text_is against its definition: parse_json_text succeeds and gives a
// document identical_json to the expected one.
bool parses_identical(const std::string& text, const nlohmann::json& expected) {
  try {
    return identical_json(parse_json_text(text, "claim.json"), expected);
  } catch (const InputError&) {
    return false;
  }
}

TEST(JsonFile, TextIsTheDocumentExactlyWhenItParsesToAnIdenticalOne) {
  const nlohmann::json expected = nlohmann::json::parse(
      R"({"id": "c", "n": 3, "m": -2, "x": 0.5, "z": 0.0, "ok": true, "none": null,
          "list": [1, "two", [3.25], {}], "nested": {"a": {"b": []}}, "text": "é\n\"q\""})");
  const std::vector<std::string> texts = {
      // the same document, spelled otherwise: white space, key order, escapes
      R"({"text":"\u00e9\n\"q\"","nested":{"a":{"b":[]}},"list":[1,"two",[3.25],{}],
          "none":null,"ok":true,"z":0.0,"x":0.5,"m":-2,"n":3,"id":"c"})",
      R"(  {"id":"c","n":3,"m":-2,"x":5e-1,"z":0e0,"ok":true,"none":null,
          "list":[1,"two",[325e-2],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""}  )",
      // a member more, a member less, a member twice (the later one as expected)
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,"extra":1,
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}}})",
      R"({"id":"x","id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      // a value of another JSON type or value: 3.0 for 3, -0.0 for 0.0, false, a string
      R"({"id":"c","n":3.0,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":-0.0,"ok":true,"none":null,
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":false,"none":null,
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":"null",
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      // arrays longer, shorter, reordered
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,
          "list":[1,"two",[3.25],{},null],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,
          "list":[1,"two",[3.25]],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,
          "list":["two",1,[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""})",
      // not one document: trailing text, truncated, empty, two documents
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,
          "list":[1,"two",[3.25],{}],"nested":{"a":{"b":[]}},"text":"é\n\"q\""} x)",
      R"({"id":"c","n":3,"m":-2,"x":0.5,"z":0.0,"ok":true,"none":null,"list":[1,"two")", "",
      "{} {}"};
  for (const std::string& text : texts) {
    EXPECT_EQ(json_text_is(text, expected), parses_identical(text, expected)) << text;
  }
  EXPECT_TRUE(json_text_is(texts[0], expected));
  EXPECT_TRUE(json_text_is(texts[1], expected));
  EXPECT_FALSE(json_text_is(texts[4], expected));  // parse_json_text refuses the repeated key
}

TEST(JsonFile, TextIsNoDocumentBeyondTheBoundsEvenWhenEqual) {
  // The expected document built without the bounds: the text is still refused.
  const std::string deep = std::string(65, '[') + std::string(65, ']');
  const nlohmann::json expected = nlohmann::json::parse(deep);
  EXPECT_FALSE(json_text_is(deep, expected));
  EXPECT_EQ(json_text_is(deep, expected), parses_identical(deep, expected));
  const std::string bound = std::string(64, '[') + std::string(64, ']');
  EXPECT_TRUE(json_text_is(bound, nlohmann::json::parse(bound)));
  EXPECT_FALSE(json_text_is(R"([1e999])", nlohmann::json::parse("[1]")));
  EXPECT_FALSE(json_text_is(R"([18446744073709551615])", nlohmann::json::parse("[-1]")));
  EXPECT_TRUE(
      json_text_is(R"([18446744073709551615])", nlohmann::json::parse("[18446744073709551615]")));
}

TEST(JsonFile, FifoAndDeviceAreRefusedWithoutReading) {
  char directory[] = "/tmp/json-file-test-XXXXXX";
  ASSERT_NE(::mkdtemp(directory), nullptr);
  const std::string fifo = std::string(directory) + "/claim.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& [path, found] :
       {std::pair<std::string, std::string>{fifo, "a FIFO"}, {"/dev/zero", "a character device"}}) {
    try {
      read_json_file(path);
      ADD_FAILURE() << path;
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()), path + ": expected a regular file, found " + found);
    }
  }
  ::unlink(fifo.c_str());
  ::rmdir(directory);
}

TEST(JsonFile, FileAboveTheSizeBoundIsRefused) {
  char path[] = "/tmp/json-file-test-XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  const std::string text = "[" + std::string(100, ' ') + "]";
  ASSERT_EQ(::write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  ::close(fd);
  EXPECT_NO_THROW(read_json_file(path, text.size()));
  try {
    read_json_file(path, text.size() - 1);
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("expected at most 101 bytes, found 102"),
              std::string::npos)
        << error.what();
  }
  ::unlink(path);
}

TEST(JsonFile, TypePhrases) {
  EXPECT_EQ(json_type_phrase(nlohmann::json::parse("\"s\"")), "a string");
  EXPECT_EQ(json_type_phrase(nlohmann::json::parse("1.5")), "a number");
  EXPECT_EQ(json_type_phrase(nlohmann::json::parse("[]")), "an array");
}

}  // namespace
}  // namespace proofline
