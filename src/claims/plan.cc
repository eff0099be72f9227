#include "src/claims/plan.h"

#include <glob.h>
#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>

#include "src/claims/agent_locator.h"
#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/common/sha256.h"
#include "src/models/default_model.h"

namespace proofline::claims {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string claim_directory(const Claim& claim) {
  std::error_code error;
  fs::path path = fs::absolute(claim.source_path, error);
  if (error) path = claim.source_path;
  return path.lexically_normal().parent_path().string();
}

// The hashes file_sha256 remembers (plan.h).
class FileHashCache {
 public:
  std::string sha256_of(const std::string& path) {
    struct stat before {};
    if (::stat(path.c_str(), &before) != 0) return sha256_file_hex(path);  // it names the error
    const Key key = key_of(path, before);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (auto it = known_.find(key); it != known_.end()) return it->second;
    }
    std::string hash = sha256_file_hex(path);
    struct stat after {};
    // Kept only when the file stood still while it was read, and its last change is
    // older than a tick of the file system's clock could hide (a second).
    if (::stat(path.c_str(), &after) == 0 && key_of(path, after) == key && settled(after)) {
      std::lock_guard<std::mutex> lock(mutex_);
      known_.emplace(key, hash);
    }
    return hash;
  }

 private:
  using Key = std::tuple<std::string, dev_t, ino_t, off_t, std::int64_t, std::int64_t>;
  static std::int64_t nanoseconds(const timespec& t) {
    return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
  }
  static Key key_of(const std::string& path, const struct stat& info) {
    return Key{path,
               info.st_dev,
               info.st_ino,
               info.st_size,
               nanoseconds(info.st_mtim),
               nanoseconds(info.st_ctim)};
  }
  static bool settled(const struct stat& info) {
    timespec now{};
    ::clock_gettime(CLOCK_REALTIME, &now);
    const std::int64_t newest = std::max(nanoseconds(info.st_mtim), nanoseconds(info.st_ctim));
    return nanoseconds(now) - newest >= kSettledNanoseconds;
  }
  static constexpr std::int64_t kSettledNanoseconds = 1000000000;
  std::mutex mutex_;
  std::map<Key, std::string> known_;
};

json merged_params(const json& study, const json& agent_params) {
  json params = study.is_object() ? study : json::object();
  for (const auto& item : agent_params.items()) params[item.key()] = item.value();
  return params;
}

// `"key":` and the canonical string `value`, then `,`: one member of a canonical
// object written key by key.
void append_member(const char* key, const std::string& value, std::string* out) {
  *out += '"';
  *out += key;
  *out += "\":";
  append_canonical_string(value, out);
  *out += ',';
}

// The tail `"params":P,"role":R,"roster_index":I}` both canonical objects below end
// with, P being canonical_json(job.params).
void append_job_tail(const Job& job, const std::string& params, std::string* out) {
  *out += "\"params\":";
  *out += params;
  *out += ',';
  append_member("role", to_string(job.role), out);
  *out += "\"roster_index\":";
  *out += std::to_string(job.roster_index);
  *out += '}';
}

// sha256 of canonical_json({claim_hash, params, role, roster_index}), its first four
// bytes big-endian; written key by key in canonical order (`params`:
// canonical_json(job.params)).
std::uint32_t seed_of(const Job& job, const std::string& params) {
  std::string text = "{";
  text.reserve(params.size() + 160);
  append_member("claim_hash", job.claim_hash, &text);
  append_job_tail(job, params, &text);
  const Sha256Digest digest = sha256(text);
  return (std::uint32_t{digest[0]} << 24) | (std::uint32_t{digest[1]} << 16) |
         (std::uint32_t{digest[2]} << 8) | std::uint32_t{digest[3]};
}

bool is_readable_file(const std::string& path) {
  std::error_code error;
  return fs::is_regular_file(path, error);
}

// sha256_hex of canonical_json({agent_sha256, claim_hash, [extra_inputs,]
// model_sha256, params, role, roster_index}), written key by key in canonical
// order. Only a job that declares extra inputs has the member, so no other key
// changes.
std::string inputs_key_of(const Job& job, const std::string& params) {
  std::string text = "{";
  text.reserve(params.size() + 320);
  append_member("agent_sha256", job.agent_sha256, &text);
  append_member("claim_hash", job.claim_hash, &text);
  if (!job.extra_inputs.is_null()) {
    text += "\"extra_inputs\":";
    text += canonical_json(job.extra_inputs);
    text += ',';
  }
  append_member("model_sha256", job.model_sha256, &text);
  append_job_tail(job, params, &text);
  return sha256_hex(text);
}

