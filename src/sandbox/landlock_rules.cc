#include "src/sandbox/landlock_rules.h"

#include <fcntl.h>
#include <linux/landlock.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;

// The kernel's current UAPI (linux/landlock.h of this system stops at ABI 2; the
// values are fixed by the ABI). A larger struct is accepted by older kernels as long
// as the fields they do not know are zero.
struct RulesetAttr {
  std::uint64_t handled_access_fs;
  std::uint64_t handled_access_net;
  std::uint64_t scoped;
};
constexpr std::uint64_t kFsRefer = 1ull << 13;     // ABI 2
constexpr std::uint64_t kFsTruncate = 1ull << 14;  // ABI 3
constexpr std::uint64_t kFsIoctlDev = 1ull << 15;  // ABI 5
constexpr std::uint64_t kNetBindTcp = 1ull << 0;   // ABI 4
constexpr std::uint64_t kNetConnectTcp = 1ull << 1;
constexpr std::uint64_t kScopeAbstractUnixSocket = 1ull << 0;  // ABI 6
constexpr std::uint64_t kScopeSignal = 1ull << 1;

constexpr std::uint64_t kRead =
    LANDLOCK_ACCESS_FS_EXECUTE | LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR;
// Rights that apply to a file (not a directory); a rule on a file may hold only these.
constexpr std::uint64_t kFileRights = LANDLOCK_ACCESS_FS_EXECUTE | LANDLOCK_ACCESS_FS_WRITE_FILE |
                                      LANDLOCK_ACCESS_FS_READ_FILE | kFsTruncate | kFsIoctlDev;

std::uint64_t handled_fs(int abi) {
  std::uint64_t rights = (1ull << 13) - 1;  // ABI 1: EXECUTE .. MAKE_SYM
  if (abi >= 2) rights |= kFsRefer;
  if (abi >= 3) rights |= kFsTruncate;
  if (abi >= 5) rights |= kFsIoctlDev;
  return rights;
}

// Read-write beneath a work directory: everything but device nodes and device ioctls.
std::uint64_t read_write_rights(int abi) {
  return handled_fs(abi) &
         ~(LANDLOCK_ACCESS_FS_MAKE_CHAR | LANDLOCK_ACCESS_FS_MAKE_BLOCK | kFsIoctlDev);
}

bool is_beneath(const std::string& path, const std::string& ancestor) {
  if (ancestor == "/") return path.size() > 1 && path[0] == '/';
  return path.size() > ancestor.size() && path.compare(0, ancestor.size(), ancestor) == 0 &&
         path[ancestor.size()] == '/';
}

std::string canonical_form(const std::string& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  fs::path canonical = fs::weakly_canonical(absolute, error);
  if (error) canonical = absolute.lexically_normal();
  std::string text = canonical.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text;
}

void grant_walk(const std::string& directory, const std::set<std::string>& protected_set,
                std::vector<std::string>* out) {
  std::error_code error;
  for (fs::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
    const std::string child = it->path().string();
    if (protected_set.count(child) != 0) continue;
    const bool holds_protected =
        std::any_of(protected_set.begin(), protected_set.end(),
                    [&](const std::string& p) { return is_beneath(p, child); });
    if (!holds_protected) {
      out->push_back(child);
      continue;
    }
    // Canonical protected paths contain no symbolic link, so an ancestor of one is a
    // real directory; a symbolic link of the same name cannot be one.
    std::error_code type_error;
    if (it->is_directory(type_error) && !it->is_symlink(type_error))
      grant_walk(child, protected_set, out);
  }
}

// Adds one path_beneath rule; false when the path cannot be opened (it vanished).
bool add_path_rule(int ruleset, const std::string& path, std::uint64_t rights, std::string* error) {
  const int fd = ::open(path.c_str(), O_PATH | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  struct stat info {};
  if (::fstat(fd, &info) != 0 || S_ISLNK(info.st_mode)) {
    ::close(fd);
    return false;  // a link grants nothing: its target is granted (or not) on its own
  }
  if (!S_ISDIR(info.st_mode)) rights &= kFileRights;
  landlock_path_beneath_attr attr{};
  attr.allowed_access = rights;
  attr.parent_fd = fd;
  const long status =
      ::syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &attr, 0);
  const int saved = errno;
  ::close(fd);
  if (status != 0) {
    *error = "landlock_add_rule " + path + ": " + std::strerror(saved);
    return false;
  }
  return true;
}

