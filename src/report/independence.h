#pragma once
// Independence of a claim's rebuilds (docs/design.md §5, agents/PROTOCOL.md §4
// "Computing path"): for every pair of rebuilds, what they share. Two rebuilds that
// run the same computation under two names cannot disagree about anything that
// computation gets wrong, so the quorum they make is one measurement, not two.
//
// What is compared: the executable and the model each job ran (their SHA-256 in the
// verdict's provenance, known to Proofline), the job's params, and each dimension of
// the computing path
// the agents declared (engine, sampling, aggregation, mass_law, standoff, sources,
// other.NAME). A pure function of the verdict records.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/report/synthesis.h"

namespace proofline::report {

enum class Sharing {
  kShared,      ///< both have the same value
  kDifferent,   ///< both declare it, with different values
  kUndeclared,  ///< at least one of the two does not declare it
};
/// "shared", "different", "not declared".
const char* to_string(Sharing sharing);

/// One compared dimension of a pair.
struct Aspect {
  std::string name;  ///< "executable", "model", "params", "engine", ..., "sources", "other.ik"
  Sharing sharing = Sharing::kUndeclared;
  /// The value(s): "mujoco" when shared, "mujoco / src/ffsm" when different; for
  /// sources the shared files ("2 of 3 shared: a.cc, b.cc").
  std::string detail;
};

struct RebuildPair {
  std::string first;   ///< "rebuilds[0] (rebuild-linear)"
  std::string second;  ///< "rebuilds[1] (rebuild-cubic)"
  std::vector<Aspect> aspects;
  /// They share everything but a label: on the same model, both declare the same
  /// computing path (the same keys with the same values; their executables may
  /// differ, as two builds of one source do), or neither declares one and they run
  /// the same executable with the same params.
  bool label_only = false;
};

struct Independence {
  std::vector<RebuildPair> pairs;  ///< every pair of rebuilds that has a verdict
  /// One sentence per label-only pair, for the report and `status --json`.
  std::vector<std::string> warnings;
};

/// The pairs of the rebuild jobs in `jobs` (skeptics are ignored) that have a verdict.
Independence independence_of(const std::vector<JobStatus>& jobs);

/// {"warning": bool, "warnings": [...], "pairs": [{"first", "second", "label_only",
///  "aspects": [{"name", "sharing", "detail"}]}]}
nlohmann::json independence_json(const Independence& independence);

}  // namespace proofline::report