// The commit of the git repository holding `directory` ("-dirty" with uncommitted
// changes to tracked files), or "" outside a repository. Asked of git once per
// directory and process.
std::string repository_commit(const std::string& directory) {
  static std::mutex mutex;
  static std::map<std::string, std::string> known;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = known.find(directory); it != known.end()) return it->second;
  std::string quoted = "'";
  for (char c : directory) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  auto read = [](const std::string& command) {
    std::string out;
    if (FILE* pipe = ::popen(command.c_str(), "r")) {
      char buffer[256];
      while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
      ::pclose(pipe);
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  };
  std::string commit = read("git -C " + quoted + " rev-parse HEAD 2>/dev/null");
  if (commit.size() == 40 &&
      !read("git -C " + quoted + " status --porcelain --untracked-files=no 2>/dev/null").empty()) {
    commit += "-dirty";
  }
  if (commit.size() < 40) commit.clear();
  known[directory] = commit;
  return commit;
}

// {pattern: {file: sha256}} for every declared pattern, files relative to `base`
// (a pattern matching nothing maps to {}, so a file appearing changes the key too).
json extra_inputs_of(const std::vector<std::string>& patterns, const std::string& base) {
  json inputs = json::object();
  for (const std::string& pattern : patterns) {
    json files = json::object();
    const fs::path absolute =
        fs::path(pattern).is_absolute() ? fs::path(pattern) : fs::path(base) / pattern;
    glob_t matches{};
    if (::glob(absolute.string().c_str(), 0, nullptr, &matches) == 0) {
      for (std::size_t i = 0; i < matches.gl_pathc; ++i) {
        const std::string path = matches.gl_pathv[i];
        if (!is_readable_file(path)) continue;
        files[fs::path(path).lexically_relative(base).string()] = file_sha256(path);
      }
    }
    ::globfree(&matches);
    inputs[pattern] = std::move(files);
  }
  return inputs;
}

// default_agent_directories() once per process and $PROOFLINE_AGENT_PATH value: it
// reads /proc/self/exe, which cost more than the rest of a cheap claim's plan.
std::vector<std::string> cached_default_agent_directories() {
  static std::mutex mutex;
  static std::map<std::string, std::vector<std::string>> known;
  const char* extra = std::getenv("PROOFLINE_AGENT_PATH");
  const std::string key = extra ? std::string("=") + extra : std::string();
  std::lock_guard<std::mutex> lock(mutex);
  auto found = known.find(key);
  if (found == known.end()) found = known.emplace(key, default_agent_directories()).first;
  return found->second;
}

class Planner {
 public:
  Planner(const Claim& claim, int version, const PlanOptions& options)
      : claim_(claim), version_(version), options_(options), base_(claim_directory(claim)) {
    directories_ = options.agent_directories;
    if (options.use_default_agent_directories) {
      for (const std::string& d : cached_default_agent_directories()) directories_.push_back(d);
    }
  }

  std::vector<Job> plan() {
    std::vector<Job> jobs;
    for (std::size_t i = 0; i < claim_.rebuilds.size(); ++i) {
      jobs.push_back(plan_one(Role::kRebuild, static_cast<int>(i), claim_.rebuilds[i]));
    }
    for (std::size_t i = 0; i < claim_.skeptics.size(); ++i) {
      jobs.push_back(plan_one(Role::kSkeptic, static_cast<int>(i), claim_.skeptics[i]));
    }
    return jobs;
  }

 private:
  void problem(Job& job, const std::string& message) const {
    if (!options_.tolerate_missing) throw InputError(message);
    if (job.problem.empty()) job.problem = message;
  }

