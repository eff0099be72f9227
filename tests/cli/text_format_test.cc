// Numbers and counts as the programs print them: no sign on zero in JSON, three
// significant digits for timings, "1 claim", no "+ -" in ffsm factorize, and no
// "-0" in any ffsm command's JSON, text or CSV at a configuration where det J is -0.0.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>

#include "src/cli/command_registry.h"
#include "tests/cli/cli_run.h"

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

// A zero with a sign, as %g or nlohmann print it: "-0", "-0.0", "-0e+00", not "-0.5".
bool has_signed_zero(const std::string& text) {
  static const std::regex kSignedZero(R"((^|[^0-9.eE])-0(\.0*)?([eE][-+]?0+)?([^0-9.eE]|$))");
  return std::regex_search(text, kSignedZero);
}

TEST(SignedZero, TheDetectorSeesWhatPrintfAndNlohmannWrite) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "det %.6g m", -0.0);
  EXPECT_TRUE(has_signed_zero(buffer)) << buffer;
  EXPECT_TRUE(has_signed_zero(nlohmann::json{{"a", -0.0}}.dump()));
  EXPECT_FALSE(has_signed_zero("x -0.5, -0.0123, 10-0, 1e-05"));
}

TEST(FfsmOutput, NoCommandPrintsASignOnZero) {
  cli_test::ScratchDirectory dir("cli-format");
  // At q = 0 the elbow is straight: det J and several σ are ±0 (which sign depends
  // on rounding); the neutral study sweeps exactly such configurations.
  const std::string zero = " --q 0 0 0 0 0 0";
  const std::vector<std::string> commands = {"conditioning" + zero,
                                             "conditioning" + zero + " --json",
                                             "sweep --study neutral",
                                             "sweep --study neutral --json",
                                             "sweep --study neutral --csv",
                                             "map" + zero + " --axes 3 5 --resolution 4",
                                             "map" + zero + " --axes 3 5 --resolution 4 --json",
                                             "factorize --samples 40 --json",
                                             "ik --from-q 0 -1.2 0 -0.9 1.3 0 --json",
                                             "ik --from-q 0 -1.2 0 -0.9 1.3 0"};
  for (const std::string& args : commands) {
    const cli_test::Outcome run = cli_test::shell(dir, cli_test::bin("ffsm") + " " + args);
    ASSERT_LE(run.status, 1) << args << ": " << run.err;
    EXPECT_FALSE(has_signed_zero(run.out)) << "ffsm " << args << ":\n" << run.out;
  }
}

}  // namespace
}  // namespace proofline::cli
