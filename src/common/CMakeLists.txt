add_library(proofline_common
  atomic_file.cc
  canonical_json.cc
  error.cc
  host_name.cc
  last_line.cc
  nearest_word.cc
  parallel_for.cc
  json_file.cc
  json_members.cc
  json_reader.cc
  terminal_text.cc
  sha256.cc
  utc_time.cc
)
target_include_directories(proofline_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_common PUBLIC nlohmann_json::nlohmann_json OpenSSL::Crypto
                                              Threads::Threads)
