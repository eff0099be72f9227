proofline_test(common_test SOURCES canonical_json_test.cc json_file_test.cc json_members_test.cc
               pipeline_test.cc sha256_test.cc
               atomic_file_test.cc utc_time_test.cc last_line_test.cc
               json_reader_test.cc terminal_text_test.cc LIBS proofline_common)
