#pragma once
// The docs/design.md §4 toy claim for the executor tests, with the roster left to the test.

#include <nlohmann/json.hpp>
#include <string>

#include "src/common/json_file.h"
#include "tests/support/build_paths.h"

namespace proofline::test_support {

/// The shipped claims/toy-growth.json under the id `id`, with empty "rebuilds" and
/// "skeptics" for the test to fill.
inline nlohmann::json toy_claim_document(const std::string& id = "toy-growth") {
  nlohmann::json document =
      read_json_file(std::string(proofline::test_paths::source_dir()) + "/claims/toy-growth.json");
  document["id"] = id;
  document["rebuilds"] = nlohmann::json::array();
  document["skeptics"] = nlohmann::json::array();
  return document;
}

}  // namespace proofline::test_support
