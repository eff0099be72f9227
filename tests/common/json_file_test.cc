#include "common/json_file.h"

#include <gtest/gtest.h>

#include "common/input_error.h"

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
  // Line 3, column 12 is the 'r' that should have been a ',' or '}'.
  const std::string message = error_of("{\n  \"id\": \"x\",\n  \"title\": 1 r\n}");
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

TEST(JsonFile, TypePhrases) {
  EXPECT_EQ(json_type_phrase(nlohmann::json::parse("\"s\"")), "a string");
  EXPECT_EQ(json_type_phrase(nlohmann::json::parse("1.5")), "a number");
  EXPECT_EQ(json_type_phrase(nlohmann::json::parse("[]")), "an array");
}

}  // namespace
}  // namespace proofline
