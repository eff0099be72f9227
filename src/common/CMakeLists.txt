add_library(proofline_common
  atomic_file.cc
  canonical_json.cc
  json_file.cc
  sha256.cc
)
target_include_directories(proofline_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(proofline_common PUBLIC nlohmann_json::nlohmann_json OpenSSL::Crypto)
