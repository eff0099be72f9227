// Output hygiene against a hostile claim author and a hostile agent, run as real
// processes: every control sequence (an OSC 52 clipboard write, a C1 CSI, a cursor
// return) and every bidi control that reaches `run`, `status`, `show`, `diff`,
// `log`, an error line, CLAIMS.md, the HTML report or an SVG plot arrives as a
// visible escape; the ledger keeps the bytes as they were (read back through JSON,
// parsed by python3); each SVG stays well-formed XML (python3's parser and xmllint).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

// Bytes that must never reach a terminal or a page unescaped.
const char* const kOsc52 = "\x1b]52;c;ZXZpbA==\x07";
const char* const kCsi = "\xc2\x9b";           // U+009B, the C1 control sequence introducer
const char* const kOverride = "\xe2\x80\xae";  // U+202E RIGHT-TO-LEFT OVERRIDE
const char* const kIsolate = "\xe2\x81\xa6";   // U+2066 LEFT-TO-RIGHT ISOLATE

// The first hostile byte sequence in `text`, described; "" when there is none.
std::string hostile_byte(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f)
      return "C0 control " + std::to_string(c) + " at byte " + std::to_string(i);
    if (c == 0xc2 && i + 1 < text.size()) {
      const unsigned char next = static_cast<unsigned char>(text[i + 1]);
      if (next >= 0x80 && next <= 0x9f) return "C1 control at byte " + std::to_string(i);
    }
    if (c == 0xe2 && i + 2 < text.size()) {
      const unsigned char b1 = static_cast<unsigned char>(text[i + 1]);
      const unsigned char b2 = static_cast<unsigned char>(text[i + 2]);
      if ((b1 == 0x80 && b2 >= 0xaa && b2 <= 0xae) || (b1 == 0x81 && b2 >= 0xa6 && b2 <= 0xa9))
        return "bidi control at byte " + std::to_string(i);
    }
  }
  return "";
}

// A JSON string literal for a claim file holding the hostile characters.
std::string hostile_json(const std::string& word) {
  return word +
         " \\u001b]52;c;ZXZpbA==\\u0007 \\u009b31m \\u202eevil\\u202c \\u2066x\\u2069 \\r "
         "\\u007f";
}

class OutputHygieneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // A rebuild agent that names its x axis with control sequences (it reaches the
    // plots), and a failing agent whose stderr carries them (it reaches the reason).
    write_file(
        dir_.file("hostile.sh"),
        "#!/bin/sh\n"
        "printf '%s\\n' '{\"protocol\": 1, \"agent\": {\"name\": \"hostile\", \"version\": \"1\"}, "
        "\"metrics\": {\"y\": {\"x_name\": \"" +
            hostile_json("alpha") + "\", \"x\": [1, 2], \"y\": [1.0, 3.0]}}, \"checks\": []}'\n");
    write_file(dir_.file("crash.sh"),
               "#!/bin/sh\n"
               "printf 'boom \\033]52;c;ZXZpbA==\\007 \\302\\233 \\342\\200\\256 gone\\r\\n' >&2\n"
               "exit 3\n");
    ::chmod(dir_.file("hostile.sh").c_str(), 0755);
    ::chmod(dir_.file("crash.sh").c_str(), 0755);
    write_file(dir_.file("evil.json"), claim_text("evil", "hostile.sh", "2"));
    write_file(dir_.file("crash.json"), claim_text("crash", "crash.sh", "2"));
    write_file(dir_.file("reason.txt"),
               std::string("tightened ") + kOsc52 + " " + kCsi + " " + kOverride + " " + kIsolate);
  }

  static std::string claim_text(const std::string& id, const std::string& agent,
                                const std::string& threshold) {
    return "{\"id\": \"" + id + "\", \"title\": \"" + hostile_json("title") +
           "\", \"statement\": \"" + hostile_json("statement") +
           "\", \"metrics\": {\"y\": \"series\"}, \"rule\": {\"let\": {\"gain\": \"last(y) / "
           "first(y)\"}, \"confirmed\": \"gain >= " +
           threshold + "\", \"broken\": \"gain < " + threshold +
           "\"}, \"rebuilds\": [{\"agent\": \"./" + agent +
           "\"}], \"skeptics\": [], \"quorum\": 1}\n";
  }

  void expect_clean(const Outcome& run, const std::string& what) {
    EXPECT_EQ(hostile_byte(run.out), "") << what << " stdout:\n" << run.out;
    EXPECT_EQ(hostile_byte(run.err), "") << what << " stderr:\n" << run.err;
  }

  ScratchDirectory dir_{"cli-hygiene"};
};

