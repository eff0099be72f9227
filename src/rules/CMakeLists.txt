add_library(proofline_rules
  type_check.cc
  evaluator.cc
  explain.cc
  expression.cc
  functions.cc
  lexer.cc
  parser.cc
  rule.cc
  value.cc
)
target_include_directories(proofline_rules PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_rules PUBLIC proofline_common)
