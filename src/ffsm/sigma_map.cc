#include "src/ffsm/sigma_map.h"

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
    for (int j = static_cast<int>(t); j < n; j += static_cast<int>(threads)) {
      x[request.axis_j] = y[request.axis_j] = map_cell_centre(j, n);
      SigmaMinima* row = map.cells.data() + static_cast<size_t>(j) * n;
      int i = 0;
      if (!request.with_star) {  // two neighbouring cells at a time (SIMD lanes)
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
