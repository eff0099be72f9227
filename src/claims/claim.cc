#include "src/claims/claim.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "src/claims/report_section.h"
#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/common/json_reader.h"
#include "src/common/sha256.h"

namespace proofline::claims {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The path of a value without "$.", as the rules library names expressions
// ("rule.confirmed", "skeptics[0].refutes_if").
std::string rule_where(const JsonReader& value) {
  const std::string& text = value.path().text();
  return text.size() > 2 ? text.substr(2) : text;
}

std::string json_quoted(const std::string& text) { return json(text).dump(); }

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

// Rule::compile is a pure function of the rule's text and the declared metrics, and
// claims at scale share their rules: each distinct (text, metrics) is compiled once
// per process. The key spells every field with its length, so no two rules share one.
// A rule that does not compile is not remembered (each claim names its own error).
class RuleMemo {
 public:
  static std::shared_ptr<const CompiledRule> compiled(const rules::RuleText& text,
                                                      const rules::MetricDeclarations& metrics) {
    static RuleMemo memo;
    const std::string key = key_of(text, metrics);
    {
      std::lock_guard<std::mutex> lock(memo.mutex_);
      if (auto it = memo.known_.find(key); it != memo.known_.end()) return it->second;
    }
    auto compiled =
        std::make_shared<const CompiledRule>(CompiledRule{rules::Rule::compile(text, metrics), {}});
    std::lock_guard<std::mutex> lock(memo.mutex_);
    if (memo.known_.size() >= kMaxRules) memo.known_.clear();
    return memo.known_.emplace(key, std::move(compiled)).first->second;
  }

 private:
  static constexpr std::size_t kMaxRules = 4096;
  static void add(std::string& key, const std::string& field) {
    key += std::to_string(field.size());
    key += ':';
    key += field;
  }
  static std::string key_of(const rules::RuleText& text, const rules::MetricDeclarations& metrics) {
    std::string key;
    for (const auto& [name, definition] : text.let) {
      add(key, name);
      add(key, definition);
    }
    key += '|';
    add(key, text.confirmed);
    add(key, text.broken);
    for (const auto& [name, kind] : metrics) {
      add(key, name);
      key += kind == rules::MetricKind::kScalar ? 's' : 'v';
    }
    return key;
  }
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const CompiledRule>> known_;
};

class Validator {
 public:
  // `stored_hash`: the document's known canonical hash, for a stored document (the
  // Claim then keeps no copy of it); null for a document read now.
  Validator(std::string origin, std::string base_directory,
            const std::string* stored_hash = nullptr)
      : origin_(std::move(origin)),
        base_directory_(std::move(base_directory)),
        stored_hash_(stored_hash) {}

  Claim validate(const json& document) {
    const JsonReader root(document, origin_);
    root.expect_object();
    root.expect_keys({"id", "title", "statement", "origin", "depends_on", "study", "metrics",
                      "rule", "rebuilds", "skeptics", "quorum", "inputs", "report", "explained_by",
                      "prior_knowledge"});
    Claim claim;
    claim.id = id_at(root.at("id"));
    claim.title = required_text(root, "title");
    claim.statement = required_text(root, "statement");
    if (const auto origin = root.find("origin")) claim.origin = origin->get<std::string>();
    if (const auto depends_on = root.find("depends_on")) {
      claim.depends_on = read_claim_ids(*depends_on, claim.id);
    }
    if (const auto explained_by = root.find("explained_by")) {
      claim.explained_by = read_claim_ids(*explained_by, claim.id);
    }
    if (const auto prior = root.find("prior_knowledge")) {
      claim.prior_knowledge = read_prior_knowledge(*prior);
    }
    if (const auto study = root.find("study")) claim.study = study->expect_object().json();
    if (const auto inputs = root.find("inputs")) claim.inputs = read_inputs(*inputs);
    claim.metrics = read_metrics(root.at("metrics"));
    if (const auto report = root.find("report")) {  // presentation only: never read by the rule
      claim.report = report::read_report_section(*report, claim.metrics);
    }
    claim.rule = read_rule(root.at("rule"), claim.metrics);
    // Compiled first: a misspelt metric is an unknown name, not a rule without one.
    const std::shared_ptr<const CompiledRule> shared = compile_rule(claim.rule, claim.metrics);
    const rules::Rule& rule = shared->rule;
    require_metric(claim.rule, claim.rule.confirmed, root.at("rule").at("confirmed"),
                   claim.metrics);
    require_metric(claim.rule, claim.rule.broken, root.at("rule").at("broken"), claim.metrics);
    std::map<int, rules::Condition> refutes_if;
    claim.rebuilds = read_roster(root.at("rebuilds"), Role::kRebuild, rule, &refutes_if);
    claim.skeptics = read_roster(root.at("skeptics"), Role::kSkeptic, rule, &refutes_if);
    // A refutes_if, like a branch, must rest on a measurement (claims/README.md
    // "What a refutation is").
    for (std::size_t i = 0; i < claim.skeptics.size(); ++i) {
      if (claim.skeptics[i].refutes_if) {
        require_metric(claim.rule, *claim.skeptics[i].refutes_if,
                       root.at("skeptics")[i].at("refutes_if"), claim.metrics);
      }
    }
    // Without a refutes_if the compiled rule is the one every claim with this rule shares.
    claim.compiled = refutes_if.empty()
                         ? shared
                         : std::make_shared<const CompiledRule>(CompiledRule{rule, refutes_if});
    claim.quorum = read_quorum(root.at("quorum"), claim.rebuilds.size());
    claim.source_path = origin_;
    if (stored_hash_) {
      claim.hash = *stored_hash_;
      return claim;
    }
    claim.document = document;
    try {
      claim.hash = sha256_hex(canonical_json(document));
    } catch (const std::invalid_argument& error) {
      throw InputError(origin_ + ": " + error.what());
    }
    return claim;
  }

