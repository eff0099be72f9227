proofline_test(sandbox_test SOURCES view_test.cc spawn_confined_test.cc
               LIBS proofline_sandbox)
