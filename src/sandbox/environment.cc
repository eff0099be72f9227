// The allowlisted environment of a confined process.
#include <cstdlib>
#include <cstring>
#include <string>

#include "src/sandbox/sandbox.h"

extern char** environ;

namespace proofline::sandbox {

std::vector<std::string> allowlisted_environment(const std::string& home) {
  std::vector<std::string> out;
  const char* path = std::getenv("PATH");
  out.push_back(std::string("PATH=") + (path && *path ? path : "/usr/local/bin:/usr/bin:/bin"));
  out.push_back("HOME=" + home);
  out.push_back("TMPDIR=" + home);
  for (char** entry = environ; entry && *entry; ++entry) {
    const char* text = *entry;
    if (std::strncmp(text, "LANG=", 5) == 0 || std::strncmp(text, "LANGUAGE=", 9) == 0 ||
        std::strncmp(text, "LC_", 3) == 0)
      out.push_back(text);
  }
  return out;
}

}  // namespace proofline::sandbox
