// The proofline program allocates through jemalloc with transparent huge pages
// (src/cli/proofline/allocator.cc): asked through jemalloc's own environment
// variable to print its statistics at exit, the real program shows the options in
// force. Built only without the sanitizers, which keep their own allocator.
#include <gtest/gtest.h>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

TEST(AllocatorTest, TheProgramRunsOnJemallocWithHugePages) {
  ScratchDirectory dir("allocator");
  const Outcome run = shell(dir, "MALLOC_CONF=stats_print:true " + bin("proofline") + " --version");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("jemalloc statistics"), std::string::npos) << run.err.substr(0, 400);
  EXPECT_NE(run.err.find("opt.thp: \"always\""), std::string::npos) << run.err.substr(0, 400);
  EXPECT_NE(run.err.find("opt.metadata_thp: \"always\""), std::string::npos)
      << run.err.substr(0, 400);
}

}  // namespace
}  // namespace proofline::cli_test