 private:
  std::string required_text(const JsonReader& object, const std::string& key) const {
    const JsonReader value = object.at(key);
    std::string text = value.get<std::string>();
    if (text.empty()) value.fail("expected a non-empty string, found an empty string");
    return text;
  }

  std::string id_at(const JsonReader& value) const {
    static const std::regex kId("[a-z0-9][a-z0-9-]*");
    std::string id = value.get<std::string>();
    if (id.size() > kMaxClaimIdLength) {
      value.fail("expected a claim id of at most " + std::to_string(kMaxClaimIdLength) +
                 " characters, found one of " + std::to_string(id.size()));
    }
    if (!std::regex_match(id, kId)) {
      value.fail(
          "expected a claim id of lower-case letters, digits and '-' (not starting with "
          "'-'), found " +
          json_quoted(id));
    }
    return id;
  }

  // depends_on, explained_by: other claims' ids, each once.
  std::vector<std::string> read_claim_ids(const JsonReader& value,
                                          const std::string& own_id) const {
    value.expect_array("an array of claim ids");
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < value.size(); ++i) {
      std::string id = id_at(value[i]);
      if (id == own_id) value[i].fail("expected another claim's id, found the claim's own id");
      if (std::find(ids.begin(), ids.end(), id) != ids.end()) {
        value[i].fail("expected each id once, found " + json_quoted(id) + " again");
      }
      ids.push_back(std::move(id));
    }
    return ids;
  }

  PriorKnowledge read_prior_knowledge(const JsonReader& value) const {
    value.expect_object();
    value.expect_keys({"results_seen", "what"});
    PriorKnowledge prior;
    prior.results_seen = value.require<bool>("results_seen");
    if (const auto what = value.find("what")) {
      prior.what = what->get<std::string>();
      if (prior.what.empty()) what->fail("expected a non-empty string, found an empty string");
    } else if (prior.results_seen) {
      value.fail(
          "expected \"what\" saying which results were seen (results_seen is true), found "
          "none");
    }
    return prior;
  }

  static bool is_identifier(const std::string& name) {
    static const std::regex kIdentifier("[A-Za-z_][A-Za-z0-9_]*");
    return std::regex_match(name, kIdentifier);
  }

  static bool is_builtin_function(const std::string& name) {
    for (const rules::FunctionInfo& info : rules::builtin_functions()) {
      if (info.name == name) return true;
    }
    return false;
  }

  void check_name(const std::string& name, const JsonReader& at, const std::string& what) const {
    if (!is_identifier(name)) {
      at.fail("expected " + what +
              " made of letters, digits and '_' (not starting with a "
              "digit), found " +
              json_quoted(name));
    }
    if (is_builtin_function(name)) {
      at.fail("expected " + what + " that is not a built-in function, found " + json_quoted(name));
    }
  }

  rules::MetricDeclarations read_metrics(const JsonReader& value) const {
    value.expect_object();
    if (value.size() == 0) value.fail("expected at least one metric, found an empty object");
    rules::MetricDeclarations metrics;
    for (const auto& item : value.json().items()) {
      const JsonReader at = value.at(item.key());
      check_name(item.key(), at, "a metric name");
      const std::string kind = at.get<std::string>();
      if (kind == "scalar") {
        metrics[item.key()] = rules::MetricKind::kScalar;
      } else if (kind == "series") {
        metrics[item.key()] = rules::MetricKind::kSeries;
      } else {
        at.fail("expected \"scalar\" or \"series\", found " + json_quoted(kind));
      }
    }
    return metrics;
  }

