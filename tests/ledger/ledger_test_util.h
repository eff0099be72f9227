#pragma once
// Shared fixtures of the ledger tests: scratch directories, entries, and raw SQL
// access to a ledger file (what someone with write access to the file can do).

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "src/common/canonical_json.h"
#include "src/common/sha256.h"
#include "src/ledger/job_leases.h"
#include "src/ledger/ledger.h"
#include "src/ledger/note.h"
#include "tests/support/scratch_directory.h"
#include "tests/support/shell_command.h"

namespace proofline::ledger::testing {

#define ASSERT_LEDGER_OK(expression)                     \
  do {                                                   \
    const ::proofline::ledger::Status s_ = (expression); \
    ASSERT_TRUE(s_.ok()) << s_.to_string();              \
  } while (0)

/// A fresh directory, removed with its contents at the end of the test. Tests
/// that fork many writers prefer a memory file system (/dev/shm): SIGKILL and
/// lock contention behave the same there, and fsync costs nothing.
class TempDir : public test_support::ScratchDirectory {
 public:
  explicit TempDir(bool prefer_memory = false)
      : ScratchDirectory("proofline-ledger-test",
                         prefer_memory && ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "") {}
};

/// The ledger fixture `from` (with its files FROM.key, FROM.key.state, FROM.vkey)
/// copied into `dir` as ledger.db; returns its path. Git keeps no file mode but the
/// executable bit, so the copies get the modes the signer gives its own files: the
/// secret key and its record owner-only.
inline std::string copy_ledger_fixture(const TempDir& dir, const std::string& from) {
  namespace fs = std::filesystem;
  const std::string to = dir.file("ledger.db");
  for (const char* suffix : {"", ".key", ".key.state", ".vkey"}) {
    fs::copy_file(from + suffix, to + suffix);
  }
  for (const char* secret : {".key", ".key.state"}) {
    fs::permissions(to + secret, fs::perms::owner_read | fs::perms::owner_write);
  }
  return to;
}

inline NewEntry verdict(const std::string& claim_id, int index) {
  NewEntry entry;
  entry.kind = EntryKind::kVerdict;
  entry.claim_id = claim_id;
  entry.payload = {{"verdict", index % 3 == 0 ? "confirmed" : "refuted"},
                   {"value", 0.125 * index},
                   {"marker", "m" + std::to_string(100000 + index)},
                   {"provenance", {{"host", "test"}, {"exit_status", 0}}}};
  return entry;
}

/// A verdict of job (claim_version, inputs_key) with `verdict` and `rerun_of`, the
/// way the orchestrator writes one: unique under its job and rerun unless its
/// verdict is ERROR. The key's spelling is the test's own; to the ledger it is
/// opaque text (src/claims/verdict_key.h spells the orchestrator's).
inline NewEntry job_verdict(const std::string& claim_id, int claim_version,
                            const std::string& inputs_key, const std::string& verdict,
                            nlohmann::json rerun_of = nullptr) {
  NewEntry entry{EntryKind::kVerdict,
                 claim_id,
                 {{"claim_version", claim_version},
                  {"inputs_key", inputs_key},
                  {"verdict", verdict},
                  {"rerun_of", rerun_of}}};
  if (verdict != "ERROR") {
    entry.unique_key =
        UniqueKey{nlohmann::json::array({claim_version, inputs_key, rerun_of}).dump()};
  }
  return entry;
}

/// The key prefix of every decisive verdict of job (claim_version, inputs_key),
/// in job_verdict's spelling.
inline std::string job_prefix(int claim_version, const std::string& inputs_key) {
  return "[" + std::to_string(claim_version) + "," + nlohmann::json(inputs_key).dump() + ",";
}

/// The job leases of `ledger` (a writer).
inline std::unique_ptr<JobLeases> leases_of(Ledger& ledger) {
  std::unique_ptr<JobLeases> leases;
  const Status status = JobLeases::open(ledger, &leases);
  EXPECT_TRUE(status.ok()) << status.to_string();
  return leases;
}

/// A lease request for `job`, decided by its verdicts as job_verdict keys them.
inline LeaseRequest request_for(const JobKey& job) {
  LeaseRequest request;
  request.decided_key_prefix = job_prefix(job.claim_version, job.inputs_key);
  return request;
}

/// A fresh Ed25519 log key.
inline std::shared_ptr<note::Signer> new_key(const std::string& name = "example.org/test-log") {
  auto signer = std::make_shared<note::Signer>();
  EXPECT_TRUE(note::generate_signer(name, signer.get()).ok());
  return signer;
}

/// Options of a writer that signs every append with `signer`.
inline Options signed_by(std::shared_ptr<note::Signer> signer) {
  Options options;
  options.signer = std::move(signer);
  return options;
}

inline std::unique_ptr<Ledger> open_ledger(const std::string& path, Options options = Options()) {
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::open(path, options, &ledger);
  EXPECT_TRUE(status.ok()) << status.to_string();
  return ledger;
}

inline std::unique_ptr<Ledger> open_reader(const std::string& path) {
  Options options;
  options.read_only = true;
  options.create_if_missing = false;
  return open_ledger(path, options);
}

/// What a run of the proofline program printed, and its exit status.
using CommandResult = test_support::ShellOutcome;

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Runs `ENV proofline ARGS` in `dir` (a shell line: the caller quotes the arguments).
inline CommandResult run_proofline(const TempDir& dir, const std::string& args,
                                   const std::string& env = "") {
  return test_support::run_shell(dir, env + " " + test_support::bin("proofline") + " " + args);
}

/// Runs `sql` on the file through a plain SQLite connection; returns SQLite's
/// error message, or "" on success.
inline std::string raw_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) {
    std::string message = sqlite3_errmsg(db);
    sqlite3_close(db);
    return message;
  }
  char* error = nullptr;
  std::string message;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    message = error != nullptr ? error : "error";
  }
  sqlite3_free(error);
  sqlite3_close(db);
  return message;
}

