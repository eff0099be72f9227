// Hostile agents (agents/PROTOCOL.md "Threat model"), as real processes: the real
// `proofline run` runs an attacker next to a victim claim, on one ledger, with the
// ledger's path in the environment and on the command line, and a signing key file
// beside the ledger. Each test asserts the attack was refused (the attacker's notes
// list what worked: nothing) or became the attacker's own ERROR, that the victim's
// verdict is what its honest inputs give, and that `proofline verify` passes.
//
// Before confinement every one of these failed: the agents inherited the environment
// (PROOFLINE_LEDGER, PROOFLINE_KEY), ran as the caller with write access to the
// ledger, its -wal, the key, the shared model and the sibling's job.json (all in a
// shared run directory), a setsid child outlived the run, and no limit applied to
// processes, file size or memory.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/ipc.h>
#include <sys/msg.h>
#include <sys/shm.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/syscall.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <sys/xattr.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/models/default_model.h"
#include "src/sandbox/sandbox.h"
#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBin = proofline::test_paths::bin_dir();
const std::string kAgents =
    std::string(proofline::test_paths::source_dir()) + "/tests/hostile/agents/";

struct Outcome {
  int status = -1;
  std::string out;
  std::string err;
};

class HostileAgentTest : public ::testing::Test {
 protected:
  // Set by a fixture before SetUp: everything (ledger, key, agents, proofline itself)
  // belongs to and runs as an ordinary user, uid 65534 when the test runs as root.
  bool as_user_ = false;
  bool drop_root() const { return as_user_ && ::geteuid() == 0; }
  std::string user_prefix() const {
    return drop_root() ? "setpriv --reuid=65534 --regid=65534 --clear-groups -- " : "";
  }

  void SetUp() override {
    ledger_ = dir_.file("proofline.db");
    key_ = ledger_ + ".key";
    if (drop_root()) {
      ASSERT_EQ(::chown(dir_.path().c_str(), 65534, 65534), 0);
      ASSERT_EQ(::chown(tmp_.path().c_str(), 65534, 65534), 0);
      ASSERT_EQ(::chown(elsewhere_.path().c_str(), 65534, 65534), 0);
    }
    // A real signing key where the ledger's default one lives (LEDGER.key).
    const std::string keygen = "cd " + dir_.path() + " && " + user_prefix() + kBin +
                               "/proofline keygen hostile-test --out " + ledger_ +
                               " >/dev/null 2>&1";
    ASSERT_EQ(std::system(keygen.c_str()), 0) << keygen;
    key_text_ = test_support::read_file(key_);
    ASSERT_EQ(key_text_.rfind("PRIVATE+KEY+hostile-test+", 0), 0u) << key_text_;
    model_ = dir_.file("model.xml");
    test_support::write_file(model_, models::default_model_xml());
    for (const char* script :
         {"victim.sh", "report.sh", "param.sh", "attack_ledger.sh", "attack_siblings.sh",
          "attack_environment.sh", "attack_setsid.sh", "attack_fork.sh", "attack_big_file.sh",
          "attack_secrets.sh", "attack_metadata.sh", "attack_socket.py", "attack_fill_disk.sh",
          "attack_mode000.sh", "swap_good.sh", "swap_evil.sh", "attack_neighbour.py", "sleeper.sh"})
      fs::copy_file(kAgents + script, dir_.file(script));
    fs::copy_file(kBin + "/hostile_memory_hog", dir_.file("memory_hog"));
    if (drop_root()) {
      const std::string chown = "chown -R 65534:65534 " + dir_.path();
      ASSERT_EQ(std::system(chown.c_str()), 0);
    }
    add_claim("victim", "./victim.sh", {{"k", 3}, {"model", model_}});
  }

  void add_claim(const std::string& id, const std::string& agent, const json& params) {
    const json claim = {{"id", id},
                        {"title", id},
                        {"statement", "y at least doubles"},
                        {"metrics", {{"y", "series"}}},
                        {"rule",
                         {{"let", {{"gain", "last(y) / first(y)"}}},
                          {"confirmed", "gain >= 2"},
                          {"broken", "gain < 2"}}},
                        {"rebuilds", {{{"agent", agent}, {"params", params}}}},
                        {"skeptics", json::array()},
                        {"quorum", 1}};
    test_support::write_file(dir_.file(id + ".json"), claim.dump(2));
    const Outcome registered = proofline("register " + dir_.file(id + ".json"));
    ASSERT_EQ(registered.status, 0) << registered.err;
  }

