#include "src/ffsm/sigma_map.h"

#include <array>
#include <thread>

#include "src/common/angles.h"

namespace proofline::ffsm {

double map_cell_centre(int k, int n) { return -kPi + 2.0 * kPi * (k + 0.5) / n; }

SigmaMap compute_sigma_map(const Model& model, const JointVector& q,
                           const SigmaMapRequest& request) {
  const int n = request.resolution;
  const unsigned threads = request.threads > 0 ? request.threads : 1;
  SigmaMap map;
  map.resolution = n;
  map.axis_i = request.axis_i;
  map.axis_j = request.axis_j;
  map.cells.resize(static_cast<size_t>(n) * n);
  auto rows = [&](unsigned t) {
    Data data;  // one workspace per thread, reused for every cell
    JointVector x = q, y = q;
    std::array<JointVector, 4> four = {q, q, q, q};
    std::array<SigmaMinima, 4> four_out;
    // The hinge factors (kinematics.h) of the four cells: every joint's but axis_i's is
    // the row's; axis_i's comes from a table of its n angles, computed once.
    std::array<HingeFactors, 4> factors;
    const std::array<const HingeFactors*, 4> factor_pointers = {&factors[0], &factors[1],
                                                                &factors[2], &factors[3]};
    HingeFactors columns;  // scratch for one entry of the table
    std::vector<Matrix3> column_rotation(request.with_star ? 0 : n);
    std::vector<Vector3> column_axis(request.with_star ? 0 : n);
    for (int i = 0; i < static_cast<int>(column_rotation.size()); ++i) {
      set_hinge_factor(model, request.axis_i, map_cell_centre(i, n), columns);
      column_rotation[i] = columns.rotation[request.axis_i];
      column_axis[i] = columns.axis[request.axis_i];
    }
    for (HingeFactors& f : factors) {
      for (int k = 0; k < model.joints(); ++k) set_hinge_factor(model, k, q[k], f);
    }
    for (int j = static_cast<int>(t); j < n; j += static_cast<int>(threads)) {
      x[request.axis_j] = y[request.axis_j] = map_cell_centre(j, n);
      for (JointVector& c : four) c[request.axis_j] = x[request.axis_j];
      for (HingeFactors& f : factors) set_hinge_factor(model, request.axis_j, x[request.axis_j], f);
      SigmaMinima* row = map.cells.data() + static_cast<size_t>(j) * n;
      int i = 0;
      if (!request.with_star) {  // four, then two neighbouring cells at a time (SIMD lanes)
        for (; i + 3 < n; i += 4) {
          for (int c = 0; c < 4; ++c) {
            four[c][request.axis_i] = map_cell_centre(i + c, n);
            factors[c].rotation[request.axis_i] = column_rotation[i + c];
            factors[c].axis[request.axis_i] = column_axis[i + c];
          }
          evaluate_sigma_min_quad(model, data, Pose::identity(),
                                  {&four[0], &four[1], &four[2], &four[3]}, four_out,
                                  &factor_pointers);
          for (int c = 0; c < 4; ++c) row[i + c] = four_out[c];
        }
        for (; i + 1 < n; i += 2) {
          x[request.axis_i] = map_cell_centre(i, n);
          y[request.axis_i] = map_cell_centre(i + 1, n);
          evaluate_sigma_min_pair(model, data, Pose::identity(), x, y, row[i], row[i + 1]);
        }
      }
      for (; i < n; ++i) {
        x[request.axis_i] = map_cell_centre(i, n);
        row[i] = request.with_star ? evaluate_sigma_min_with_star(model, data, Pose::identity(), x)
                                   : evaluate_sigma_min(model, data, Pose::identity(), x);
      }
      if (request.row_done) request.row_done();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(rows, t);
  rows(0);
  for (std::thread& thread : pool) thread.join();
  return map;
}

}  // namespace proofline::ffsm
