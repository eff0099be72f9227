// Numbers and counts as the programs print them: no sign on zero in JSON, three
// significant digits for timings, "1 claim", and no "+ -" in ffsm factorize.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "cli/command_registry.h"

namespace proofline::cli {
namespace {

TEST(JsonText, NegativeZeroIsWrittenAsZeroAtAnyDepth) {
  const nlohmann::json document = {{"a", -0.0}, {"b", {1.5, -0.0, -2.0}}, {"c", {{"d", -0.0}}}};
  ASSERT_TRUE(std::signbit(document["a"].get<double>()));  // what nlohmann would print as -0.0
  const std::string text = json_text(document, -1);
  EXPECT_EQ(text.find("-0"), std::string::npos) << text;
  EXPECT_EQ(nlohmann::json::parse(text)["b"][2], -2.0);
}

TEST(SecondsText, ThreeSignificantDigits) {
  EXPECT_EQ(seconds_text(0.0123456), "0.0123 s");
  EXPECT_EQ(seconds_text(1.23456), "1.23 s");
  EXPECT_EQ(seconds_text(123.456), "123 s");
}

TEST(CountText, SingularForOne) {
  EXPECT_EQ(count_text(1, "claim"), "1 claim");
  EXPECT_EQ(count_text(0, "claim"), "0 claims");
  EXPECT_EQ(count_text(2, "entry", "entries"), "2 entries");
}

TEST(FfsmFactorize, ANegativeCoefficientIsWrittenWithAMinusOperator) {
  cli_test::ScratchDirectory dir("cli-format");
  const cli_test::Outcome run =
      cli_test::shell(dir, cli_test::bin("ffsm") + " factorize --samples 40");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out.find("+ -"), std::string::npos) << run.out;
  // With the default model D5/A2 > 0 enters with a minus sign: "c2 + ...*c23 - ...*s234".
  EXPECT_NE(run.out.find("*c23 - "), std::string::npos) << run.out;
}

}  // namespace
}  // namespace proofline::cli
