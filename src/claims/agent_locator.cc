#include "src/claims/agent_locator.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "src/common/error.h"

namespace proofline::claims {
namespace {

namespace fs = std::filesystem;

enum class Found { kNothing, kNotRegular, kNotExecutable, kExecutable };

Found examine(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return Found::kNothing;
  if (!S_ISREG(info.st_mode)) return Found::kNotRegular;
  if (::access(path.c_str(), X_OK) != 0) return Found::kNotExecutable;
  return Found::kExecutable;
}

std::string describe(Found found) {
  switch (found) {
    case Found::kNothing:
      return "no such file";
    case Found::kNotRegular:
      return "something that is not a regular file";
    case Found::kNotExecutable:
      return "a file that is not executable";
    case Found::kExecutable:
      return "an executable";
  }
  return "";
}

}  // namespace

std::vector<std::string> default_agent_directories() {
  std::vector<std::string> directories;
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (!error) directories.push_back(self.parent_path().string());
  if (const char* extra = std::getenv("PROOFLINE_AGENT_PATH")) {
    std::stringstream entries(extra);
    std::string entry;
    while (std::getline(entries, entry, ':')) {
      if (!entry.empty()) directories.push_back(entry);
    }
  }
  return directories;
}

std::string locate_agent(const AgentSpec& spec, const std::string& claim_file,
                         const std::string& json_path,
                         const std::vector<std::string>& directories) {
  const std::string where = claim_file + ": " + json_path + ": ";
  if (!spec.path.empty()) {
    const Found found = examine(spec.path);
    if (found == Found::kExecutable) return spec.path;
    throw InputError(where + "expected an executable file at " + spec.path + " (agent \"" +
                     spec.agent + "\", relative to the claim file), found " + describe(found));
  }
  std::string searched;
  for (const std::string& directory : directories) {
    const std::string candidate = (fs::path(directory) / spec.agent).lexically_normal().string();
    const Found found = examine(candidate);
    if (found == Found::kExecutable) {
      std::error_code error;
      const fs::path absolute = fs::absolute(candidate, error);
      return error ? candidate : absolute.lexically_normal().string();
    }
    if (found != Found::kNothing) {
      throw InputError(where + "expected the built agent \"" + spec.agent +
                       "\" to be executable, found " + describe(found) + " at " + candidate);
    }
    searched += (searched.empty() ? "" : ", ") + directory;
  }
  throw InputError(where + "expected a built agent named \"" + spec.agent +
                   "\" beside the proofline program or in $PROOFLINE_AGENT_PATH (searched: " +
                   (searched.empty() ? std::string("no directories") : searched) + "), found none");
}

}  // namespace proofline::claims
