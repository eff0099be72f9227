#pragma once
// Internal to src/sandbox: what a confined child's Landlock ruleset holds, prepared
// by the caller so that the reaper (raw system calls only) just creates it.

#include <cstddef>
#include <cstdint>

namespace proofline::sandbox::internal {

/// The kernel's landlock_ruleset_attr up to ABI 6 (a larger struct is accepted by
/// older kernels as long as the fields they do not know are zero; `size` is the
/// prefix this ABI knows).
struct RulesetAttr {
  std::uint64_t handled_access_fs;
  std::uint64_t handled_access_net;
  std::uint64_t scoped;
};

struct LandlockPlan {
  RulesetAttr attr{};
  std::size_t size = 0;
  /// Rights beneath the view's root, beneath work/, and on /dev/null and /dev/full.
  std::uint64_t read = 0;
  std::uint64_t read_write = 0;
  std::uint64_t device_write = 0;
};

/// Every file-system right ABI `abi` (>= 3) knows is handled; TCP bind and connect
/// (ABI >= 4) are handled and granted nowhere; abstract unix sockets and signals are
/// scoped (ABI >= 6).
LandlockPlan landlock_plan(int abi);

/// The Landlock ABI version (0 when absent).
int landlock_abi();

}  // namespace proofline::sandbox::internal