  // Names a let expression mentions that are themselves lets. The scan may see a
  // name that is not a reference (it does not parse), which can only add an edge;
  // the rule compiler then judges the expression itself.
  static std::set<std::string> mentioned_lets(const std::string& text,
                                              const std::map<std::string, std::string>& lets) {
    std::set<std::string> found;
    std::size_t i = 0;
    while (i < text.size()) {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      if (std::isalnum(c) || c == '_') {
        std::size_t end = i;
        while (end < text.size() &&
               (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) {
          ++end;
        }
        // A run starting with a digit is (part of) a number such as 1e5, never a name.
        const std::string word = text.substr(i, end - i);
        if (!std::isdigit(c) && lets.count(word)) found.insert(word);
        i = end;
      } else {
        ++i;
      }
    }
    return found;
  }

  // JSON objects carry no order (the claim hash is over sorted keys), so the lets
  // are put in dependency order, ties broken by name; a cycle is an error.
  std::vector<std::pair<std::string, std::string>> order_lets(
      const std::map<std::string, std::string>& lets, const JsonReader& let) const {
    std::map<std::string, std::set<std::string>> depends;
    for (const auto& [name, text] : lets) depends[name] = mentioned_lets(text, lets);
    std::vector<std::pair<std::string, std::string>> ordered;
    std::set<std::string> done;
    while (ordered.size() < lets.size()) {
      bool progressed = false;
      for (const auto& [name, text] : lets) {
        if (done.count(name)) continue;
        const auto& needs = depends[name];
        if (std::all_of(needs.begin(), needs.end(),
                        [&](const std::string& n) { return done.count(n) > 0; })) {
          ordered.emplace_back(name, text);
          done.insert(name);
          progressed = true;
          break;  // restart so that ties are broken by name
        }
      }
      if (!progressed) {
        for (const auto& [name, text] : lets) {
          if (!done.count(name)) {
            let.at(name).fail(
                "expected a definition that does not depend on itself, found "
                "the cycle " +
                describe_cycle(name, depends, done));
          }
        }
      }
    }
    return ordered;
  }

  static std::string describe_cycle(const std::string& start,
                                    const std::map<std::string, std::set<std::string>>& depends,
                                    const std::set<std::string>& done) {
    // Walk undone dependencies until a name repeats; every undone let is on or leads to a cycle.
    std::vector<std::string> walk{start};
    while (true) {
      const std::string& current = walk.back();
      std::string next;
      for (const std::string& n : depends.at(current)) {
        if (!done.count(n)) {
          next = n;
          break;
        }
      }
      const auto seen = std::find(walk.begin(), walk.end(), next);
      if (seen != walk.end()) {
        std::vector<std::string> cycle(seen, walk.end());
        cycle.push_back(next);
        return join(cycle, " -> ");
      }
      walk.push_back(next);
    }
  }

  rules::RuleText read_rule(const JsonReader& value,
                            const rules::MetricDeclarations& metrics) const {
    value.expect_object();
    value.expect_keys({"let", "confirmed", "broken"});
    rules::RuleText rule;
    if (const auto let = value.find("let")) {
      let->expect_object();
      std::map<std::string, std::string> lets;
      for (const auto& item : let->json().items()) {
        const JsonReader at = let->at(item.key());
        check_name(item.key(), at, "a let name");
        if (metrics.count(item.key())) {
          at.fail("expected a let name that is not a metric, found the metric " +
                  json_quoted(item.key()));
        }
        std::string text = at.get<std::string>();
        if (text.empty()) at.fail("expected an expression, found an empty string");
        lets[item.key()] = std::move(text);
      }
      rule.let = order_lets(lets, *let);
    }
    rule.confirmed = required_text(value, "confirmed");
    rule.broken = required_text(value, "broken");
    return rule;
  }

  // A branch that names no metric, directly or through its lets, decides without
  // measuring anything (`1 > 0`): a rule like that is not a pre-registered test.
  void require_metric(const rules::RuleText& rule, const std::string& text, const JsonReader& at,
                      const rules::MetricDeclarations& metrics) const {
    std::map<std::string, std::string> names;  // lets and metrics, by name
    for (const auto& [name, definition] : rule.let) names[name] = definition;
    for (const auto& [name, kind] : metrics) names[name] = "";
    std::vector<std::string> pending{text};
    std::set<std::string> seen;
    while (!pending.empty()) {
      const std::string expression = pending.back();
      pending.pop_back();
      for (const std::string& name : mentioned_lets(expression, names)) {
        if (metrics.count(name)) return;
        if (seen.insert(name).second) pending.push_back(names[name]);
      }
    }
    at.fail(
        "expected an expression that names at least one metric (directly or through a "
        "let), found " +
        json_quoted(text) + ", which decides without a measurement");
  }

  // "rule.confirmed:7: expected ..." from the rules library -> "FILE: $.rule.confirmed:7: ...".
  [[noreturn]] void fail_rule(const rules::RuleError& error) const {
    throw InputError(origin_ + ": $." + error.where() + ":" + std::to_string(error.column()) +
                     ": " + error.detail());
  }

  std::shared_ptr<const CompiledRule> compile_rule(const rules::RuleText& text,
                                                   const rules::MetricDeclarations& metrics) const {
    try {
      return RuleMemo::compiled(text, metrics);
    } catch (const rules::RuleError& error) {
      fail_rule(error);
    }
  }

  std::string resolve_agent_path(const std::string& agent) const {
    fs::path path(agent);
    if (path.is_relative()) path = fs::path(base_directory_) / path;
    return path.lexically_normal().string();
  }

  std::vector<AgentSpec> read_roster(const JsonReader& value, Role role, const rules::Rule& rule,
                                     std::map<int, rules::Condition>* refutes_if) const {
    value.expect_array("an array of agents");
    if (role == Role::kRebuild && value.size() == 0) {
      value.fail("expected at least one rebuild agent, found an empty array");
    }
    std::vector<AgentSpec> roster;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const JsonReader entry = value[i];
      entry.expect_object();
      if (role == Role::kRebuild) {
        entry.expect_keys({"agent", "params", "inputs"});
      } else {
        entry.expect_keys({"agent", "params", "refutes_if", "inputs"});
      }
      AgentSpec spec;
      spec.agent = required_text(entry, "agent");
      if (spec.agent.find('/') != std::string::npos) {
        spec.path = resolve_agent_path(spec.agent);
      } else {
        static const std::regex kAgentName("[A-Za-z0-9][A-Za-z0-9._-]*");
        if (!std::regex_match(spec.agent, kAgentName)) {
          entry.at("agent").fail(
              "expected a built agent's name (letters, digits, '.', '_', '-') or a path "
              "containing '/' such as \"./my-agent\", found " +
              json_quoted(spec.agent));
        }
      }
      if (const auto inputs = entry.find("inputs")) spec.inputs = read_inputs(*inputs);
      if (const auto params = entry.find("params")) spec.params = params->expect_object().json();
      if (const auto refutes = entry.find("refutes_if")) {
        std::string text = refutes->get<std::string>();
        if (text.empty()) refutes->fail("expected an expression, found an empty string");
        try {
          refutes_if->emplace(static_cast<int>(i),
                              rule.compile_condition(text, rule_where(*refutes)));
        } catch (const rules::RuleError& error) {
          fail_rule(error);
        }
        spec.refutes_if = std::move(text);
      }
      roster.push_back(std::move(spec));
    }
    return roster;
  }

