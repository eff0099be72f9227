// The exit-status taxonomy (common/input_error.h, README "Exit status"), on real
// processes and real OS failures: a write the kernel refuses is the environment's
// failure (exit 4), a directory that is not there is bad input (exit 2), and neither
// leaves a file behind.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

namespace fs = std::filesystem;

// `ffsm map` writing its CSV under a file-size limit of zero: the kernel refuses the
// first write with EFBIG (SIGXFSZ ignored, as a shell's `trap '' XFSZ` does, so the
// process sees the error instead of dying). stderr goes through a pipe, which the
// limit does not cover; the exit status is echoed after it.
Outcome map_under_file_size_limit(const ScratchDirectory& dir, const std::string& out) {
  const std::string line = "( ( trap '' XFSZ; ulimit -f 0; exec " + bin("ffsm") +
                           " map --axes 3,5 --resolution 3 --q 0.1,0.2,0.3,0.4,0.5,0.6 --out " +
                           out + " ) 2>&1; echo \"exit=$?\" ) | cat";
  return shell(dir, line);
}

TEST(ExitStatus, AWriteTheKernelRefusesIsAnEnvironmentFailureExit4) {
  ScratchDirectory dir;
  const Outcome run = map_under_file_size_limit(dir, "map.csv");
  EXPECT_NE(run.out.find("exit=4"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("map.csv: cannot write: File too large"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("internal error"), std::string::npos) << run.out;
  // Nothing half-written: neither the file nor its temporary.
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().rfind("map.csv", 0), std::string::npos)
        << entry.path();
  }
}

TEST(ExitStatus, AnOutputDirectoryThatIsNotThereIsBadInputExit2) {
  ScratchDirectory dir;
  const Outcome run = shell(
      dir, bin("ffsm") +
               " map --axes 3,5 --resolution 3 --q 0.1,0.2,0.3,0.4,0.5,0.6 --out missing/map.csv");
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("missing/map.csv: cannot create: No such file or directory"),
            std::string::npos)
      << run.err;
}

TEST(ExitStatus, TheSameCommandWithoutTheLimitSucceeds) {
  ScratchDirectory dir;
  const Outcome run =
      shell(dir, bin("ffsm") +
                     " map --axes 3,5 --resolution 3 --q 0.1,0.2,0.3,0.4,0.5,0.6 --out map.csv");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir.file("map.csv")));
}

TEST(ExitStatus, TheManualListsEveryExitStatus) {
  ScratchDirectory dir;
  for (const char* program : {"proofline", "ffsm"}) {
    const Outcome run = shell(dir, bin(program) + " man");
    ASSERT_EQ(run.status, 0) << program << ": " << run.err;
    for (const char* status : {".B 2", ".B 3", ".B 4"}) {
      EXPECT_NE(run.out.find(status), std::string::npos) << program << " man page lacks " << status;
    }
  }
}

}  // namespace
}  // namespace proofline::cli_test
