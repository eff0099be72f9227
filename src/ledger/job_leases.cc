// Job leases (job_leases.h) over the connection of a SqliteLedger.
#include "src/ledger/job_leases.h"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <utility>

#include "src/common/host_name.h"
#include "src/ledger/sqlite_ledger.h"

namespace proofline::ledger {
namespace internal {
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

// This process's identity, read once per process: the start time of a pid does not
// change, and a forked child (another pid) reads its own. Parsing /proc costs about
// as much as the lease's transaction, once per job.
std::string own_process_start() {
  static std::mutex mutex;
  static long cached_pid = -1;
  static std::string cached;
  const long pid = static_cast<long>(::getpid());
  std::lock_guard<std::mutex> lock(mutex);
  if (pid != cached_pid || cached.empty()) {
    cached = process_start(pid);
    cached_pid = pid;
  }
  return cached;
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

// The range of text slots that start with `prefix`: [prefix, the least text above
// every text that starts with it). The keys of a job are one range of the claim
// index entries_by_claim_slot, so the lookup is O(log n) however many entries the
// claim has (integer slots, claim versions, sort before any text). Without an
// upper bound (a prefix of 0xff bytes only), the range is open.
std::pair<std::string, std::optional<std::string>> prefix_range(const std::string& prefix) {
  std::string high = prefix;
  while (!high.empty() && static_cast<unsigned char>(high.back()) == 0xff) high.pop_back();
  if (high.empty()) return {prefix, std::nullopt};
  high.back() = static_cast<char>(static_cast<unsigned char>(high.back()) + 1);
  return {prefix, std::move(high)};
}

}  // namespace

class SqliteJobLeases final : public JobLeases {
 public:
  static Status open(SqliteLedger* ledger, std::unique_ptr<JobLeases>* leases);
  explicit SqliteJobLeases(SqliteLedger* ledger)
      : ledger_(ledger), connection_(&ledger->connection()) {}

  Status take(const JobKey& job, const LeaseRequest& request, LeaseGrant* grant) override;
  Status take_many(const std::vector<JobKey>& jobs, const std::vector<LeaseRequest>& requests,
                   std::vector<LeaseGrant>* grants) override;
  Status release(const JobKey& job) override;
  Status append_verdict_releasing(const JobKey& job, const NewEntry& verdict,
                                  std::uint64_t* seq) override;
  Status append_verdicts_releasing(const std::vector<JobVerdict>& verdicts,
                                   std::vector<std::uint64_t>* seqs) override;

 private:
  Status prepare();
  Status take_in_transaction(const JobKey& job, const LeaseRequest& request, LeaseGrant* grant);
  /// take()'s decision and lease row for one job, inside the caller's transaction.
  Status decide(const JobKey& job, const LeaseRequest& request, LeaseGrant* grant);
  /// Deletes this process's lease row of `job`, inside the caller's transaction or alone.
  Status delete_lease(const JobKey& job);

