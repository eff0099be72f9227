#pragma once
// The DESIGN §4 toy claim for the executor tests, with the roster left to the test.

#include <nlohmann/json.hpp>
#include <string>

namespace proofline::test_support {

/// The claim document of claims/toy-growth.json under the id `id`, with empty
/// "rebuilds" and "skeptics" for the test to fill.
inline nlohmann::json toy_claim_document(const std::string& id = "toy-growth") {
  return {{"id", id},
          {"title", "Toy growth"},
          {"statement", "y at least doubles over the sweep"},
          {"metrics", {{"y", "series"}}},
          {"rule",
           {{"let", {{"gain", "last(y) / first(y)"}}},
            {"confirmed", "gain >= 2"},
            {"broken", "gain < 2"}}},
          {"rebuilds", nlohmann::json::array()},
          {"skeptics", nlohmann::json::array()},
          {"quorum", 1}};
}

}  // namespace proofline::test_support
