// What a new user trips over (issue "Everyday use 2"), each as the real program is
// run from a shell: a misspelt metric, a plain `run`, a dry run, a ledger found from
// a subfolder, option and status-name typos, `log --oneline`, the rule's margins in
// `status` and `show`, a stray JSON file among claim files, and `status --verify`.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

namespace fs = std::filesystem;

std::size_t count_of(const std::string& text, const std::string& word) {
  std::size_t count = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1))
    ++count;
  return count;
}

class EverydayUseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directory(dir_.file(".git"));  // the top of the user's repository
    write_agent(dir_, "doubles.sh", 2.5);
    write_agent(dir_, "flat.sh", 1.2);
    write_claim(dir_, "grows", "doubles.sh");
    write_claim(dir_, "stays", "flat.sh");
  }
  ScratchDirectory dir_{"cli-everyday"};
};

TEST_F(EverydayUseTest, AMisspeltMetricIsNamedFirstWithTheKnownOnesAndASuggestion) {
  write_file(dir_.file("typo.json"),
             "{\"id\": \"typo\", \"title\": \"t\", \"statement\": \"s\", \"metrics\": {\"order\": "
             "\"scalar\", \"gain\": \"scalar\"}, \"rule\": {\"confirmed\": \"ordr >= 3.8\", "
             "\"broken\": \"order < 3.8\"}, \"rebuilds\": [{\"agent\": \"./doubles.sh\"}], "
             "\"skeptics\": [], \"quorum\": 1}\n");
  const Outcome run = proofline(dir_, "register typo.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("typo.json: $.rule.confirmed:1: unknown name 'ordr'; did you mean "
                         "'order'? (metrics: gain, order"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("names at least one metric"), std::string::npos) << run.err;
  EXPECT_EQ(count_of(run.err, "\n"), 1u) << run.err;
  EXPECT_FALSE(fs::exists(dir_.file("proofline.db")));
}

TEST_F(EverydayUseTest, PlainRunRunsEveryClaimWithWorkToDoAndThenNothing) {
  ASSERT_EQ(proofline(dir_, "register grows.json stays.json").status, 0);
  Outcome run = proofline(dir_, "run");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("grows v1 rebuilds[0]"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("stays v1 rebuilds[0]"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("ran 2 jobs (0 ERROR), skipped 0"), std::string::npos) << run.out;
  run = proofline(dir_, "run");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("ran 0 jobs (0 ERROR), skipped 2"), std::string::npos) << run.out;
  EXPECT_EQ(proofline(dir_, "run --all grows").status, 2) << "ids and --all together";
}

TEST_F(EverydayUseTest, ADryRunSaysWhatWouldRunAndWhyAndRecordsNothing) {
  write_file(dir_.file("crash.sh"), "#!/bin/sh\necho 'agent exploded' >&2\nexit 3\n");
  ::chmod(dir_.file("crash.sh").c_str(), 0755);
  write_claim(dir_, "fails", "crash.sh");
  ASSERT_EQ(proofline(dir_, "register grows.json stays.json fails.json").status, 0);
  const std::string before = read_file(dir_.file("proofline.db"));
  Outcome run = proofline(dir_, "run -n");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(count_of(run.out, ": new, no verdict yet"), 3u) << run.out;
  EXPECT_NE(run.out.find("dry run: 3 jobs would run (3 new), 0 up to date; nothing recorded"),
            std::string::npos)
      << run.out;
  EXPECT_EQ(read_file(dir_.file("proofline.db")), before) << "a dry run wrote to the ledger";
  EXPECT_EQ(proofline(dir_, "log --oneline").out.find("verdict"), std::string::npos);

  // A development loop: the failing agent's ERROR is printed, not recorded.
  run = proofline(dir_, "run --record-errors=no");
  EXPECT_EQ(run.status, 1) << "an ERROR is still a failed run";
  EXPECT_NE(run.out.find("ERROR (not recorded: --record-errors=no)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("ran 2 jobs (1 ERROR, 1 not recorded)"), std::string::npos) << run.out;
  Outcome log = proofline(dir_, "log --oneline --claim fails");
  EXPECT_EQ(log.status, 0) << log.err;
  EXPECT_EQ(log.out.find("verdict"), std::string::npos) << log.out;

  // Recorded this time; then the dry run names it failed, the others up to date.
  EXPECT_EQ(proofline(dir_, "run").status, 1);
  run = proofline(dir_, "run --dry-run");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("would run fails v1 rebuilds[0] (./crash.sh): failed, its last run was "
                         "an ERROR"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("skip grows v1 rebuilds[0] (./doubles.sh): up to date: CONFIRMED"),
            std::string::npos)
      << run.out;

  // An amended claim's job is stale: its verdict was for version 1.
  write_file(dir_.file("grows.json"),
             read_file(dir_.file("grows.json"))
                 .replace(read_file(dir_.file("grows.json")).find("gain >= 2"), 9, "gain >= 2.2"));
  ASSERT_EQ(proofline(dir_, "amend grows.json --reason 'tighter'").status, 0);
  run = proofline(dir_, "run -n --json");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("\"why\": \"stale\""), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\"recorded\": 0"), std::string::npos) << run.out;
  // Without a ledger a dry run creates none.
  ScratchDirectory empty{"cli-everyday-empty"};
  fs::create_directory(empty.file(".git"));
  EXPECT_EQ(proofline(empty, "run -n").status, 2);
  EXPECT_FALSE(fs::exists(empty.file("proofline.db")));
}