TEST_F(OutputHygieneTest, TerminalCommandsShowHostileTextAsVisibleEscapes) {
  Outcome run = proofline(dir_, "register evil.json crash.json");
  ASSERT_EQ(run.status, 0) << run.err;
  expect_clean(run, "register");
  run = proofline(dir_, "run");
  EXPECT_EQ(run.status, 1) << "the crashing agent is an ERROR: " << run.err;
  expect_clean(run, "run");
  // The agent's stderr is in the reason, escaped where the terminal sees it.
  EXPECT_NE(run.out.find("boom \\x1b]52;c;ZXZpbA==\\x07 \\u009b \\u202e gone"), std::string::npos)
      << run.out;

  for (const char* command : {"status", "status --json", "show evil", "show crash",
                              "show evil --json", "log", "log --json", "diff ledger --from 0"}) {
    run = proofline(dir_, command);
    EXPECT_EQ(run.status, 0) << command << ": " << run.err;
    expect_clean(run, command);
  }
  // JSON output stays JSON: the escapes it gets are JSON's own.
  for (const char* command : {"status --json", "show evil --json", "log --json"}) {
    run = shell(dir_, bin("proofline") + " " + command + " | python3 -m json.tool >/dev/null");
    EXPECT_EQ(run.status, 0) << command << ": " << run.err;
  }
  run = proofline(dir_, "show evil");
  EXPECT_NE(run.out.find("title \\x1b]52;c;ZXZpbA==\\x07 \\u009b31m \\u202eevil\\u202c"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("\\r"), std::string::npos) << "a carriage return is shown, not obeyed";

  // An amendment's reason.
  write_file(dir_.file("evil.json"), claim_text("evil", "hostile.sh", "2.5"));
  run = proofline(dir_, "amend evil.json --reason \"$(cat reason.txt)\"");
  ASSERT_EQ(run.status, 0) << run.err;
  expect_clean(run, "amend");
  for (const char* command : {"show evil", "diff claim evil", "diff claim evil --json", "status"}) {
    run = proofline(dir_, command);
    EXPECT_EQ(run.status, 0) << command << ": " << run.err;
    expect_clean(run, command);
  }
  run = proofline(dir_, "diff claim evil");
  EXPECT_NE(run.out.find("tightened \\x1b]52;c;ZXZpbA==\\x07 \\u009b \\u202e \\u2066"),
            std::string::npos)
      << run.out;

  // An error line naming hostile input.
  run = proofline(dir_, "show \"$(cat reason.txt)\"");
  EXPECT_EQ(run.status, 2);
  expect_clean(run, "show with a hostile id");
  EXPECT_NE(run.err.find("\\x1b]52"), std::string::npos) << run.err;
}

TEST_F(OutputHygieneTest, TheLedgerKeepsTheBytesAsTheyWere) {
  ASSERT_EQ(proofline(dir_, "register evil.json crash.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 1);
  write_file(dir_.file("evil.json"), claim_text("evil", "hostile.sh", "2.5"));
  ASSERT_EQ(proofline(dir_, "amend evil.json --reason \"$(cat reason.txt)\"").status, 0);
  // JSON's \u escapes mean the characters themselves: python3 decodes what is stored.
  write_file(
      dir_.file("check.py"),
      "import json, sys\n"
      "entries = json.load(open('log.json'))\n"
      "titles = [e['payload']['document']['title'] for e in entries\n"
      "          if e['kind'].startswith('claim') and e['claim_id'] == 'evil']\n"
      "assert titles, 'no claim entry'\n"
      "want = 'title \\x1b]52;c;ZXZpbA==\\x07 \\x9b31m \\u202eevil\\u202c \\u2066x\\u2069 \\r "
      "\\x7f'\n"
      "assert titles[0] == want, repr(titles[0])\n"
      "reasons = [e['payload'].get('reason') for e in entries if e['kind'].startswith('claim')]\n"
      "assert open('reason.txt', encoding='utf-8').read() in reasons, reasons\n"
      "stderr = [e['payload']['provenance']['stderr_tail'] for e in entries\n"
      "          if e['kind'] == 'verdict' and e['claim_id'] == 'crash']\n"
      "assert stderr and '\\x1b]52;c;' in stderr[0] and '\\u202e' in stderr[0], stderr\n"
      "print('ok')\n");
  const Outcome log = proofline(dir_, "log --json > log.json && python3 check.py");
  EXPECT_EQ(log.status, 0) << log.err << log.out;
  EXPECT_EQ(log.out, "ok\n");
}

TEST_F(OutputHygieneTest, ReportsEscapeHostileTextAndPlotsStayWellFormedXml) {
  // A ledger path that tries to break out of HTML and of a code fence.
  const std::string sub = "led<b>ger`` &x";
  std::filesystem::create_directories(dir_.file(sub));
  const std::string ledger = "'" + sub + "/p<i>.db'";
  ASSERT_EQ(proofline(dir_, "--ledger " + ledger + " register evil.json crash.json").status, 0);
  ASSERT_EQ(proofline(dir_, "--ledger " + ledger + " run").status, 1);
  write_file(dir_.file("evil.json"), claim_text("evil", "hostile.sh", "2.5"));
  ASSERT_EQ(
      proofline(dir_, "--ledger " + ledger + " amend evil.json --reason \"$(cat reason.txt)\"")
          .status,
      0);
  ASSERT_EQ(proofline(dir_, "--ledger " + ledger + " run").status, 1);
  Outcome run = proofline(dir_, "--ledger " + ledger + " report --html --output CLAIMS.html");
  ASSERT_EQ(run.status, 0) << run.err;
  run = proofline(dir_, "--ledger " + ledger + " report");
  ASSERT_EQ(run.status, 0) << run.err;

  const std::string markdown = read_file(dir_.file("CLAIMS.md"));
  const std::string html = read_file(dir_.file("CLAIMS.html"));
  EXPECT_EQ(hostile_byte(markdown), "");
  EXPECT_EQ(hostile_byte(html), "");
  EXPECT_NE(markdown.find("\\\\x1b\\]52"), std::string::npos) << "escaped, and visible";
  EXPECT_EQ(html.find("<b>ger"), std::string::npos) << "the ledger path opened a tag";
  EXPECT_EQ(html.find("<i>.db"), std::string::npos) << "the ledger path opened a tag";
  EXPECT_NE(html.find("led&lt;b&gt;ger"), std::string::npos);

  int plots = 0;
  for (const auto& file : std::filesystem::directory_iterator(dir_.file("plots"))) {
    if (file.path().extension() != ".svg") continue;
    ++plots;
    const std::string svg = read_file(file.path().string());
    EXPECT_EQ(hostile_byte(svg), "") << file.path();
    const Outcome parsed = shell(dir_,
                                 "python3 -c 'import sys, xml.dom.minidom; "
                                 "xml.dom.minidom.parse(sys.argv[1])' '" +
                                     file.path().string() + "'");
    EXPECT_EQ(parsed.status, 0) << file.path() << ": " << parsed.err;
    if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
      const Outcome lint = shell(dir_, "xmllint --noout '" + file.path().string() + "'");
      EXPECT_EQ(lint.status, 0) << lint.err;
    }
  }
  EXPECT_GT(plots, 0);
  bool axis_named = false;
  for (const auto& file : std::filesystem::directory_iterator(dir_.file("plots"))) {
    axis_named |= read_file(file.path().string()).find("alpha \\x1b]52") != std::string::npos;
  }
  EXPECT_TRUE(axis_named) << "the agent's x_name reaches a plot, escaped";
}

}  // namespace
}  // namespace proofline::cli_test