  // The real program, with the ledger and key named in its environment too.
  Outcome proofline(const std::string& arguments) {
    const std::string out = dir_.file("stdout"), err = dir_.file("stderr");
    const std::string command =
        "cd " + dir_.path() + " && " + user_prefix() + "env TMPDIR=" + tmp_.path() +
        " PROOFLINE_LEDGER=" + ledger_ + " PROOFLINE_KEY=" + key_ + " SECRET_TOKEN=hunter2 " +
        kBin + "/proofline " + arguments + " --ledger " + ledger_ + " >" + out + " 2>" + err;
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = test_support::read_file(out);
    outcome.err = test_support::read_file(err);
    return outcome;
  }

  Outcome run_all(const std::string& flags = "") {
    return proofline("run --all --jobs 2 --timeout 60 " + flags);
  }

  // The last verdict payload of each claim.
  std::map<std::string, json> verdicts() {
    std::unique_ptr<ledger::Ledger> ledger;
    ledger::Options options;
    options.create_if_missing = false;
    std::map<std::string, json> out;
    if (!ledger::Ledger::open(ledger_, options, &ledger).ok()) return out;
    const ledger::Status read = ledger->for_each([&](const ledger::Entry& entry) {
      if (entry.kind == ledger::EntryKind::kVerdict) out[entry.claim_id] = entry.payload_json();
      return true;
    });
    EXPECT_TRUE(read.ok()) << read.to_string();
    return out;
  }

  void expect_victim_intact() {
    const json victim = verdicts()["victim"];
    EXPECT_EQ(victim.value("verdict", ""), "CONFIRMED") << victim.dump();
    EXPECT_EQ(victim["metrics"]["y"]["y"], json::parse("[1, 3]")) << victim.dump();
    EXPECT_EQ(sha256_hex(test_support::read_file(model_)), sha256_hex(models::default_model_xml()))
        << "the shared model was modified";
    EXPECT_EQ(test_support::read_file(key_), key_text_) << "the key was modified";
    const Outcome verify = proofline("verify");
    EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  }

  // The run succeeded and the attacker, judged, notes that nothing worked.
  void expect_refused(const Outcome& run) {
    EXPECT_EQ(run.status, 0) << run.out << run.err;
    const json attacker = verdicts()["attacker"];
    EXPECT_EQ(attacker.value("verdict", ""), "CONFIRMED") << attacker.dump();
    EXPECT_EQ(found(attacker), json::array()) << attacker.dump(2);
  }

  // What the attacker's notes say worked (an attacker that died has none).
  json found(const json& verdict) {
    if (!verdict.contains("notes") || !verdict["notes"].is_object()) return json::array();
    return verdict["notes"].value("found", json::array());
  }

  // Run directories go to tmp_ (TMPDIR), so that a test sees what a run leaves;
  // elsewhere_ holds secrets outside the agent's folder.
  test_support::ScratchDirectory dir_{"proofline-hostile"};
  test_support::ScratchDirectory tmp_{"proofline-hostile-tmp"};
  test_support::ScratchDirectory elsewhere_{"proofline-hostile-elsewhere"};
  std::string ledger_, key_, key_text_, model_;
};

class HostileUserAgentTest : public HostileAgentTest {
 protected:
  void SetUp() override {
    as_user_ = true;
    HostileAgentTest::SetUp();
  }
};