TEST_F(EverydayUseTest, TheLedgerIsFoundFromASubfolderAndRegisterSaysWhichOne) {
  ASSERT_EQ(proofline(dir_, "register grows.json").status, 0);
  fs::create_directories(dir_.file("sub/deeper"));
  write_agent(dir_, "sub/deeper/flat.sh", 1.2);
  write_claim(dir_, "later", "flat.sh");
  fs::rename(dir_.file("later.json"), dir_.file("sub/deeper/later.json"));
  const std::string deeper = "cd sub/deeper && " + bin("proofline") + " ";
  Outcome run = shell(dir_, deeper + "register later.json");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string ledger = fs::canonical(dir_.file("proofline.db")).string();
  EXPECT_NE(run.err.find("using the ledger " + ledger + " (found above the working directory"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(dir_.file("sub/deeper/proofline.db"))) << "a second ledger was started";
  EXPECT_FALSE(fs::exists(dir_.file("sub/deeper/proofline.db.key")));
  run = shell(dir_, deeper + "status");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("grows: INCOMPLETE"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("later: INCOMPLETE"), std::string::npos) << run.out;
  // --ledger and $PROOFLINE_LEDGER still choose: a fresh ledger where they say.
  run = shell(dir_, deeper + "--ledger own.db register later.json");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir_.file("sub/deeper/own.db")));
  run = shell(dir_, "cd sub/deeper && PROOFLINE_LEDGER=env.db " + bin("proofline") + " status");
  EXPECT_EQ(run.status, 2) << "env.db does not exist: " << run.out;
  // The search stops at the top of a repository (a directory holding .git).
  fs::create_directories(dir_.file("nested/.git"));
  run = shell(dir_, "cd nested && " + bin("proofline") + " status");
  EXPECT_EQ(run.status, 2) << "the ledger above another repository was used: " << run.out;
}

TEST_F(EverydayUseTest, OptionTyposGetSuggestionsAndStatusNamesAnyCase) {
  ASSERT_EQ(proofline(dir_, "register grows.json stays.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 0);
  Outcome run = proofline(dir_, "status --fail-onn BROKEN");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err,
            "proofline status: unknown option '--fail-onn'; did you mean '--fail-on'? (see "
            "proofline status --help)\n");
  run = proofline(dir_, "run --dryrun");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("did you mean '--dry-run'?"), std::string::npos) << run.err;
  run = proofline(dir_, "status --fail-on broken");
  EXPECT_EQ(run.status, 1) << "stays is BROKEN: " << run.err;
  run = proofline(dir_, "status --fail-on Contested,incomplete");
  EXPECT_EQ(run.status, 0) << run.err;
  run = proofline(dir_, "status --fail-on brokn");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("found 'brokn'; did you mean 'BROKEN'?"), std::string::npos) << run.err;
  run = proofline(dir_, "show grows --jsn");
  EXPECT_NE(run.err.find("did you mean '--json'?"), std::string::npos) << run.err;
  run = proofline(dir_, "show grow");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("did you mean 'grows'?"), std::string::npos) << run.err;
}

