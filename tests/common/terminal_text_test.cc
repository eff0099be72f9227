// visible_text and VisibleTextBuffer against the Unicode code points they must
// escape (written out here as UTF-8 bytes, independently of the decoder) and the
// ones they must keep, including sequences split across writes.
#include "src/common/terminal_text.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace proofline {
namespace {

TEST(VisibleText, C0ControlsAndDelAreEscapedTabAndTextKept) {
  EXPECT_EQ(visible_text("a\x1b]52;c;ZXZp\x07z"), "a\\x1b]52;c;ZXZp\\x07z");
  EXPECT_EQ(visible_text("over\rwrite"), "over\\rwrite");
  EXPECT_EQ(visible_text(std::string("nul\0x", 5)), "nul\\x00x");
  EXPECT_EQ(visible_text("del\x7f"), "del\\u007f");
  EXPECT_EQ(visible_text("a\tb"), "a\tb");
  EXPECT_EQ(visible_text("line\nnext"), "line\\nnext");
  EXPECT_EQ(visible_text("line\nnext", Lines::kKeep), "line\nnext");
  EXPECT_EQ(visible_text("back\\slash"), "back\\slash");
}

TEST(VisibleText, C1ControlsAndBidiControlsAreEscapedOtherCharactersKept) {
  EXPECT_EQ(visible_text("\xc2\x9b"
                         "31m"),
            "\\u009b31m");  // U+009B CSI
  EXPECT_EQ(visible_text("\xc2\x80\xc2\x9f"), "\\u0080\\u009f");
  EXPECT_EQ(visible_text("\xc2\xa0"), "\xc2\xa0");  // U+00A0 is text
  EXPECT_EQ(visible_text("\xe2\x80\xaa\xe2\x80\xae"), "\\u202a\\u202e");
  EXPECT_EQ(visible_text("\xe2\x81\xa6x\xe2\x81\xa9"), "\\u2066x\\u2069");
  EXPECT_EQ(visible_text("\xe2\x80\x8e\xe2\x80\x8f\xd8\x9c"), "\\u200e\\u200f\\u061c");
  EXPECT_EQ(visible_text("\xe2\x80\xa8"), "\\u2028");
  EXPECT_EQ(visible_text("\xe2\x80\xaf"), "\xe2\x80\xaf");  // U+202F narrow no-break space
  EXPECT_EQ(visible_text("\xe2\x81\xaa"), "\xe2\x81\xaa");  // U+206A is not an isolate
  EXPECT_EQ(visible_text("σ ≥ 2 😀"), "σ ≥ 2 😀");
}

TEST(VisibleText, BytesThatAreNotUtf8AreEscapedOneByOne) {
  EXPECT_EQ(visible_text("\xff"), "\\xff");
  EXPECT_EQ(visible_text("\xc0\xaf"), "\\xc0\\xaf");                    // overlong '/'
  EXPECT_EQ(visible_text("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");           // overlong
  EXPECT_EQ(visible_text("\xed\xa0\x80"), "\\xed\\xa0\\x80");           // a surrogate
  EXPECT_EQ(visible_text("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // past U+10FFFF
  EXPECT_EQ(visible_text("cut \xe2\x80"), "cut \\xe2\\x80");
}

TEST(VisibleText, IsIdempotentAndNeedsEscapingAgrees) {
  for (const std::string text :
       {"plain", "\x1b[2J", "\xe2\x80\xae", "\xff\xfe", "a\nb", "\\x1b literal"}) {
    const std::string once = visible_text(text);
    EXPECT_EQ(visible_text(once), once) << once;
    EXPECT_EQ(needs_escaping(text), once != text) << once;
    EXPECT_FALSE(needs_escaping(once)) << once;
  }
}

TEST(VisibleTextBuffer, EscapesWhatIsWrittenThroughItEvenWhenSplit) {
  std::ostringstream sink;
  {
    std::ostream out(sink.rdbuf());
    const VisibleTextGuard guard(out);
    out << "a\xe2";
    out.flush();  // the sequence is incomplete: held
    out << "\x80\xae"
        << "b\n"
        << '\x1b' << "[31m"
        << "\xc2";
    out << '\x9b' << "end\xe2\x80";  // a sequence that never completes
  }
  EXPECT_EQ(sink.str(), "a\\u202eb\n\\x1b[31m\\u009bend\\xe2\\x80");
}

}  // namespace
}  // namespace proofline