/// Every row of `sql` as text columns (NULL as "").
inline std::vector<std::vector<std::string>> rows_of(const std::string& path,
                                                     const std::string& sql) {
  std::vector<std::vector<std::string>> rows;
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) == SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK) {
      while (sqlite3_step(statement) == SQLITE_ROW) {
        std::vector<std::string> row;
        for (int i = 0; i < sqlite3_column_count(statement); ++i) {
          const unsigned char* text = sqlite3_column_text(statement, i);
          row.push_back(text != nullptr ? reinterpret_cast<const char*>(text) : "");
        }
        rows.push_back(std::move(row));
      }
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return rows;
}

/// The first column of the first row of `sql`, as text.
inline std::string raw_query(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::string result;
  if (sqlite3_open(path.c_str(), &db) == SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK &&
        sqlite3_step(statement) == SQLITE_ROW) {
      const unsigned char* text = sqlite3_column_text(statement, 0);
      if (text != nullptr) result = reinterpret_cast<const char*>(text);
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return result;
}

/// The file's meta schema_version, read with plain SQLite.
inline std::string schema_version(const std::string& path) {
  return raw_query(path, "SELECT value FROM meta WHERE key = 'schema_version'");
}

/// Every stored leaf hash in seq order, hex, comma-separated.
inline std::string leaf_hashes(const std::string& path) {
  return raw_query(path,
                   "SELECT group_concat(hex(leaf_hash), ',') FROM (SELECT leaf_hash FROM "
                   "entries ORDER BY seq)");
}

inline const char* kDropTriggers =
    "DROP TRIGGER entries_no_update; DROP TRIGGER entries_no_delete; "
    "DROP TRIGGER tree_heads_no_update; DROP TRIGGER tree_heads_no_delete; "
    "DROP TRIGGER tree_nodes_no_update; DROP TRIGGER tree_nodes_no_delete; "
    "DROP TRIGGER checkpoints_no_update; DROP TRIGGER checkpoints_no_delete; "
    "DROP TRIGGER claims_version_next;";

/// The leaf hash of an entry computed independently of entry_bytes(): SHA-256 of
/// 0x00 followed by canonical_json of the entry object whose payload is committed
/// to by its SHA-256 (schema 2: {claim_id, kind, payload_sha256, seq, time}).
inline Sha256Digest independent_leaf_hash(
    std::uint64_t seq, const std::string& kind, const std::string& claim_id,
    const std::string& time, const std::string& payload_text,
    const std::optional<Sha256Digest>& claims_map = std::nullopt) {
  nlohmann::json object = {{"seq", seq},
                           {"kind", kind},
                           {"claim_id", claim_id},
                           {"time", time},
                           {"payload_sha256", sha256_hex(payload_text)}};
  // Schema 5: the last entry of a transaction carries the claims map root.
  if (claims_map) object["claims_map"] = to_hex(*claims_map);
  return sha256(std::string(1, '\0') + canonical_json(object));
}

/// A claims_map column as `SELECT hex(claims_map)` prints it: none when empty (NULL).
inline std::optional<Sha256Digest> claims_map_of_hex(const std::string& hex) {
  Sha256Digest root{};
  if (hex.empty() || !from_hex(hex, &root)) return std::nullopt;
  return root;
}

}  // namespace proofline::ledger::testing
