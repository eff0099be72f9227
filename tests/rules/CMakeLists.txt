proofline_test(rules_test
  SOURCES parser_test.cc type_check_test.cc evaluator_test.cc functions_test.cc rule_test.cc
          shipped_claims_test.cc comparisons_test.cc
  LIBS proofline_rules nlohmann_json::nlohmann_json)
