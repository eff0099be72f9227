#include "src/sandbox/landlock_rules.h"

#include <linux/landlock.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace proofline::sandbox::internal {
namespace {

// The kernel's current UAPI (linux/landlock.h of this system stops at ABI 2; the
// values are fixed by the ABI).
constexpr std::uint64_t kFsRefer = 1ull << 13;     // ABI 2
constexpr std::uint64_t kFsTruncate = 1ull << 14;  // ABI 3
constexpr std::uint64_t kFsIoctlDev = 1ull << 15;  // ABI 5
constexpr std::uint64_t kNetBindTcp = 1ull << 0;   // ABI 4
constexpr std::uint64_t kNetConnectTcp = 1ull << 1;
constexpr std::uint64_t kScopeAbstractUnixSocket = 1ull << 0;  // ABI 6
constexpr std::uint64_t kScopeSignal = 1ull << 1;

std::uint64_t handled_fs(int abi) {
  std::uint64_t rights = (1ull << 13) - 1;  // ABI 1: EXECUTE .. MAKE_SYM
  if (abi >= 2) rights |= kFsRefer;
  if (abi >= 3) rights |= kFsTruncate;
  if (abi >= 5) rights |= kFsIoctlDev;
  return rights;
}

}  // namespace

LandlockPlan landlock_plan(int abi) {
  LandlockPlan plan;
  plan.attr.handled_access_fs = handled_fs(abi);
  if (abi >= 4) plan.attr.handled_access_net = kNetBindTcp | kNetConnectTcp;
  if (abi >= 6) plan.attr.scoped = kScopeAbstractUnixSocket | kScopeSignal;
  plan.size = abi >= 6   ? sizeof(RulesetAttr)
              : abi >= 4 ? offsetof(RulesetAttr, scoped)
                         : offsetof(RulesetAttr, handled_access_net);
  plan.read =
      LANDLOCK_ACCESS_FS_EXECUTE | LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR;
  // Beneath work/: everything but device nodes and device ioctls.
  plan.read_write = plan.attr.handled_access_fs &
                    ~(LANDLOCK_ACCESS_FS_MAKE_CHAR | LANDLOCK_ACCESS_FS_MAKE_BLOCK | kFsIoctlDev);
  plan.device_write =
      LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_WRITE_FILE | (abi >= 3 ? kFsTruncate : 0);
  return plan;
}

int landlock_abi() {
  const long abi =
      ::syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
  return abi > 0 ? static_cast<int>(abi) : 0;
}

}  // namespace proofline::sandbox::internal