bool add_fd_rule(int ruleset, int fd, bool directory, std::uint64_t rights, std::string* error) {
  if (!directory) rights &= kFileRights;
  landlock_path_beneath_attr attr{};
  attr.allowed_access = rights;
  attr.parent_fd = fd;
  if (::syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &attr, 0) != 0) {
    *error = std::string("landlock_add_rule: ") + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace

OpenedGrants::OpenedGrants(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    const int fd = ::open(path.c_str(), O_PATH | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;
    struct stat info {};
    if (::fstat(fd, &info) != 0 || S_ISLNK(info.st_mode)) {
      ::close(fd);
      continue;
    }
    grants_.push_back({fd, S_ISDIR(info.st_mode)});
  }
}

OpenedGrants::~OpenedGrants() {
  for (const Grant& grant : grants_) ::close(grant.fd);
}

std::vector<std::string> readable_roots(const std::vector<std::string>& protected_paths) {
  std::set<std::string> protected_set;
  for (const std::string& path : protected_paths) protected_set.insert(canonical_form(path));
  std::vector<std::string> grants;
  if (protected_set.count("/") != 0) return grants;
  if (protected_set.empty()) {
    grants.push_back("/");
    return grants;
  }
  grant_walk("/", protected_set, &grants);
  std::sort(grants.begin(), grants.end());
  return grants;
}

std::vector<std::string> always_protected() { return {"/dev"}; }

namespace internal {

int landlock_abi() {
  const long abi =
      ::syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
  return abi > 0 ? static_cast<int>(abi) : 0;
}

int create_ruleset(const Policy& policy, int abi, std::string* error) {
  RulesetAttr attr{};
  attr.handled_access_fs = handled_fs(abi);
  if (abi >= 4) attr.handled_access_net = kNetBindTcp | kNetConnectTcp;
  if (abi >= 6) attr.scoped = kScopeAbstractUnixSocket | kScopeSignal;
  // Pass only the prefix of the struct this ABI knows.
  const std::size_t size = abi >= 6   ? sizeof(RulesetAttr)
                           : abi >= 4 ? offsetof(RulesetAttr, scoped)
                                      : offsetof(RulesetAttr, handled_access_net);
  const int ruleset = static_cast<int>(::syscall(SYS_landlock_create_ruleset, &attr, size, 0));
  if (ruleset < 0) {
    *error = std::string("landlock_create_ruleset: ") + std::strerror(errno);
    return -1;
  }
  std::string rule_error;
  auto fail = [&]() {
    ::close(ruleset);
    *error = rule_error;
    return -1;
  };
  if (policy.readable_opened != nullptr) {
    for (const OpenedGrants::Grant& grant : policy.readable_opened->grants())
      if (!add_fd_rule(ruleset, grant.fd, grant.directory, kRead, &rule_error)) return fail();
  } else {
    for (const std::string& path : policy.readable) {
      add_path_rule(ruleset, path, kRead & attr.handled_access_fs, &rule_error);
      if (!rule_error.empty()) return fail();
    }
  }
  for (const std::string& path : policy.read_only) {
    add_path_rule(ruleset, path, kRead, &rule_error);
    if (!rule_error.empty()) return fail();
  }
  for (const std::string& path : policy.read_write) {
    add_path_rule(ruleset, path, read_write_rights(abi), &rule_error);
    if (!rule_error.empty()) return fail();
  }
  // The harmless devices; everything else below /dev (raw disks, terminals, shared
  // memory) stays out of reach.
  const std::uint64_t device_write =
      LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_WRITE_FILE | (abi >= 3 ? kFsTruncate : 0);
  for (const char* device : {"/dev/null", "/dev/full"})
    add_path_rule(ruleset, device, device_write, &rule_error);
  for (const char* device : {"/dev/zero", "/dev/random", "/dev/urandom"})
    add_path_rule(ruleset, device, LANDLOCK_ACCESS_FS_READ_FILE, &rule_error);
  if (!rule_error.empty()) return fail();
  return ruleset;
}

}  // namespace internal
}  // namespace proofline::sandbox
