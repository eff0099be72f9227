// Agent identity (src/claims/agent_identity.h) through the real proofline program:
// register records each agent's real path and SHA-256; an agent moved, changed or
// gone since is STALE in status and show, and run refuses it with exit 2 appending
// nothing; restoring it or amending the claim makes it fresh again. The SHA-256 the
// ledger holds is compared with sha256sum's, an independent implementation.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include "src/common/canonical_json.h"
#include "src/common/json_file.h"
#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "tests/support/build_paths.h"
#include "tests/support/proofline_process.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_support::ProoflineOutcome;
using test_support::read_file;
using test_support::ScratchDirectory;
using test_support::write_file;

// sha256sum's digest of the file: not the code under test.
std::string sha256sum(const std::string& path) {
  std::string out;
  if (FILE* pipe = ::popen(("sha256sum '" + path + "'").c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    ::pclose(pipe);
  }
  return out.substr(0, out.find(' '));
}

// $PROOFLINE_AGENT_PATH for the programs a test starts, restored afterwards.
class AgentPath {
 public:
  explicit AgentPath(const std::string& value) {
    if (const char* old = std::getenv("PROOFLINE_AGENT_PATH")) old_ = old;
    ::setenv("PROOFLINE_AGENT_PATH", value.c_str(), 1);
  }
  ~AgentPath() {
    if (old_) {
      ::setenv("PROOFLINE_AGENT_PATH", old_->c_str(), 1);
    } else {
      ::unsetenv("PROOFLINE_AGENT_PATH");
    }
  }

 private:
  std::optional<std::string> old_;
};

class AgentIdentityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    agent_bytes_ =
        read_file(std::string(proofline::test_paths::source_dir()) + "/claims/toy-agent.sh");
    write_agent("toy-agent.sh", agent_bytes_);
    claim_ = write_claim("toy-growth.json", "./toy-agent.sh");
    ledger_ = scratch_.file("ledger.db");
  }

  void write_agent(const std::string& name, const std::string& bytes) {
    write_file(scratch_.file(name), bytes);
    ::chmod(scratch_.file(name).c_str(), 0755);
  }

  std::string write_claim(const std::string& name, const std::string& agent) {
    json claim = read_json_file(std::string(proofline::test_paths::source_dir()) +
                                "/claims/toy-growth.json");
    claim["rebuilds"][0]["agent"] = agent;
    write_file(scratch_.file(name), claim.dump(2));
    return scratch_.file(name);
  }

  ProoflineOutcome proofline(std::vector<std::string> args) {
    args.push_back("--ledger");
    args.push_back(ledger_);
    return test_support::run_proofline(args, scratch_);
  }

  std::vector<ledger::Entry> entries() {
    std::unique_ptr<ledger::Ledger> ledger;
    ledger::Options options;
    options.read_only = true;
    std::vector<ledger::Entry> out;
    EXPECT_TRUE(ledger::Ledger::open(ledger_, options, &ledger).ok());
    if (!ledger) return out;
    EXPECT_TRUE(ledger
                    ->for_each([&](const ledger::Entry& entry) {
                      out.push_back(entry);
                      return true;
                    })
                    .ok());
    return out;
  }

  json status_of_claim() {
    const ProoflineOutcome outcome = proofline({"status", "--json"});
    EXPECT_EQ(outcome.status, 0) << outcome.err;
    return json::parse(outcome.out)["claims"][0];
  }

  // run --all is refused with exit 2, one line naming the claim file, the agent's
  // JSON path, both identities and the remedy, and nothing appended.
  void expect_run_refused(const std::string& registered_sha, const std::string& found) {
    const std::size_t before = entries().size();
    const ProoflineOutcome run = proofline({"run", "--all"});
    EXPECT_EQ(run.status, 2) << run.out << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    for (const std::string& part :
         {claim_ + ": $.rebuilds[0].agent: ", "sha256 " + registered_sha.substr(0, 12),
          "found " + found, "proofline amend " + claim_ + " --reason"}) {
      EXPECT_NE(run.err.find(part), std::string::npos) << part << "\n" << run.err;
    }
    EXPECT_EQ(entries().size(), before);
  }

  ScratchDirectory scratch_{"agent-identity"};
  std::string agent_bytes_;
  std::string claim_;
  std::string ledger_;
};

TEST_F(AgentIdentityTest, RegisterRecordsTheRealPathAndTheSha256OfTheAgentsBytes) {
  ASSERT_EQ(proofline({"register", claim_}).status, 0);
  const std::vector<ledger::Entry> all = entries();
  ASSERT_EQ(all.size(), 1u);
  const json agents = all[0].payload_json()["agents"];
  ASSERT_EQ(agents.size(), 1u) << agents;
  EXPECT_EQ(agents[0]["at"], "$.rebuilds[0].agent");
  EXPECT_EQ(agents[0]["agent"], "./toy-agent.sh");
  EXPECT_EQ(agents[0]["found_by"], "path");
  EXPECT_EQ(agents[0]["path"], fs::canonical(scratch_.file("toy-agent.sh")).string());
  EXPECT_EQ(agents[0]["sha256"], sha256sum(scratch_.file("toy-agent.sh")));
  const json claim = status_of_claim();
  EXPECT_EQ(claim["stale_agent"], false);
  EXPECT_EQ(claim["agents"][0]["state"], "fresh") << claim.dump();
}

