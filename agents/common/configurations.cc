#include "agents/common/configurations.h"

#include <cmath>
#include <random>

#include "src/common/angles.h"

namespace proofline::agents {

std::vector<JointAngles> check_configurations(const JointAngles& reference, unsigned seed,
                                              int count) {
  std::vector<JointAngles> configurations = {reference};
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < count; ++k) {
    JointAngles q{};
    for (double& value : q) value = angle(generator);
    configurations.push_back(q);
  }
  return configurations;
}

}  // namespace proofline::agents