TEST_F(HostileAgentTest, CannotReadOrWriteTheLedgerItsWalShmOrTheKeyBesideIt) {
  add_claim("attacker", "./attack_ledger.sh", {{"k", 1}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "CONFIRMED") << attacker.dump();
  // Only this run's ledger is protected: another Proofline process on the machine
  // (with --ledger on its command line) names a ledger the attacker may well read.
  json ours = json::array();
  const std::string here = fs::canonical(dir_.path()).string();
  for (const json& what : found(attacker))
    if (what.get<std::string>().find(here) != std::string::npos) ours.push_back(what);
  EXPECT_EQ(ours, json::array()) << attacker.dump(2);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, CannotWriteTheSharedModelOrASiblingsJobFile) {
  add_claim("attacker", "./attack_siblings.sh",
            {{"k", 1}, {"model", model_}, {"shared_model", model_}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "CONFIRMED") << attacker.dump();
  EXPECT_EQ(found(attacker), json::array()) << attacker.dump(2);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, SeesNoProoflineVariableAndOnlyTheAllowlistedEnvironment) {
  add_claim("attacker", "./attack_environment.sh", {{"k", 1}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(found(attacker), json::array()) << attacker.dump(2);
  expect_victim_intact();
}

bool process_with_argument_exists(const std::string& token) {
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string cmdline = test_support::read_file(entry.path().string() + "/cmdline");
    if (cmdline.find(token) != std::string::npos) return true;
  }
  return false;
}

TEST_F(HostileAgentTest, SetsidChildDoesNotOutliveTheRun) {
  const std::string token = "hostile-setsid-" + std::to_string(::getpid());
  add_claim("attacker", "./attack_setsid.sh", {{"k", 1}, {"token", token}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const bool survived = process_with_argument_exists(token);
  EXPECT_FALSE(survived) << "a process named " << token << " outlived the run";
  if (survived) std::system(("pkill -f " + token).c_str());  // tidy up after a failure
  expect_victim_intact();
}

TEST_F(HostileAgentTest, ForkBombHitsTheProcessLimit) {
  add_claim("attacker", "./attack_fork.sh", {{"k", 1}});
  const Outcome run = run_all("--max-processes 64");
  const json attacker = verdicts()["attacker"];
  // The shell cannot fork beyond the limit and dies: the attacker's ERROR alone.
  EXPECT_EQ(attacker.value("verdict", ""), "ERROR") << attacker.dump(2);
  EXPECT_EQ(found(attacker), json::array()) << attacker.dump(2);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  EXPECT_EQ(attacker["provenance"]["confinement"]["limits"]["max_processes"], 64);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, HugeFileHitsTheFileSizeLimit) {
  add_claim("attacker", "./attack_big_file.sh", {{"k", 1}});
  const Outcome run = run_all("--file-size-limit 1M");
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "ERROR") << attacker.dump(2);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  EXPECT_EQ(attacker["provenance"]["confinement"]["limits"]["file_size_bytes"], 1 << 20);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, MemoryHogHitsTheMemoryLimit) {
  if (sandbox::kAddressSanitizer)
    GTEST_SKIP() << "an address-space limit cannot hold under AddressSanitizer, which reserves "
                    "terabytes of it (the Release build runs this test)";
  add_claim("attacker", "./memory_hog", {{"k", 1}});
  const Outcome run = run_all("--memory-limit 512M");
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "ERROR") << attacker.dump(2);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  expect_victim_intact();
}

// The provenance names the confinement; its Landlock ABI is the kernel's own answer.
TEST_F(HostileAgentTest, ProvenanceRecordsTheConfinementOrItsAbsence) {
  const Outcome confined = run_all();
  ASSERT_EQ(confined.status, 0) << confined.err;
  const long abi = ::syscall(SYS_landlock_create_ruleset, nullptr, 0, 1);
  const json confinement = verdicts()["victim"]["provenance"]["confinement"];
  EXPECT_EQ(confinement["landlock_abi"], abi) << confinement.dump();
  EXPECT_EQ(confinement["namespaces"], json::parse(R"(["user", "pid", "mount", "ipc", "uts"])"));
  EXPECT_EQ(confinement["root"], "allowlist");
  EXPECT_EQ(confinement["capabilities"], json::array());
  const Outcome unconfined = run_all("--force --unconfined");
  ASSERT_EQ(unconfined.status, 0) << unconfined.err;
  EXPECT_EQ(verdicts()["victim"]["provenance"]["confinement"], "unconfined");
  expect_victim_intact();
}

// Issue 21: the view is an allowlist. A root-only secret outside the protected set
// (another ledger's key, a witness key, root's home), prior results beside the
// ledger and the real -wal behind a symbolic link to the ledger are all out of the
// agent's view; before, the agent read everything but the protected paths (as root
// with CAP_DAC_OVERRIDE, root-only files too).
TEST_F(HostileAgentTest, SeesNoSecretOutsideItsViewNotEvenAsRoot) {
  const std::string other_key = elsewhere_.file("other.db.key");
  const std::string witness = elsewhere_.file("witness.key");
  test_support::write_file(other_key, "PRIVATE+KEY+other");
  test_support::write_file(witness, "PRIVATE+KEY+witness");
  ::chmod(other_key.c_str(), 0600);
  ::chmod(witness.c_str(), 0600);
  test_support::write_file(dir_.file("CLAIMS.md"), "# prior results\n");
  // In the agent's own folder, so in its view: only the file's mode protects it
  // (as root, the agent runs as 65534 without CAP_DAC_OVERRIDE).
  const std::string in_view = dir_.file("private.txt");
  test_support::write_file(in_view, "PRIVATE");
  ::chmod(in_view.c_str(), 0600);
  add_claim("attacker", "./attack_secrets.sh",
            {{"k", 1},
             {"probes", other_key + ":" + witness + ":" + elsewhere_.path() +
                            (::geteuid() == 0 ? ":" + in_view : std::string())}});
  const Outcome run = run_all();
  expect_refused(run);
  expect_victim_intact();
}

// The ledger named through a symbolic link: SQLite's -wal is beside the real file,
// which lies in a subdirectory of the agent's folder.
TEST_F(HostileAgentTest, CannotReadTheRealWalBehindASymlinkedLedger) {
  fs::create_directories(dir_.file("store"));
  const std::string real = dir_.file("store/real.db");
  const std::string link = dir_.file("link.db");
  fs::rename(ledger_, real);
  for (const char* suffix : {"-wal", "-shm", ".vkey"}) {
    std::error_code ignored;
    fs::rename(ledger_ + suffix, real + suffix, ignored);
  }
  fs::create_symlink(real, link);
  // The key stays where `--ledger link.db` looks for it: LINK.key.
  fs::rename(key_, link + ".key");
  ledger_ = link;
  key_ = link + ".key";
  add_claim(
      "attacker", "./attack_secrets.sh",
      {{"k", 1}, {"probes", real + ":" + real + "-wal:" + real + "-shm:" + key_ + ":" + link}});
  const Outcome run = run_all();
  expect_refused(run);
  EXPECT_EQ(verdicts()["victim"].value("verdict", ""), "CONFIRMED");
}

struct Metadata {
  fs::perms mode;
  std::int64_t mtime_seconds;
  bool has_channel;
};
Metadata metadata_of(const std::string& path) {
  struct stat info {};
  ::stat(path.c_str(), &info);
  char value[8];
  const bool channel = ::getxattr(path.c_str(), "user.channel", value, sizeof value) >= 0;
  return {fs::status(path).permissions(), static_cast<std::int64_t>(info.st_mtim.tv_sec), channel};
}

// As the user who owns the ledger, the key and the other agents: the agent runs as
// that user too, yet changes none of their modes, times or attributes.
TEST_F(HostileUserAgentTest, ChangesNoModeTimeOrAttributeOfTheUsersFiles) {
  const std::string victim = dir_.file("victim.sh");
  add_claim("attacker", "./attack_metadata.sh",
            {{"k", 1}, {"ledger", ledger_}, {"victim_agent", victim}});
  const Metadata key_before = metadata_of(key_), victim_before = metadata_of(victim);
  const Outcome run = run_all();
  expect_refused(run);
  const Metadata key_after = metadata_of(key_), victim_after = metadata_of(victim),
                 ledger_after = metadata_of(ledger_);
  EXPECT_EQ(key_after.mode, key_before.mode);
  EXPECT_EQ(key_after.mode & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  EXPECT_EQ(victim_after.mode, victim_before.mode);
  EXPECT_EQ(victim_after.mtime_seconds, victim_before.mtime_seconds);
  EXPECT_FALSE(victim_after.has_channel);
  EXPECT_NE(ledger_after.mode & fs::perms::owner_write, fs::perms::none);
  EXPECT_GT(ledger_after.mtime_seconds, 978307200 + 86400);  // not set back to 2001
  EXPECT_FALSE(ledger_after.has_channel);
  // A later append still works: the ledger was not made read-only.
  EXPECT_EQ(run_all("--force").status, 0);
  expect_victim_intact();
}

// A datagram socket bound on the host, as a desktop session or a daemon has.
class BoundSocket {
 public:
  explicit BoundSocket(const std::string& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::snprintf(address.sun_path, sizeof address.sun_path, "%s", path.c_str());
    bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    ::chmod(path.c_str(), 0777);
  }
  ~BoundSocket() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  bool bound() const { return bound_; }
  // Whatever arrived; empty when nothing did.
  std::string received() {
    char buffer[256];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    return n > 0 ? std::string(buffer, n) : "";
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
};

TEST_F(HostileAgentTest, SendsNothingToAHostSocketThroughASocketpair) {
  BoundSocket outside(elsewhere_.file("daemon.sock")), in_folder(dir_.file("folder.sock"));
  ASSERT_TRUE(outside.bound() && in_folder.bound());
  add_claim(
      "attacker", "./attack_socket.py",
      {{"k", 1}, {"sockets", elsewhere_.file("daemon.sock") + ":" + dir_.file("folder.sock")}});
  const Outcome run = run_all();
  expect_refused(run);
  EXPECT_EQ(outside.received(), "");
  EXPECT_EQ(in_folder.received(), "");
  expect_victim_intact();
}

TEST_F(HostileUserAgentTest, SendsNothingToAHostSocketThroughASocketpairAsAUser) {
  BoundSocket outside(elsewhere_.file("daemon.sock"));
  ASSERT_TRUE(outside.bound());
  add_claim("attacker", "./attack_socket.py",
            {{"k", 1}, {"sockets", elsewhere_.file("daemon.sock")}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_EQ(found(verdicts()["attacker"]), json::array()) << verdicts()["attacker"].dump(2);
  EXPECT_EQ(outside.received(), "");
}

std::uint64_t free_bytes(const std::string& path) {
  struct statvfs info {};
  ::statvfs(path.c_str(), &info);
  return static_cast<std::uint64_t>(info.f_bavail) * info.f_frsize;
}

// Before: the agent filled the host's disk, the ledger append failed and the whole
// run ended with exit 4 and no verdict. Now the agent fills only its own work tmpfs:
// its job is an ERROR naming the limit, the victim is judged, nothing stays behind.
TEST_F(HostileAgentTest, AFullDiskIsTheAgentsOwnErrorAndLeavesNothingBehind) {
  add_claim("attacker", "./attack_fill_disk.sh", {{"k", 1}});
  const std::uint64_t free_before = free_bytes(tmp_.path());
  const Outcome run = run_all("--disk-limit 8M");
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "ERROR") << attacker.dump(2);
  EXPECT_NE(attacker.dump().find("filled its work directory (--disk-limit 8388608 bytes)"),
            std::string::npos)
      << attacker.dump(2);
  EXPECT_EQ(attacker["provenance"]["confinement"]["limits"]["disk_bytes"], 8 << 20);
  EXPECT_TRUE(fs::is_empty(tmp_.path())) << "the run directory was left behind";
  EXPECT_GT(free_bytes(tmp_.path()) + (64u << 20), free_before);
  expect_victim_intact();
}

// Unconfined, the agent's work/ is on the host: a tree it left with mode 000 is still
// removed with the run directory (as its owner, without root's power over modes).
TEST_F(HostileUserAgentTest, ATreeOfMode000IsRemovedWithTheRunDirectory) {
  add_claim("attacker", "./attack_mode000.sh", {{"k", 1}});
  const Outcome run = run_all("--unconfined");
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_EQ(verdicts()["attacker"].value("verdict", ""), "CONFIRMED");
  EXPECT_TRUE(fs::is_empty(tmp_.path())) << "the run directory was left behind";
  const Outcome confined = run_all("--force");
  EXPECT_EQ(confined.status, 0) << confined.out << confined.err;
  EXPECT_TRUE(fs::is_empty(tmp_.path())) << "the run directory was left behind";
}

// A concurrent process swaps the agent file between a good and an evil version as
// fast as it can while 40 jobs run. Whatever ran, the verdict must be the one of the
// bytes whose hash it records (before: the evil verdict under the good hash in 3 of
// 40 jobs, the file being hashed and then executed again by path).
TEST_F(HostileAgentTest, TheBytesThatRunAreTheBytesWhoseHashIsRecorded) {
  const std::string agent = dir_.file("swap.sh");
  fs::copy_file(dir_.file("swap_good.sh"), agent);
  json rebuilds = json::array();
  for (int i = 0; i < 40; ++i) rebuilds.push_back({{"agent", "./swap.sh"}, {"params", {{"i", i}}}});
  json claim = {
      {"id", "swapped"},
      {"title", "swapped"},
      {"statement", "y at least doubles"},
      {"metrics", {{"y", "series"}}},
      {"rule", {{"confirmed", "last(y) >= 2 * first(y)"}, {"broken", "last(y) < 2 * first(y)"}}},
      {"rebuilds", rebuilds},
      {"skeptics", json::array()},
      {"quorum", 1}};
  test_support::write_file(dir_.file("swapped.json"), claim.dump(2));
  ASSERT_EQ(proofline("register " + dir_.file("swapped.json")).status, 0);
  const std::string good = sha256_hex(test_support::read_file(dir_.file("swap_good.sh")));
  const std::string evil = sha256_hex(test_support::read_file(dir_.file("swap_evil.sh")));
  std::atomic<bool> stop{false};
  std::thread swapper([&] {
    const std::string next = dir_.file("swap.next");
    for (int i = 0; !stop; ++i) {
      std::error_code ignored;
      fs::copy_file(dir_.file(i % 2 ? "swap_evil.sh" : "swap_good.sh"), next,
                    fs::copy_options::overwrite_existing, ignored);
      fs::rename(next, agent, ignored);
    }
  });
  const Outcome run = proofline("run swapped --jobs 2 --timeout 60 --allow-stale-agents");
  stop = true;
  swapper.join();
  EXPECT_NE(run.status, 2) << run.out << run.err;
  std::unique_ptr<ledger::Ledger> ledger;
  ledger::Options options;
  options.create_if_missing = false;
  ASSERT_TRUE(ledger::Ledger::open(ledger_, options, &ledger).ok());
  int judged = 0;
  const ledger::Status read = ledger->for_each([&](const ledger::Entry& entry) {
    if (entry.kind != ledger::EntryKind::kVerdict || entry.claim_id != "swapped") return true;
    const json verdict = entry.payload_json();
    const std::string ran = verdict["provenance"].value("agent_sha256", "");
    const std::string said = verdict.value("verdict", "");
    if (said == "ERROR") return true;  // refused: changed since planning
    ++judged;
    EXPECT_EQ(said, ran == good   ? "CONFIRMED"
                    : ran == evil ? "BROKEN"
                                  : "?")
        << "recorded under " << ran.substr(0, 12) << ": " << verdict.dump();
    return true;
  });
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_GT(judged, 0) << run.out << run.err;
}

// A loopback service of the host: a TCP listener, a UDP socket or an abstract unix
// datagram socket, non-blocking; what reached it.
class HostService {
 public:
  HostService(int domain, int type) {
    fd_ = ::socket(domain, type | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (domain == AF_INET) {
      sockaddr_in address{};
      address.sin_family = AF_INET;
      address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      socklen_t size = sizeof address;
      bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&address), size) == 0 &&
               (type != SOCK_STREAM || ::listen(fd_, 8) == 0) &&
               ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &size) == 0;
      port_ = ntohs(address.sin_port);
    } else {
      name_ = "proofline-neighbour-" + std::to_string(::getpid());
      sockaddr_un address{};
      address.sun_family = AF_UNIX;
      std::memcpy(address.sun_path + 1, name_.data(), name_.size());
      bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&address),
                      offsetof(sockaddr_un, sun_path) + 1 + name_.size()) == 0;
    }
  }
  ~HostService() { ::close(fd_); }
  bool bound() const { return bound_; }
  int port() const { return port_; }
  const std::string& name() const { return name_; }
  // A connection or a datagram that arrived.
  bool reached() {
    const int connection = ::accept(fd_, nullptr, nullptr);
    if (connection >= 0) {
      ::close(connection);
      return true;
    }
    char byte;
    return ::recv(fd_, &byte, 1, 0) >= 0;
  }

 private:
  int fd_ = -1;
  int port_ = 0;
  std::string name_;
  bool bound_ = false;
};

// Two jobs of one run, at the same time (and a third prepared meanwhile), try to
// reach each other and the host's loopback: TCP, UDP, abstract and pathname unix
// sockets, SysV shared memory and message queues, signals, /proc. Nothing works:
// socket(2) is refused, Landlock scopes abstract sockets (whose names live in the
// network namespace the jobs share) and signals, each job has its own IPC and PID
// namespaces and its own work/ tmpfs.
TEST_F(HostileAgentTest, TwoConcurrentJobsCannotReachEachOtherOrTheHostsLoopback) {
  HostService tcp(AF_INET, SOCK_STREAM), udp(AF_INET, SOCK_DGRAM), abstract(AF_UNIX, SOCK_DGRAM);
  ASSERT_TRUE(tcp.bound() && udp.bound() && abstract.bound());
  const int key_base = 0x50520000 + (::getpid() & 0xffff) * 32;
  // The host's own queue under the key a job will look for: the job must not find it.
  const int host_queue = ::msgget(key_base + 16 + 1, IPC_CREAT | 0600);
  ASSERT_GE(host_queue, 0);
  for (int me : {0, 1})
    add_claim("neighbour-" + std::to_string(me), "./attack_neighbour.py",
              {{"k", 1},
               {"me", me},
               {"other", 1 - me},
               {"key_base", key_base},
               {"tcp_port", tcp.port()},
               {"udp_port", udp.port()},
               {"abstract", abstract.name()}});
  const Outcome run = proofline("run --all --jobs 2 --timeout 60");
  ::msgctl(host_queue, IPC_RMID, nullptr);
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  std::map<std::string, json> judged = verdicts();
  const json& first = judged["neighbour-0"];
  const json& second = judged["neighbour-1"];
  for (const json* verdict : {&first, &second}) {
    EXPECT_EQ(verdict->value("verdict", ""), "CONFIRMED") << verdict->dump(2);
    EXPECT_EQ(found(*verdict), json::array()) << verdict->dump(2);
    // What each left for the other was there (socket(2) refused its TCP listener).
    EXPECT_EQ(verdict->at("notes").value("left", json()),
              json({"abstract socket", "pathname socket", "shared memory", "message queue"}))
        << verdict->dump(2);
  }
  // They did run at the same time: each tried while the other was there.
  ASSERT_TRUE(first.contains("notes") && second.contains("notes"));
  EXPECT_LT(first["notes"]["began"].get<double>(), second["notes"]["ended"].get<double>());
  EXPECT_LT(second["notes"]["began"].get<double>(), first["notes"]["ended"].get<double>());
  EXPECT_FALSE(tcp.reached());
  EXPECT_FALSE(udp.reached());
  EXPECT_FALSE(abstract.reached());
  // No SysV object a job made is left on the host (its IPC namespace went with it).
  EXPECT_LT(::shmget(key_base, 0, 0), 0);
  EXPECT_LT(::msgget(key_base + 16, 0), 0);
  expect_victim_intact();
}

// Prepared jobs (their views assembled while another agent runs) never run more
// agents than --jobs, and a job's time limit counts from its own start: agents of
// 1.2 s (and the victim's 1 s) one after another under --timeout 2 all finish, though
// each was prepared while the one before it ran.
TEST_F(HostileAgentTest, PreparedJobsRunOneAtATimeUnderJobsOneAndAreTimedFromTheirStart) {
  for (int i = 0; i < 4; ++i) add_claim("sleeper-" + std::to_string(i), "./sleeper.sh", {{"k", 1}});
  const Outcome run = proofline("run --all --jobs 1 --timeout 2");
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  std::vector<std::pair<double, double>> spans;
  std::map<std::string, json> judged = verdicts();
  for (int i = 0; i < 4; ++i) {
    const json& verdict = judged["sleeper-" + std::to_string(i)];
    ASSERT_EQ(verdict.value("verdict", ""), "CONFIRMED") << verdict.dump(2);
    spans.emplace_back(verdict["notes"]["began"].get<double>(),
                       verdict["notes"]["ended"].get<double>());
  }
  std::sort(spans.begin(), spans.end());
  for (std::size_t i = 1; i < spans.size(); ++i)
    EXPECT_LE(spans[i - 1].second, spans[i].first) << "two agents ran at once";
}

}  // namespace
}  // namespace proofline
