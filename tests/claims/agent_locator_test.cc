// Resolving agents: paths relative to the claim file, built agents by name.
#include "src/claims/agent_locator.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "src/common/error.h"
#include "tests/claims/temp_directory.h"

namespace proofline::claims {
namespace {

std::string error_of(const AgentSpec& spec, const std::vector<std::string>& directories) {
  try {
    locate_agent(spec, "claims/c.json", "$.rebuilds[0].agent", directories);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(AgentLocator, ExecutablePathIsReturnedAsIs) {
  testing::TempDirectory directory;
  const std::string path = directory.write("agent.sh", "#!/bin/sh\n", true);
  AgentSpec spec{"./agent.sh", path, {}, std::nullopt, {}};
  EXPECT_EQ(locate_agent(spec, "c.json", "$.rebuilds[0].agent", {}), path);
}

TEST(AgentLocator, MissingPathNamesClaimFileAndJsonPath) {
  AgentSpec spec{"./gone.sh", "/nonexistent/gone.sh", {}, std::nullopt, {}};
  EXPECT_EQ(error_of(spec, {}),
            "claims/c.json: $.rebuilds[0].agent: expected an executable file at "
            "/nonexistent/gone.sh (agent \"./gone.sh\", relative to the claim file), found no "
            "such file");
}

TEST(AgentLocator, NonExecutablePathIsRefused) {
  testing::TempDirectory directory;
  const std::string path = directory.write("agent.sh", "#!/bin/sh\n", false);
  std::filesystem::permissions(path, std::filesystem::perms::owner_read,
                               std::filesystem::perm_options::replace);
  AgentSpec spec{"./agent.sh", path, {}, std::nullopt, {}};
  if (::access(path.c_str(), X_OK) == 0) GTEST_SKIP() << "running as root: every file executes";
  EXPECT_NE(error_of(spec, {}).find("found a file that is not executable"), std::string::npos);
}

TEST(AgentLocator, DirectoryIsNotAnAgent) {
  testing::TempDirectory directory;
  AgentSpec spec{"./d", directory.path(), {}, std::nullopt, {}};
  EXPECT_NE(error_of(spec, {}).find("found something that is not a regular file"),
            std::string::npos);
}

TEST(AgentLocator, BuiltAgentIsFoundInTheFirstDirectoryHoldingIt) {
  testing::TempDirectory first, second;
  const std::string in_second = second.write("rebuild-x", "#!/bin/sh\n", true);
  AgentSpec spec{"rebuild-x", "", {}, std::nullopt, {}};
  EXPECT_EQ(locate_agent(spec, "c.json", "$.rebuilds[0].agent", {first.path(), second.path()}),
            in_second);
  const std::string in_first = first.write("rebuild-x", "#!/bin/sh\n", true);
  EXPECT_EQ(locate_agent(spec, "c.json", "$.rebuilds[0].agent", {first.path(), second.path()}),
            in_first);
}

TEST(AgentLocator, UnknownBuiltAgentListsTheDirectoriesSearched) {
  AgentSpec spec{"rebuild-typo", "", {}, std::nullopt, {}};
  EXPECT_EQ(error_of(spec, {"/a", "/b"}),
            "claims/c.json: $.rebuilds[0].agent: expected a built agent named \"rebuild-typo\" "
            "beside the proofline program or in $PROOFLINE_AGENT_PATH (searched: /a, /b), found "
            "none");
}

TEST(AgentLocator, DefaultDirectoriesAreTheProgramsThenTheEnvironmentPath) {
  ::setenv("PROOFLINE_AGENT_PATH", "/opt/one::/opt/two", 1);
  const std::vector<std::string> directories = default_agent_directories();
  ::unsetenv("PROOFLINE_AGENT_PATH");
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
  EXPECT_EQ(directories, (std::vector<std::string>{self, "/opt/one", "/opt/two"}));
}

}  // namespace
}  // namespace proofline::claims
