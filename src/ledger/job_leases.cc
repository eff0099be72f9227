// Job leases (schema.sql, table job_leases): the lock that keeps concurrent runs on
// one ledger from launching the same job. Taking one is a decision and is made in
// one BEGIN IMMEDIATE transaction: is a decisive verdict recorded, does a live
// process hold the job, and if neither, the lease is this process's.
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "src/common/canonical_json.h"
#include "src/ledger/sqlite_ledger.h"

namespace proofline::ledger::internal {
namespace {

// The identity of a process that survives pid reuse: the boot and the start time
// (clock ticks since boot, /proc/PID/stat field 22). Empty if it cannot be read,
// which is what a process that has exited gives.
std::string process_start(long pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  // The command name (field 2) is in parentheses and may hold spaces: count after ')'.
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return "";
  std::istringstream fields(text.substr(close + 1));
  std::string field;
  for (int index = 3; index <= 22 && fields >> field; ++index) {
    if (index == 22) {
      static const std::string boot = [] {
        std::ifstream id("/proc/sys/kernel/random/boot_id");
        std::string line;
        std::getline(id, line);
        return line;
      }();
      return boot + "/" + field;
    }
  }
  return "";
}

// This process's identity. Read for every call: a forked child has its own, and a
// cache shared by threads would need a lock for the few microseconds one read costs
// beside the transaction the lease takes.
std::string own_process_start() { return process_start(static_cast<long>(::getpid())); }

// Read once: a process does not change hosts.
const std::string& this_host() {
  static const std::string host = [] {
    char name[256] = {0};
    if (::gethostname(name, sizeof name - 1) != 0) return std::string("unknown");
    return std::string(name);
  }();
  return host;
}

std::int64_t unix_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Binds the job's three key columns to parameters 1, 2 and 3.
void bind_job(Statement* statement, const JobKey& job) {
  statement->bind_text(1, job.claim_id);
  statement->bind_int64(2, job.claim_version);
  statement->bind_text(3, job.inputs_key);
}

// A decisive verdict's slot in the unique index entries_by_claim_slot is the JSON
// array [claim_version,inputs_key,rerun_of] that json_extract writes, each value
// spelled as in the payload: canonical JSON, as canonical_json writes them. Every
// key of the job starts with "[V,K," and is below "[V,K-" (',' + 1 = '-'), so the
// lookup is a range of that index, O(log n), however many verdicts the claim has
// (other slots are integers, which sort before any text).
std::pair<std::string, std::string> decisive_key_range(const JobKey& job) {
  std::string low = "[" + std::to_string(job.claim_version) + "," +
                    canonical_json(nlohmann::json(job.inputs_key)) + ",";
  std::string high = low;
  high.back() = ',' + 1;
  return {std::move(low), std::move(high)};
}

}  // namespace

// A lease is a lock, not a record: losing one to a power cut loses nothing (its
// holder is gone too), so its transactions skip the fsync that synchronous=FULL
// gives every entry. In WAL mode that keeps the file consistent; the next entry's
// commit syncs the lease rows along with it.
Status SqliteLedger::with_lease_durability(const std::function<Status()>& body) {
  Status status = exec("PRAGMA synchronous=NORMAL", "cannot configure");
  if (!status.ok()) return status;
  synchronous_full_ = false;
  status = body();
  const Status restored = restore_full_sync();
  return status.ok() ? restored : status;
}

Status SqliteLedger::restore_full_sync() {
  if (synchronous_full_) return Status::success();
  Status status = exec("PRAGMA synchronous=FULL", "cannot restore synchronous=FULL");
  if (status.ok()) synchronous_full_ = true;
  return status;
}

Status SqliteLedger::prepare_leases() {
  struct {
    Statement* statement;
    const char* sql;
  } const statements[] = {
      // A range of entries_by_claim_slot. Only a writer takes leases, and a writer's
      // file is of schema 3 (a version-2 file read-only has no slots: not prepared).
      {&lease_decided_, schema_version_ >= 3
                            ? "SELECT seq FROM entries WHERE claim_id = ?1 AND slot >= ?4 AND "
                              "slot < ?5 ORDER BY seq DESC LIMIT 1"
                            : nullptr},
      {&lease_holder_,
       "SELECT host, pid, process_start, expires FROM job_leases WHERE claim_id = ?1 AND "
       "claim_version = ?2 AND inputs_key = ?3"},
      {&lease_take_,
       "INSERT OR REPLACE INTO job_leases (claim_id, claim_version, inputs_key, host, pid, "
       "process_start, expires) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"},
      {&lease_release_,
       "DELETE FROM job_leases WHERE claim_id = ?1 AND claim_version = ?2 AND inputs_key = ?3 "
       "AND host = ?4 AND pid = ?5"},
  };
  for (const auto& [statement, sql] : statements) {
    if (sql == nullptr) continue;
    if (statement->prepare(db_.get(), sql) != SQLITE_OK) {
      return Status::corruption(path_ + ": damaged ledger schema: " + sqlite3_errmsg(db_.get()));
    }
  }
  return Status::success();
}

Status SqliteLedger::take_job_lease(const JobKey& job, const LeaseRequest& request,
                                    LeaseGrant* grant) {
  if (options_.read_only) {
    return Status::invalid_argument(path_ +
                                    ": cannot take a job lease: the ledger was opened "
                                    "read-only");
  }
  *grant = LeaseGrant{};
  return with_lease_durability([&] { return take_lease_in_transaction(job, request, grant); });
}

Status SqliteLedger::take_lease_in_transaction(const JobKey& job, const LeaseRequest& request,
                                               LeaseGrant* grant) {
  const std::string what = "cannot take the lease of job " + job.inputs_key.substr(0, 12);
  Status status = begin_immediate(what);
  if (!status.ok()) return status;
  const RollbackOnExit end{this};

  int rc;
  {
    const auto [low, high] = decisive_key_range(job);
    StatementReset reset(&lease_decided_);
    lease_decided_.bind_text(1, job.claim_id);
    lease_decided_.bind_text(4, low);
    lease_decided_.bind_text(5, high);
    rc = lease_decided_.step();
    if (rc == SQLITE_ROW)
      grant->decided_seq = static_cast<std::uint64_t>(lease_decided_.column_int64(0));
    else if (rc != SQLITE_DONE)
      return error(what, rc);
  }
  if (grant->decided_seq && !request.even_if_decided) {
    grant->outcome = LeaseGrant::Outcome::kDecided;
    return Status::success();
  }

  const std::string& host = this_host();
  const long pid = static_cast<long>(::getpid());
  const std::string& start = own_process_start();
  const std::int64_t now = unix_now();
  {
    StatementReset reset(&lease_holder_);
    bind_job(&lease_holder_, job);
    rc = lease_holder_.step();
    if (rc == SQLITE_ROW) {
      const std::string held_host(lease_holder_.column_text(0));
      const long held_pid = static_cast<long>(lease_holder_.column_int64(1));
      const std::string held_start(lease_holder_.column_text(2));
      const std::int64_t expires = lease_holder_.column_int64(3);
      const bool mine = held_host == host && held_pid == pid && held_start == start;
      // On this host the holder's liveness is known; elsewhere only the expiry tells.
      const bool alive = held_host == host ? process_start(held_pid) == held_start : expires > now;
      if (!mine && alive) {
        grant->outcome = LeaseGrant::Outcome::kHeld;
        grant->holder = "pid " + std::to_string(held_pid) + " on " + held_host;
        return Status::success();
      }
    } else if (rc != SQLITE_DONE) {
      return error(what, rc);
    }
  }

  {
    StatementReset reset(&lease_take_);
    bind_job(&lease_take_, job);
    lease_take_.bind_text(4, host);
    lease_take_.bind_int64(5, pid);
    lease_take_.bind_text(6, start);
    lease_take_.bind_int64(7, now + request.ttl_seconds);
    rc = lease_take_.step();
    if (rc != SQLITE_DONE) return error(what, rc);
  }
  status = commit(what);
  if (!status.ok()) return status;
  grant->outcome = LeaseGrant::Outcome::kTaken;
  return Status::success();
}

Status SqliteLedger::delete_lease(const JobKey& job) {
  StatementReset reset(&lease_release_);
  bind_job(&lease_release_, job);
  lease_release_.bind_text(4, this_host());
  lease_release_.bind_int64(5, static_cast<std::int64_t>(::getpid()));
  const int rc = lease_release_.step();
  if (rc != SQLITE_DONE) return error("cannot release a job lease", rc);
  return Status::success();
}

Status SqliteLedger::release_job_lease(const JobKey& job) {
  if (options_.read_only) return Status::success();
  return with_lease_durability([&] { return delete_lease(job); });
}

Status SqliteLedger::append_verdict_releasing_lease(const JobKey& job, const NewEntry& verdict,
                                                    std::uint64_t* seq) {
  std::vector<std::uint64_t> seqs;
  Status status = append_verdicts_releasing_leases({JobVerdict{job, verdict}}, &seqs);
  if (status.ok() && seq != nullptr) *seq = seqs.front();
  return status;
}

Status SqliteLedger::append_verdicts_releasing_leases(const std::vector<JobVerdict>& verdicts,
                                                      std::vector<std::uint64_t>* seqs) {
  std::vector<NewEntry> batch;
  batch.reserve(verdicts.size());
  for (const JobVerdict& job_verdict : verdicts) {
    const JobKey& job = job_verdict.job;
    const NewEntry& verdict = job_verdict.verdict;
    const std::string where = path_ + ": cannot append the verdict of job " +
                              job.inputs_key.substr(0, 12) + " of claim " + job.claim_id;
    // The lease released must be the verdict's own job's.
    const nlohmann::json& payload = verdict.payload;
    const auto version = payload.is_object() ? payload.find("claim_version") : payload.end();
    const auto key = payload.is_object() ? payload.find("inputs_key") : payload.end();
    if (verdict.kind != EntryKind::kVerdict || verdict.claim_id != job.claim_id ||
        version == payload.end() || !version->is_number_integer() ||
        version->get<std::int64_t>() != job.claim_version || key == payload.end() ||
        !key->is_string() || key->get_ref<const std::string&>() != job.inputs_key) {
      return Status::invalid_argument(where +
                                      ": expected a verdict entry whose claim_id, "
                                      "payload.claim_version and payload.inputs_key are the job's");
    }
    batch.push_back(verdict);
  }
  std::vector<Prepared> entries;
  Status status = canonicalize_batch(batch, &entries);
  if (!status.ok()) return status;
  if (entries.empty()) {
    if (seqs != nullptr) seqs->clear();
    return Status::success();
  }
  return append_canonical(entries, seqs, [&] {
    for (const JobVerdict& job_verdict : verdicts) {
      Status released = delete_lease(job_verdict.job);
      if (!released.ok()) return released;
    }
    return Status::success();
  });
}

}  // namespace proofline::ledger::internal
