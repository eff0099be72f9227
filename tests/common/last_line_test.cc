#include "src/common/last_line.h"

#include <gtest/gtest.h>

namespace proofline {
namespace {

TEST(LastLine, IsTheLastLineWithTextWithoutTrailingWhiteSpace) {
  EXPECT_EQ(last_line("starting\nerror: no such file\n\n  \t\n"), "error: no such file");
}

TEST(LastLine, KeepsTheLeadingWhiteSpaceOfThatLine) {
  EXPECT_EQ(last_line("Traceback:\n  File \"x.py\", line 3\r\n"), "  File \"x.py\", line 3");
}

TEST(LastLine, OfOneLineWithoutNewlineIsThatLine) { EXPECT_EQ(last_line("done"), "done"); }

TEST(LastLine, OfBlankTextIsEmpty) {
  EXPECT_EQ(last_line(""), "");
  EXPECT_EQ(last_line(" \n\t\r\n"), "");
}

TEST(WholeWords, KeepsALineWithinTheLimitWhole) {
  const std::string line(300, 'x');
  EXPECT_EQ(whole_words(line, 300), line);
}

TEST(WholeWords, CutsBeforeAWordAndSaysHowMuchWasLeftOut) {
  // "alpha beta gamma": a limit inside "gamma" keeps "alpha beta" and counts the rest.
  EXPECT_EQ(whole_words("alpha beta gamma", 13), "alpha beta ... (6 more bytes)");
}

TEST(WholeWords, NeverCutsInsideAUtf8Character) {
  // "σσσσ" is 8 bytes; a limit of 3 falls inside the second σ.
  EXPECT_EQ(whole_words("\xcf\x83\xcf\x83\xcf\x83\xcf\x83", 3), "\xcf\x83 ... (6 more bytes)");
}

}  // namespace
}  // namespace proofline
