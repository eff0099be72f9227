add_library(proofline_sandbox STATIC
  environment.cc
  landlock_rules.cc
  spawn.cc
  support.cc
)
target_include_directories(proofline_sandbox PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_sandbox PUBLIC nlohmann_json::nlohmann_json)