TEST_F(AgentIdentityTest, MovedAgentIsStaleAndRunExitsTwoAppendingNothing) {
  ASSERT_EQ(proofline({"register", claim_}).status, 0);
  const std::string registered = sha256sum(scratch_.file("toy-agent.sh"));
  fs::create_directory(scratch_.file("elsewhere"));
  fs::rename(scratch_.file("toy-agent.sh"), scratch_.file("elsewhere/toy-agent.sh"));

  const json claim = status_of_claim();
  EXPECT_EQ(claim["stale"], true);
  EXPECT_EQ(claim["stale_agent"], true);
  EXPECT_EQ(claim["agents"][0]["state"], "missing") << claim.dump();
  const ProoflineOutcome text = proofline({"status"});
  EXPECT_NE(text.out.find("; STALE (an agent moved or changed since registration)"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("agent STALE (missing since registration): registered " +
                          fs::canonical(scratch_.path()).string() + "/toy-agent.sh sha256 " +
                          registered.substr(0, 12) + ", found nothing"),
            std::string::npos)
      << text.out;
  expect_run_refused(registered, "nothing");
}

TEST_F(AgentIdentityTest, OneChangedByteIsStaleAndRestoringItIsFreshAgain) {
  ASSERT_EQ(proofline({"register", claim_}).status, 0);
  const std::string registered = sha256sum(scratch_.file("toy-agent.sh"));
  std::string changed = agent_bytes_;
  changed[changed.size() - 2] ^= 0x01;  // one byte of the last line, length unchanged
  write_agent("toy-agent.sh", changed);
  const std::string now = sha256sum(scratch_.file("toy-agent.sh"));
  ASSERT_NE(now, registered);

  const json claim = status_of_claim();
  EXPECT_EQ(claim["stale_agent"], true);
  EXPECT_EQ(claim["agents"][0]["state"], "changed");
  EXPECT_EQ(claim["agents"][0]["registered"]["sha256"], registered);
  EXPECT_EQ(claim["agents"][0]["current"]["sha256"], now);
  const ProoflineOutcome show = proofline({"show", "toy-growth"});
  EXPECT_NE(show.out.find("status: INCOMPLETE (version 1); STALE"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("agent rebuilds[0] ./toy-agent.sh: STALE (changed): registered "),
            std::string::npos)
      << show.out;
  expect_run_refused(registered, fs::canonical(scratch_.file("toy-agent.sh")).string() +
                                     " sha256 " + now.substr(0, 12));

  write_agent("toy-agent.sh", agent_bytes_);
  EXPECT_EQ(status_of_claim()["stale_agent"], false);
  const std::size_t before = entries().size();
  const ProoflineOutcome run = proofline({"run", "--all"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(entries().size(), before + 1);
  const json fresh = status_of_claim();
  EXPECT_EQ(fresh["status"], "CONFIRMED");
  EXPECT_EQ(fresh["stale"], false) << fresh.dump();
}

TEST_F(AgentIdentityTest, RetargetedSymlinkIsAMovedAgentEvenWithTheSameBytes) {
  write_agent("a.sh", agent_bytes_);
  write_agent("b.sh", agent_bytes_);
  fs::create_symlink("a.sh", scratch_.file("link.sh"));
  claim_ = write_claim("toy-growth.json", "./link.sh");
  ASSERT_EQ(proofline({"register", claim_}).status, 0);
  EXPECT_EQ(entries()[0].payload_json()["agents"][0]["path"],
            fs::canonical(scratch_.file("a.sh")).string());
  fs::remove(scratch_.file("link.sh"));
  fs::create_symlink("b.sh", scratch_.file("link.sh"));

  const json claim = status_of_claim();
  EXPECT_EQ(claim["agents"][0]["state"], "moved") << claim.dump();
  EXPECT_EQ(claim["stale_agent"], true);
  expect_run_refused(sha256sum(scratch_.file("a.sh")),
                     fs::canonical(scratch_.file("b.sh")).string() + " sha256 ");
}

TEST_F(AgentIdentityTest, AmendmentReRecordsTheChangedAgentAndRunThenRuns) {
  ASSERT_EQ(proofline({"register", claim_}).status, 0);
  write_agent("toy-agent.sh", agent_bytes_ + "# rebuilt\n");
  const ProoflineOutcome amend = proofline({"amend", claim_, "--reason", "agent rebuilt"});
  ASSERT_EQ(amend.status, 0) << amend.err;
  EXPECT_NE(amend.out.find("amended, version 2"), std::string::npos) << amend.out;
  const std::vector<ledger::Entry> all = entries();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1].kind, ledger::EntryKind::kClaimAmended);
  const json payload = all[1].payload_json();
  EXPECT_EQ(payload["hash"], all[0].payload_json()["hash"]);  // the same document
  EXPECT_EQ(payload["agents"][0]["sha256"], sha256sum(scratch_.file("toy-agent.sh")));

  const json claim = status_of_claim();
  EXPECT_EQ(claim["version"], 2);
  EXPECT_EQ(claim["stale_agent"], false);
  EXPECT_EQ(claim["agents"][0]["state"], "fresh");
  EXPECT_NE(proofline({"amend", claim_, "--reason", "again"}).out.find("unchanged"),
            std::string::npos);
  EXPECT_EQ(entries().size(), 2u);
  EXPECT_EQ(proofline({"run", "--all"}).status, 0);
  EXPECT_EQ(status_of_claim()["status"], "CONFIRMED");
}

TEST_F(AgentIdentityTest, AllowStaleAgentsRunsAndTheVerdictRecordsTheAgentThatRan) {
  ASSERT_EQ(proofline({"register", claim_}).status, 0);
  write_agent("toy-agent.sh", agent_bytes_ + "# edited\n");
  const ProoflineOutcome run = proofline({"run", "--all", "--allow-stale-agents"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("running a stale agent"), std::string::npos) << run.err;
  const std::vector<ledger::Entry> all = entries();
  ASSERT_EQ(all.size(), 2u);
  const json verdict = all[1].payload_json();
  EXPECT_EQ(verdict["provenance"]["agent_sha256"], sha256sum(scratch_.file("toy-agent.sh")));
  EXPECT_EQ(verdict["provenance"]["agent_path"], scratch_.file("toy-agent.sh"));
  EXPECT_EQ(status_of_claim()["stale_agent"], true);  // still not the registered agent
}

TEST_F(AgentIdentityTest, ALedgerWithoutIdentitiesLoadsAndSaysIdentityNotRecorded) {
  {  // a registration as Proofline wrote it before identities were recorded
    const json document = read_json_file(claim_);
    std::unique_ptr<ledger::Ledger> ledger;
    ASSERT_TRUE(
        ledger::open_signed(ledger_, ledger::key_path_for(ledger_, "", ""), {}, &ledger, nullptr)
            .ok());
    const ledger::NewEntry entry{ledger::EntryKind::kClaimRegistered, "toy-growth",
                                 json{{"id", "toy-growth"},
                                      {"version", 1},
                                      {"hash", sha256_hex(canonical_json(document))},
                                      {"document", document},
                                      {"source_path", claim_}}};
    std::uint64_t seq = 0;
    ASSERT_TRUE(ledger->append(entry, &seq).ok());
  }
  const json claim = status_of_claim();
  EXPECT_EQ(claim["stale"], true);
  EXPECT_EQ(claim["stale_agent"], false);
  EXPECT_EQ(claim["agents"][0]["state"], "identity not recorded") << claim.dump();
  EXPECT_EQ(claim["agents"][0]["registered"], nullptr);
  const ProoflineOutcome show = proofline({"show", "toy-growth"});
  EXPECT_EQ(show.status, 0) << show.err;
  EXPECT_NE(show.out.find("identity not recorded at registration, found "), std::string::npos)
      << show.out;

  // It runs, saying so, and an amendment records the identity.
  const ProoflineOutcome run = proofline({"run", "--all"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("agent identity not recorded at registration"), std::string::npos)
      << run.err;
  ASSERT_EQ(proofline({"amend", claim_, "--reason", "record agent identity"}).status, 0);
  const json amended = status_of_claim();
  EXPECT_EQ(amended["version"], 2);
  EXPECT_EQ(amended["agents"][0]["state"], "fresh") << amended.dump();
  EXPECT_EQ(amended["agents"][0]["registered"]["sha256"], sha256sum(scratch_.file("toy-agent.sh")));
}

TEST_F(AgentIdentityTest, ABuiltAgentIsItsNameAndHashWhereverItIsFound) {
  const std::string name = "identity-test-built-agent";
  fs::create_directory(scratch_.file("bin1"));
  fs::create_directory(scratch_.file("bin2"));
  write_agent("bin1/" + name, agent_bytes_);
  claim_ = write_claim("toy-growth.json", name);
  {
    AgentPath path(scratch_.file("bin1"));
    ASSERT_EQ(proofline({"register", claim_}).status, 0);
  }
  EXPECT_EQ(entries()[0].payload_json()["agents"][0]["found_by"], "name");
  // Another checkout's build of the same bytes: fresh.
  write_agent("bin2/" + name, agent_bytes_);
  {
    AgentPath path(scratch_.file("bin2"));
    const json claim = status_of_claim();
    EXPECT_EQ(claim["agents"][0]["state"], "fresh") << claim.dump();
    EXPECT_EQ(claim["agents"][0]["current"]["path"],
              fs::canonical(scratch_.file("bin2/" + name)).string());
  }
  // A rebuild with other bytes: changed.
  write_agent("bin2/" + name, agent_bytes_ + "# rebuilt\n");
  {
    AgentPath path(scratch_.file("bin2"));
    const json claim = status_of_claim();
    EXPECT_EQ(claim["agents"][0]["state"], "changed") << claim.dump();
    EXPECT_EQ(proofline({"run", "--all"}).status, 2);
  }
}

}  // namespace
}  // namespace proofline
