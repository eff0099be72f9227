// Job leases (schema.sql, table job_leases): the lock that keeps concurrent runs on
// one ledger from launching the same job. Taking one is a decision and is made in
// one BEGIN IMMEDIATE transaction: is a decisive verdict recorded, does a live
// process hold the job, and if neither, the lease is this process's.
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "ledger/sqlite_ledger.h"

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

std::string this_host() {
  char name[256] = {0};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::int64_t unix_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Binds the job's three key columns to parameters 1, 2 and 3.
void bind_job(Statement* statement, const JobKey& job) {
  statement->BindText(1, job.claim_id);
  statement->BindInt64(2, job.claim_version);
  statement->BindText(3, job.inputs_key);
}

}  // namespace

// A lease is a lock, not a record: losing one to a power cut loses nothing (its
// holder is gone too), so its transactions skip the fsync that synchronous=FULL
// gives every entry. In WAL mode that keeps the file consistent; the next entry's
// commit syncs the lease rows along with it.
class SqliteLedger::LeaseDurability {
 public:
  explicit LeaseDurability(SqliteLedger* ledger) : ledger_(ledger) {
    ledger_->Exec("PRAGMA synchronous=NORMAL", "cannot configure");
  }
  ~LeaseDurability() { ledger_->Exec("PRAGMA synchronous=FULL", "cannot configure"); }

 private:
  SqliteLedger* ledger_;
};

Status SqliteLedger::TakeJobLease(const JobKey& job, const LeaseRequest& request,
                                  LeaseGrant* grant) {
  if (options_.read_only) {
    return Status::InvalidArgument(path_ +
                                   ": cannot take a job lease: the ledger was opened "
                                   "read-only");
  }
  *grant = LeaseGrant{};
  const LeaseDurability lease_durability(this);
  const std::string what = "cannot take the lease of job " + job.inputs_key.substr(0, 12);
  Status status = BeginImmediate(what);
  if (!status.ok()) return status;
  struct EndTransaction {
    SqliteLedger* ledger;
    ~EndTransaction() { ledger->Rollback(); }
  } end{this};

  // The WHERE terms repeat the partial index verdicts_decisive_once's.
  Statement decided;
  int rc = decided.Prepare(
      db_.get(),
      "SELECT seq FROM entries WHERE kind = 'verdict' AND json_extract(payload, '$.verdict') <> "
      "'ERROR' AND json_extract(payload, '$.inputs_key') IS NOT NULL AND claim_id = ?1 AND "
      "json_extract(payload, '$.claim_version') = ?2 AND "
      "json_extract(payload, '$.inputs_key') = ?3 ORDER BY seq DESC LIMIT 1");
  if (rc != SQLITE_OK) return Error(what, rc);
  bind_job(&decided, job);
  rc = decided.Step();
  if (rc == SQLITE_ROW)
    grant->decided_seq = static_cast<std::uint64_t>(decided.ColumnInt64(0));
  else if (rc != SQLITE_DONE)
    return Error(what, rc);
  decided.Reset();
  if (grant->decided_seq && !request.even_if_decided) {
    grant->outcome = LeaseGrant::Outcome::kDecided;
    return Status::OK();
  }

  const std::string host = this_host();
  const long pid = static_cast<long>(::getpid());
  const std::string start = process_start(pid);
  const std::int64_t now = unix_now();
  Statement holder;
  rc = holder.Prepare(db_.get(),
                      "SELECT host, pid, process_start, expires FROM job_leases WHERE claim_id = "
                      "?1 AND claim_version = ?2 AND inputs_key = ?3");
  if (rc != SQLITE_OK) return Error(what, rc);
  bind_job(&holder, job);
  rc = holder.Step();
  if (rc == SQLITE_ROW) {
    const std::string held_host(holder.ColumnText(0));
    const long held_pid = static_cast<long>(holder.ColumnInt64(1));
    const std::string held_start(holder.ColumnText(2));
    const std::int64_t expires = holder.ColumnInt64(3);
    const bool mine = held_host == host && held_pid == pid && held_start == start;
    // On this host the holder's liveness is known; elsewhere only the expiry tells.
    const bool alive = held_host == host ? process_start(held_pid) == held_start : expires > now;
    if (!mine && alive) {
      grant->outcome = LeaseGrant::Outcome::kHeld;
      grant->holder = "pid " + std::to_string(held_pid) + " on " + held_host;
      return Status::OK();
    }
  } else if (rc != SQLITE_DONE) {
    return Error(what, rc);
  }
  holder.Reset();

  Statement take;
  rc = take.Prepare(db_.get(),
                    "INSERT OR REPLACE INTO job_leases (claim_id, claim_version, inputs_key, host, "
                    "pid, process_start, expires) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  if (rc != SQLITE_OK) return Error(what, rc);
  bind_job(&take, job);
  take.BindText(4, host);
  take.BindInt64(5, pid);
  take.BindText(6, start);
  take.BindInt64(7, now + request.ttl_seconds);
  rc = take.Step();
  if (rc != SQLITE_DONE) return Error(what, rc);
  status = Commit(what);
  if (!status.ok()) return status;
  grant->outcome = LeaseGrant::Outcome::kTaken;
  return Status::OK();
}

Status SqliteLedger::ReleaseJobLease(const JobKey& job) {
  if (options_.read_only) return Status::OK();
  const LeaseDurability lease_durability(this);
  Statement release;
  int rc = release.Prepare(db_.get(),
                           "DELETE FROM job_leases WHERE claim_id = ?1 AND claim_version = ?2 AND "
                           "inputs_key = ?3 AND host = ?4 AND pid = ?5");
  if (rc != SQLITE_OK) return Error("cannot release a job lease", rc);
  const std::string host = this_host();
  bind_job(&release, job);
  release.BindText(4, host);
  release.BindInt64(5, static_cast<std::int64_t>(::getpid()));
  rc = release.Step();
  if (rc != SQLITE_DONE) return Error("cannot release a job lease", rc);
  return Status::OK();
}

}  // namespace proofline::ledger::internal
