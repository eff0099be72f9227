proofline_test(rules_test
  SOURCES parser_test.cc check_test.cc evaluator_test.cc functions_test.cc rule_test.cc
  LIBS proofline_rules)