TEST_F(EverydayUseTest, LogOnelineAndAnUnknownClaimIsAnError) {
  ASSERT_EQ(proofline(dir_, "register grows.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 0);
  Outcome log = proofline(dir_, "log --oneline");
  ASSERT_EQ(log.status, 0) << log.err;
  EXPECT_EQ(count_of(log.out, "\n"), 2u) << log.out;
  EXPECT_TRUE(std::regex_search(
      log.out,
      std::regex("^0 \\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\d claim_registered grows v1\n")))
      << log.out;
  EXPECT_NE(log.out.find("verdict grows CONFIRMED rebuild[0]\n"), std::string::npos) << log.out;
  log = proofline(dir_, "log --claim nosuch");
  EXPECT_EQ(log.status, 2);
  EXPECT_NE(log.err.find("expected a claim id with entries in the ledger, found \"nosuch\""),
            std::string::npos)
      << log.err;
  log = proofline(dir_, "log --claim grow");
  EXPECT_NE(log.err.find("did you mean 'grows'?"), std::string::npos) << log.err;
  EXPECT_EQ(proofline(dir_, "log --oneline --json").status, 2);
}

TEST_F(EverydayUseTest, StatusAndShowPrintTheRulesMargins) {
  ASSERT_EQ(proofline(dir_, "register grows.json stays.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 0);
  // gain = 2.5 / 1 = 2.5 against 2: +0.5; 1.2 against 2: -0.8.
  const Outcome status = proofline(dir_, "status");
  ASSERT_EQ(status.status, 0) << status.err;
  EXPECT_NE(status.out.find("  rebuilds[0] ./doubles.sh: CONFIRMED; confirmed: gain = 2.5 ≥ 2 "
                            "(+0.5); broken: gain = 2.5 < 2 (−0.5)\n"),
            std::string::npos)
      << status.out;
  EXPECT_NE(status.out.find("confirmed: gain = 1.2 ≥ 2 (−0.8)"), std::string::npos) << status.out;
  const Outcome show = proofline(dir_, "show stays");
  ASSERT_EQ(show.status, 0) << show.err;
  EXPECT_NE(show.out.find("rebuilds[0] ./flat.sh: BROKEN; confirmed: gain = 1.2 ≥ 2 (−0.8); "
                          "broken: gain = 1.2 < 2 (+0.8)"),
            std::string::npos)
      << show.out;
}

TEST_F(EverydayUseTest, AStrayJsonFileIsNamedAndTheOthersRegisterOnlyWithKeepGoing) {
  write_file(dir_.file("package.json"), "{\"name\": \"web\", \"version\": \"1.0.0\"}\n");
  Outcome run = proofline(dir_, "register grows.json package.json stays.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "proofline: package.json: not a claim file (no \"rule\")\n");
  EXPECT_FALSE(fs::exists(dir_.file("proofline.db")));
  run = proofline(dir_, "register --keep-going grows.json package.json stays.json");
  EXPECT_EQ(run.status, 2) << "a refused file still fails the command";
  EXPECT_NE(run.err.find("package.json: not a claim file (no \"rule\")"), std::string::npos);
  EXPECT_NE(run.out.find("grows: registered"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("stays: registered"), std::string::npos) << run.out;
  const Outcome status = proofline(dir_, "status");
  EXPECT_NE(status.out.find("grows: INCOMPLETE"), std::string::npos) << status.out;
}

TEST_F(EverydayUseTest, StatusVerifyFailsOnAnEditedLedger) {
  ASSERT_EQ(proofline(dir_, "register grows.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 0);
  Outcome run = proofline(dir_, "status --verify --fail-on BROKEN");
  EXPECT_EQ(run.status, 0) << run.err;
  // The verdict entry's time edited behind the append-only trigger, which is put back.
  const Outcome edit = edit_ledger_behind_trigger(
      dir_, "proofline.db",
      "UPDATE entries SET time = '2020-01-01T00:00:00.000000Z' WHERE seq = 1");
  ASSERT_EQ(edit.status, 0) << edit.err;
  run = proofline(dir_, "status --verify --fail-on BROKEN");
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_NE(run.err.find("entry 1"), std::string::npos) << run.err;
  EXPECT_EQ(proofline(dir_, "verify").status, 1);
}

}  // namespace
}  // namespace proofline::cli_test
