proofline_test(sandbox_test SOURCES readable_roots_test.cc spawn_confined_test.cc
               LIBS proofline_sandbox)
