#include "src/report/prior_knowledge.h"

#include "src/report/synthesis.h"

namespace proofline::report {

using nlohmann::json;

const char* to_string(Design design) {
  switch (design) {
    case Design::kConfirmatory:
      return "confirmatory";
    case Design::kExploratory:
      return "exploratory";
    case Design::kUndeclared:
      return "undeclared";
  }
  return "";
}

json decision_rule_of(const json& document) {
  json rule = {{"rule", document.value("rule", json())},
               {"metrics", document.value("metrics", json())}};
  json refutes = json::array();
  if (document.contains("skeptics") && document["skeptics"].is_array()) {
    for (const json& skeptic : document["skeptics"]) {
      refutes.push_back(skeptic.is_object() ? skeptic.value("refutes_if", json()) : json());
    }
  }
  rule["refutes_if"] = refutes;
  return rule;
}

PriorKnowledgeStatus prior_knowledge_status(const std::optional<claims::PriorKnowledge>& declared,
                                            const RuleFrozen& rule,
                                            const std::vector<const RecordedVerdict*>& verdicts) {
  PriorKnowledgeStatus status;
  status.declared = declared;
  status.rule = rule;
  for (const RecordedVerdict* verdict : verdicts) {
    if (verdict->seq < rule.seq) {
      if (!status.verdict_before_rule_seq || verdict->seq > *status.verdict_before_rule_seq) {
        status.verdict_before_rule_seq = verdict->seq;
      }
    } else if (verdict->record.claim_version >= rule.version &&
               (!status.first_verdict_seq || verdict->seq < *status.first_verdict_seq)) {
      status.first_verdict_seq = verdict->seq;
      status.first_verdict_time = verdict->time;
    }
  }
  if (status.verdict_before_rule_seq) {
    status.design = Design::kExploratory;
    status.why =
        "the ledger shows a verdict (entry " + std::to_string(*status.verdict_before_rule_seq) +
        ") recorded before the current rule was frozen (entry " + std::to_string(rule.seq) + ")";
  } else if (!declared) {
    status.design = Design::kUndeclared;
    status.why = "the claim does not declare prior_knowledge";
  } else if (declared->results_seen) {
    status.design = Design::kExploratory;
    status.why = "the researcher declares results were seen before registration";
  } else {
    status.design = Design::kConfirmatory;
    status.why =
        "the researcher declares no results were seen before registration, and no verdict "
        "predates the rule";
  }
  return status;
}

json prior_knowledge_json(const PriorKnowledgeStatus& status) {
  json declared = nullptr;
  if (status.declared) {
    declared = {{"results_seen", status.declared->results_seen}, {"what", status.declared->what}};
  }
  json first = nullptr, before = nullptr;
  if (status.first_verdict_seq) first = *status.first_verdict_seq;
  if (status.verdict_before_rule_seq) before = *status.verdict_before_rule_seq;
  return {{"design", to_string(status.design)},
          {"why", status.why},
          {"declared", declared},
          {"ledger",
           {{"rule_version", status.rule.version},
            {"rule_frozen_entry", status.rule.seq},
            {"rule_frozen_time", status.rule.time},
            {"first_verdict_entry", first},
            {"first_verdict_time", status.first_verdict_time},
            {"verdict_before_rule_entry", before}}}};
}

}  // namespace proofline::report