  SqliteLedger* ledger_;  // appends its verdicts
  Connection* connection_;
  Statement decided_;
  Statement decided_unbounded_;
  Statement holder_;
  Statement take_;
  Statement release_;
};

Status SqliteJobLeases::open(SqliteLedger* ledger, std::unique_ptr<JobLeases>* leases) {
  if (ledger->connection().options().read_only) {
    return Status::invalid_argument(ledger->path() +
                                    ": cannot take job leases: the ledger was opened read-only");
  }
  auto opened = std::make_unique<SqliteJobLeases>(ledger);
  Status status = opened->prepare();
  if (!status.ok()) return status;
  *leases = std::move(opened);
  return Status::success();
}

Status SqliteJobLeases::prepare() {
  struct {
    Statement* statement;
    const char* sql;
  } const statements[] = {
      // A range of entries_by_claim_slot (a writer's file is of schema 4 or later).
      {&decided_,
       "SELECT seq FROM entries WHERE claim_id = ?1 AND slot >= ?2 AND slot < ?3 "
       "ORDER BY seq DESC LIMIT 1"},
      {&decided_unbounded_,
       "SELECT seq FROM entries WHERE claim_id = ?1 AND slot >= ?2 ORDER BY seq DESC LIMIT 1"},
      {&holder_,
       "SELECT host, pid, process_start, expires FROM job_leases WHERE claim_id = ?1 AND "
       "claim_version = ?2 AND inputs_key = ?3"},
      {&take_,
       "INSERT OR REPLACE INTO job_leases (claim_id, claim_version, inputs_key, host, pid, "
       "process_start, expires) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"},
      {&release_,
       "DELETE FROM job_leases WHERE claim_id = ?1 AND claim_version = ?2 AND inputs_key = ?3 "
       "AND host = ?4 AND pid = ?5"},
  };
  for (const auto& [statement, sql] : statements) {
    if (statement->prepare(connection_->db(), sql) != SQLITE_OK) {
      return Status::corruption(connection_->path() +
                                ": damaged ledger schema: " + sqlite3_errmsg(connection_->db()));
    }
  }
  return Status::success();
}

Status SqliteJobLeases::take(const JobKey& job, const LeaseRequest& request, LeaseGrant* grant) {
  *grant = LeaseGrant{};
  return connection_->with_relaxed_durability(
      [&] { return take_in_transaction(job, request, grant); });
}

Status SqliteJobLeases::take_in_transaction(const JobKey& job, const LeaseRequest& request,
                                            LeaseGrant* grant) {
  const std::string what = "cannot take the lease of job " + job.inputs_key.substr(0, 12);
  Status status = connection_->begin_immediate(what);
  if (!status.ok()) return status;
  const Connection::RollbackOnExit end{connection_};
  status = decide(job, request, grant);
  if (!status.ok()) return status;
  return connection_->commit(what);
}

Status SqliteJobLeases::take_many(const std::vector<JobKey>& jobs,
                                  const std::vector<LeaseRequest>& requests,
                                  std::vector<LeaseGrant>* grants) {
  if (requests.size() != jobs.size())
    return Status::invalid_argument(ledger_->path() + ": " + std::to_string(jobs.size()) +
                                    " jobs to lease but " + std::to_string(requests.size()) +
                                    " requests");
  std::vector<LeaseGrant> granted(jobs.size());
  const Status status = connection_->with_relaxed_durability([&] {
    const std::string what = "cannot take the leases of " + std::to_string(jobs.size()) + " jobs";
    Status step = connection_->begin_immediate(what);
    if (!step.ok()) return step;
    const Connection::RollbackOnExit end{connection_};
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      step = decide(jobs[i], requests[i], &granted[i]);
      if (!step.ok()) return step;
    }
    return connection_->commit(what);
  });
  if (status.ok()) *grants = std::move(granted);
  return status;
}

Status SqliteJobLeases::decide(const JobKey& job, const LeaseRequest& request, LeaseGrant* grant) {
  const std::string what = "cannot take the lease of job " + job.inputs_key.substr(0, 12);
  int rc;
  if (!request.decided_key_prefix.empty()) {
    const auto [low, high] = prefix_range(request.decided_key_prefix);
    Statement& decided = high ? decided_ : decided_unbounded_;
    StatementReset reset(&decided);
    decided.bind_text(1, job.claim_id);
    decided.bind_text(2, low);
    if (high) decided.bind_text(3, *high);
    rc = decided.step();
    if (rc == SQLITE_ROW)
      grant->decided_seq = static_cast<std::uint64_t>(decided.column_int64(0));
    else if (rc != SQLITE_DONE)
      return connection_->error(what, rc);
  }
  if (grant->decided_seq && !request.even_if_decided) {
    grant->outcome = LeaseGrant::Outcome::kDecided;
    return Status::success();
  }

  const std::string& host = host_name();
  const long pid = static_cast<long>(::getpid());
  const std::string& start = own_process_start();
  const std::int64_t now = unix_now();
  {
    StatementReset reset(&holder_);
    bind_job(&holder_, job);
    rc = holder_.step();
    if (rc == SQLITE_ROW) {
      const std::string held_host(holder_.column_text(0));
      const long held_pid = static_cast<long>(holder_.column_int64(1));
      const std::string held_start(holder_.column_text(2));
      const std::int64_t expires = holder_.column_int64(3);
      const bool mine = held_host == host && held_pid == pid && held_start == start;
      // On this host the holder's liveness is known; elsewhere only the expiry tells.
      const bool alive = held_host == host ? process_start(held_pid) == held_start : expires > now;
      if (!mine && alive) {
        grant->outcome = LeaseGrant::Outcome::kHeld;
        grant->holder = "pid " + std::to_string(held_pid) + " on " + held_host;
        return Status::success();
      }
    } else if (rc != SQLITE_DONE) {
      return connection_->error(what, rc);
    }
  }

  {
    StatementReset reset(&take_);
    bind_job(&take_, job);
    take_.bind_text(4, host);
    take_.bind_int64(5, pid);
    take_.bind_text(6, start);
    take_.bind_int64(7, now + request.ttl_seconds);
    rc = take_.step();
    if (rc != SQLITE_DONE) return connection_->error(what, rc);
  }
  grant->outcome = LeaseGrant::Outcome::kTaken;
  return Status::success();
}

Status SqliteJobLeases::delete_lease(const JobKey& job) {
  StatementReset reset(&release_);
  bind_job(&release_, job);
  release_.bind_text(4, host_name());
  release_.bind_int64(5, static_cast<std::int64_t>(::getpid()));
  const int rc = release_.step();
  if (rc != SQLITE_DONE) return connection_->error("cannot release a job lease", rc);
  return Status::success();
}

Status SqliteJobLeases::release(const JobKey& job) {
  return connection_->with_relaxed_durability([&] { return delete_lease(job); });
}

Status SqliteJobLeases::append_verdict_releasing(const JobKey& job, const NewEntry& verdict,
                                                 std::uint64_t* seq) {
  std::vector<std::uint64_t> seqs;
  Status status = append_verdicts_releasing({JobVerdict{job, verdict}}, &seqs);
  if (status.ok() && seq != nullptr) *seq = seqs.front();
  return status;
}

Status SqliteJobLeases::append_verdicts_releasing(const std::vector<JobVerdict>& verdicts,
                                                  std::vector<std::uint64_t>* seqs) {
  std::vector<NewEntry> batch;
  batch.reserve(verdicts.size());
  for (const JobVerdict& job_verdict : verdicts) {
    const JobKey& job = job_verdict.job;
    const NewEntry& verdict = job_verdict.verdict;
    const std::string where = connection_->path() + ": cannot append the verdict of job " +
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
  return ledger_->append_batch_then(batch, seqs, [&] {
    for (const JobVerdict& job_verdict : verdicts) {
      Status released = delete_lease(job_verdict.job);
      if (!released.ok()) return released;
    }
    return Status::success();
  });
}

}  // namespace internal

Status JobLeases::open(Ledger& ledger, std::unique_ptr<JobLeases>* leases) {
  auto* sqlite = dynamic_cast<internal::SqliteLedger*>(&ledger);
  if (sqlite == nullptr) {
    return Status::invalid_argument("job leases need a ledger opened by Ledger::open");
  }
  return internal::SqliteJobLeases::open(sqlite, leases);
}

}  // namespace proofline::ledger
