#include <cmath>

#include "agents/ffsm_study/study.h"
#include "src/common/error.h"

namespace proofline::agents::study {

ElbowGrid elbow_grid(const Job& job) {
  ElbowGrid grid;
  grid.posture = job.joint_angles_param("posture");
  const double low = job.number_param("theta3_deg_min");
  const double high = job.number_param("theta3_deg_max");
  const double step = job.number_param("theta3_deg_step");
  if (!(step > 0.0) || !(high >= low) || (high - low) / step > 100000.0) {
    job.fail_param("theta3_deg_step",
                   "expected a positive step with "
                   "theta3_deg_min <= theta3_deg_max and at most 100000 samples");
  }
  for (int i = 0; low + i * step <= high + 1e-9; ++i) grid.theta3_deg.push_back(low + i * step);
  grid.floor = job.number_param("floor");
  if (!(grid.floor > 0.0)) {
    job.fail_param("floor", "expected a positive number, found " + std::to_string(grid.floor));
  }
  return grid;
}

std::string study_mass_law(const Job& job) {
  const std::string law = job.string_param("mass_law", "linear");
  check_mass_law_name(law, job.origin(), job.param_path("mass_law"));
  return law;
}

}  // namespace proofline::agents::study
