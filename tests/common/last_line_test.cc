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

}  // namespace
}  // namespace proofline