  // Extra input files of a job (claims/README.md): paths or globs, relative to the claim.
  std::vector<std::string> read_inputs(const JsonReader& value) const {
    value.expect_array("an array of file paths or globs");
    std::vector<std::string> inputs;
    for (std::size_t i = 0; i < value.size(); ++i) {
      std::string pattern = value[i].get<std::string>();
      if (pattern.empty()) value[i].fail("expected a file path or glob, found \"\"");
      inputs.push_back(std::move(pattern));
    }
    return inputs;
  }

  int read_quorum(const JsonReader& quorum, std::size_t rebuilds) const {
    const std::string range =
        "an integer from 1 to " + std::to_string(rebuilds) + " (the number of rebuilds)";
    const json& value = quorum.json();
    if (!value.is_number_integer()) quorum.fail_expected(range);
    if (value.is_number_unsigned()) {
      const auto n = value.get<std::uint64_t>();
      if (n >= 1 && n <= rebuilds) return static_cast<int>(n);
    } else {
      const auto n = value.get<std::int64_t>();
      if (n >= 1 && static_cast<std::uint64_t>(n) <= rebuilds) return static_cast<int>(n);
    }
    quorum.fail("expected " + range + ", found " + value.dump());
  }

  std::string origin_;
  std::string base_directory_;
  const std::string* stored_hash_;
};

}  // namespace

const rules::Condition* CompiledRule::refutes_if_of(int skeptic_index) const {
  const auto found = refutes_if.find(skeptic_index);
  return found == refutes_if.end() ? nullptr : &found->second;
}

Claim load_claim_file(const std::string& path) {
  const json document = read_json_file(path);
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = fs::path(path);
  return claim_from_document(document, path, absolute.lexically_normal().parent_path().string());
}

Claim claim_from_document(const json& document, const std::string& origin,
                          const std::string& base_directory) {
  return Validator(origin, base_directory).validate(document);
}

Claim claim_from_stored_document(const json& document, const std::string& hash,
                                 const std::string& origin, const std::string& base_directory) {
  return Validator(origin, base_directory, &hash).validate(document);
}

}  // namespace proofline::claims