  Job plan_one(Role role, int index, const AgentSpec& spec) {
    Job job;
    job.claim_id = claim_.id;
    job.claim_hash = claim_.hash;
    job.claim_version = version_;
    job.role = role;
    job.roster_index = index;
    job.agent = spec;
    job.params = merged_params(claim_.study, spec.params);
    const std::string at = "$." + job.roster_label();

    try {
      auto look = [&] {
        AgentLookups::Found found;
        found.executable = locate_agent(spec, claim_.source_path, at + ".agent", directories_);
        found.sha256 = file_sha256(found.executable);
        std::error_code error;
        const fs::path real = fs::canonical(found.executable, error);
        if (!error) found.real_path = real.string();
        return found;
      };
      const AgentLookups::Found found =
          options_.agent_lookups ? options_.agent_lookups->find(lookup_key(spec), look) : look();
      job.executable = found.executable;
      job.agent_sha256 = found.sha256;
      job.agent_real_path = found.real_path;
    } catch (const InputError& error) {
      problem(job, error.what());
    }

    if (job.params.contains("model")) {
      // The model key may come from the agent's params or from the study.
      const std::string model_at =
          spec.params.contains("model") ? at + ".params.model" : std::string("$.study.model");
      const json& model = job.params["model"];
      if (!model.is_string() || model.get<std::string>().empty()) {
        problem(job,
                claim_.source_path + ": " + model_at +
                    ": expected a model file path (a non-empty string), found " +
                    (model.is_string() ? std::string("an empty string") : json_type_phrase(model)));
      } else {
        fs::path path(model.get<std::string>());
        if (path.is_relative()) path = fs::path(base_) / path;
        job.model_path = path.lexically_normal().string();
        if (!is_readable_file(job.model_path)) {
          problem(job, claim_.source_path + ": " + model_at + ": expected a model file at " +
                           job.model_path + ", found none");
          job.model_path.clear();
        } else {
          job.model_sha256 = file_sha256(job.model_path);
        }
      }
    } else if (!claim_.study.empty()) {  // no study and no model: no robot for the job
      job.model_path = options_.default_model_path;
      job.model_sha256 = options_.default_model_sha256;
      if (job.model_sha256.empty()) {
        if (!job.model_path.empty() && is_readable_file(job.model_path)) {
          job.model_sha256 = file_sha256(job.model_path);
        } else {
          problem(job, claim_.source_path + ": " + at +
                           ": expected the default model file, found " +
                           (job.model_path.empty() ? std::string("no default model given")
                                                   : "none at " + job.model_path));
        }
      }
    }
    std::vector<std::string> patterns = claim_.inputs;
    patterns.insert(patterns.end(), spec.inputs.begin(), spec.inputs.end());
    if (!patterns.empty()) job.extra_inputs = extra_inputs_of(patterns, base_);
    job.inputs_base = base_;
    job.claim_commit = repository_commit(base_);
    const std::string params = canonical_json(job.params);
    job.seed = seed_of(job, params);
    job.inputs_key = inputs_key_of(job, params);
    return job;
  }

  // What an agent's lookup depends on: its path, or its name and where names are
  // looked up.
  std::string lookup_key(const AgentSpec& spec) const {
    if (!spec.path.empty()) return "path\n" + spec.path;
    std::string key = "name\n" + spec.agent;
    for (const std::string& directory : directories_) key += "\n" + directory;
    return key;
  }

  const Claim& claim_;
  int version_;
  const PlanOptions& options_;
  std::string base_;
  std::vector<std::string> directories_;
};

}  // namespace

AgentLookups::Found AgentLookups::find(const std::string& key, const std::function<Found()>& look) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = known_.find(key); it != known_.end()) return it->second;
  }
  Found found = look();  // throws, and remembers nothing, when the agent is not found
  std::lock_guard<std::mutex> lock(mutex_);
  return known_.emplace(key, std::move(found)).first->second;
}

std::string Job::roster_label() const {
  return std::string(role == Role::kRebuild ? "rebuilds" : "skeptics") + "[" +
         std::to_string(roster_index) + "]";
}

std::vector<Job> plan_jobs(const Claim& claim, int claim_version, const PlanOptions& options) {
  return Planner(claim, claim_version, options).plan();
}

json job_document(const Job& job) {
  return {{"protocol", kProtocolVersion},
          {"job_id", job.inputs_key},
          {"claim_id", job.claim_id},
          {"claim_hash", job.claim_hash},
          {"claim_version", job.claim_version},
          {"role", to_string(job.role)},
          {"roster_index", job.roster_index},
          {"params", job.params},
          {"model_path", job.model_path},
          {"model_sha256", job.model_sha256},
          {"seed", job.seed}};
}

std::string file_sha256(const std::string& path) {
  static FileHashCache cache;
  return cache.sha256_of(path);
}

const std::string& embedded_model_sha256() {
  static const std::string hash = sha256_hex(models::default_model_xml());
  return hash;
}

PlanOptions embedded_model_options() {
  PlanOptions options;
  options.default_model_path = "(the embedded default model)";
  options.default_model_sha256 = embedded_model_sha256();
  return options;
}

}  // namespace proofline::claims
