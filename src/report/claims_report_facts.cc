#include "src/report/claims_report_facts.h"

#include <sstream>

#include "src/report/claims_report.h"
#include "src/report/explanation.h"
#include "src/report/independence.h"

namespace proofline::report {
namespace {

std::string link(const std::string& id) {
  return "[" + markdown_text(id) + "](#claim-" + markdown_text(id) + ")";
}

std::string entry_text(std::uint64_t seq, const std::string& time) {
  return markdown_text(time) + " (ledger entry " + std::to_string(seq) + ")";
}

}  // namespace

std::string mechanism_suffix(const ClaimStatus& status) {
  if (status.mechanism.empty()) return "";
  std::string text = " · stated mechanism: ";
  for (std::size_t i = 0; i < status.mechanism.size(); ++i) {
    const ClaimStatus::Mechanism& m = status.mechanism[i];
    text += (i ? ", " : "") +
            (m.status ? std::string(claims::to_string(*m.status)) : std::string("NOT REGISTERED")) +
            " (" + link(m.id) + ")";
  }
  return text;
}

std::string design_and_independence_summary(const std::vector<ClaimStatus>& statuses) {
  if (statuses.empty()) return "";
  std::ostringstream out;
  out << "Confirmatory and exploratory claims (the researcher's declaration of prior knowledge, "
         "overruled by the ledger when a verdict predates the rule; see each claim's "
         "\"Prior knowledge\"):\n\n";
  for (const Design design : {Design::kConfirmatory, Design::kExploratory, Design::kUndeclared}) {
    std::string ids;
    int n = 0;
    for (const ClaimStatus& status : statuses) {
      if (status.prior.design != design) continue;
      ids += (n++ ? ", " : "") + link(status.id);
    }
    out << "- " << to_string(design) << " (" << n << "): " << (n ? ids : "none") << "\n";
  }
  out << "\n";
  std::vector<std::string> warnings;
  for (const ClaimStatus& status : statuses) {
    for (const std::string& warning : independence_of(status.jobs).warnings) {
      warnings.push_back(link(status.id) + ": " + markdown_text(warning));
    }
  }
  if (!warnings.empty()) {
    out << "**Rebuilds that are not independent** (they share everything but a label):\n\n";
    for (const std::string& warning : warnings) out << "- " << warning << "\n";
    out << "\n";
  }
  return out.str();
}

std::string prior_knowledge_section(const ClaimStatus& status) {
  const PriorKnowledgeStatus& prior = status.prior;
  std::ostringstream out;
  out << "### Prior knowledge\n\n";
  out << "**" << to_string(prior.design) << "**: " << markdown_text(prior.why) << ".\n\n";
  out << "What the ledger proves: the current rule (version " << prior.rule.version
      << ") was frozen at " << entry_text(prior.rule.seq, prior.rule.time);
  if (prior.first_verdict_seq) {
    out << ", before its first verdict at "
        << entry_text(*prior.first_verdict_seq, prior.first_verdict_time);
  } else {
    out << "; it has no verdict yet";
  }
  if (prior.verdict_before_rule_seq) {
    out << "; a verdict of an earlier rule (ledger entry " << *prior.verdict_before_rule_seq
        << ") was recorded before it, so this rule was written after results were recorded";
  }
  out << ". The ledger cannot show what was known outside it.\n\n";
  if (prior.declared) {
    out << "The researcher's declaration (not proven by the ledger): results "
        << (prior.declared->results_seen ? "**were seen**" : "were not seen")
        << " before registration";
    if (!prior.declared->what.empty()) out << " — " << markdown_text(prior.declared->what);
    out << ".\n\n";
  } else {
    out << "The researcher's declaration: none (the claim has no `prior_knowledge`).\n\n";
  }
  return out.str();
}

std::string independence_section(const ClaimStatus& status) {
  const Independence independence = independence_of(status.jobs);
  if (independence.pairs.empty()) return "";
  std::ostringstream out;
  out << "### Independence of rebuilds\n\n";
  out << "What each pair of rebuilds shares: the executable and model from the verdicts' "
         "provenance, the rest as each agent declares its computing path "
         "(agents/PROTOCOL.md §4).\n\n";
  out << "| aspect |";
  for (const RebuildPair& pair : independence.pairs) {
    out << " " << markdown_text(pair.first) << " × " << markdown_text(pair.second) << " |";
  }
  out << "\n|---|";
  for (std::size_t i = 0; i < independence.pairs.size(); ++i) out << "---|";
  out << "\n";
  // Every pair has the same fixed aspects first; "other.*" rows are gathered by name.
  std::vector<std::string> names;
  for (const RebuildPair& pair : independence.pairs) {
    for (const Aspect& aspect : pair.aspects) {
      bool known = false;
      for (const std::string& name : names) known = known || name == aspect.name;
      if (!known) names.push_back(aspect.name);
    }
  }
  for (const std::string& name : names) {
    out << "| " << markdown_text(name) << " |";
    for (const RebuildPair& pair : independence.pairs) {
      std::string cell = "not declared";
      for (const Aspect& aspect : pair.aspects) {
        if (aspect.name != name) continue;
        cell = aspect.sharing == Sharing::kShared
                   ? "**shared**: " + markdown_text(aspect.detail)
                   : std::string(to_string(aspect.sharing)) + ": " + markdown_text(aspect.detail);
      }
      out << " " << cell << " |";
    }
    out << "\n";
  }
  out << "\n";
  for (const std::string& warning : independence.warnings) {
    out << "**Warning**: " << markdown_text(warning) << ".\n\n";
  }
  return out.str();
}

std::string resolution_note(const nlohmann::json& metrics) {
  if (!metrics.is_object()) return "";
  auto number = [](const nlohmann::json& value) {
    return value.is_number() ? plain_number(value.get<double>()) : std::string("—");
  };
  std::string parts;
  for (const auto& [name, value] : metrics.items()) {
    if (!value.is_object()) continue;
    std::string part;
    if (value.contains("tolerance")) {
      part = markdown_text(name) + " ± " + number(value["tolerance"]);
    } else if (value.contains("resolution") && value["resolution"].is_object()) {
      const nlohmann::json& r = value["resolution"];
      part = markdown_text(name) + ":";
      if (r.contains("x")) part += " x ± " + number(r["x"]);
      if (r.contains("y"))
        part += std::string(r.contains("x") ? "," : "") + " y ± " + number(r["y"]);
    }
    if (!part.empty()) parts += (parts.empty() ? "" : "; ") + part;
  }
  return parts.empty() ? "" : "Stated resolution: " + parts + ".";
}

}  // namespace proofline::report
