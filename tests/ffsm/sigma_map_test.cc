// compute_sigma_map: the grid's cell centres, the split of rows among threads, and a
// sample of cells against Jacobi SVD of the matrices assembled from MuJoCo's own
// Jacobians at those postures.
#include "src/ffsm/sigma_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "src/common/angles.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

TEST(SigmaMap, CellCentresSplitTheOpenIntervalEvenly) {
  EXPECT_DOUBLE_EQ(map_cell_centre(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(map_cell_centre(0, 4), -0.75 * kPi);
  EXPECT_DOUBLE_EQ(map_cell_centre(3, 4), 0.75 * kPi);
}

TEST(SigmaMap, CellsMatchMujocoAndDoNotDependOnTheThreadCount) {
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  const Model& model = reference.model();
  JointVector q(6);
  q << 0.3, -1.2, 0.9, -0.6, 1.1, 0.2;
  SigmaMapRequest request;
  request.axis_i = 2;
  request.axis_j = 4;
  request.resolution = 9;
  request.with_star = true;
  request.threads = 1;
  int rows = 0;
  request.row_done = [&rows] { ++rows; };
  const SigmaMap one = compute_sigma_map(model, q, request);
  EXPECT_EQ(rows, 9);
  request.threads = 3;
  request.row_done = nullptr;
  const SigmaMap three = compute_sigma_map(model, q, request);
  ASSERT_EQ(one.cells.size(), 81u);
  ASSERT_EQ(three.cells.size(), 81u);
  int compared = 0;
  for (int j = 0; j < 9; ++j) {
    for (int i = 0; i < 9; ++i) {
      const SigmaMinima& a = one.cells[j * 9 + i];
      const SigmaMinima& b = three.cells[j * 9 + i];
      EXPECT_EQ(a.J, b.J);
      EXPECT_EQ(a.J_plus, b.J_plus);
      EXPECT_EQ(a.gamma, b.gamma);
      EXPECT_EQ(a.J_star, b.J_star);
      JointVector x = q;
      x[2] = -kPi + 2.0 * kPi * (i + 0.5) / 9;
      x[4] = -kPi + 2.0 * kPi * (j + 0.5) / 9;
      reference.set_state(Pose::identity(), x);
      const testing::MujocoMatrices m = testing::mujoco_matrices(reference, Pose::identity());
      const double gamma = testing::smallest_singular_value(m.gamma);
      const double j_star =
          testing::smallest_singular_value(reference.generalized_jacobian_mujoco());
      EXPECT_NEAR(a.J, testing::smallest_singular_value(m.J), 1e-12) << i << "," << j;
      EXPECT_NEAR(a.J_plus, testing::smallest_singular_value(m.J_plus), 1e-12) << i << "," << j;
      EXPECT_NEAR(a.gamma, gamma, 1e-12) << i << "," << j;
      EXPECT_NEAR(a.J_star, j_star, 1e-10) << i << "," << j;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 81);
}

TEST(SigmaMap, FastCellsEqualSingleEvaluationsAndMujoco) {
  // Without J* the map evaluates four cells at a time (then two, then one) with the
  // hinge factors of a row computed once: every cell must still be evaluate_sigma_min
  // at its posture bit for bit, with the AVX2 kernels and without, for rows of 11
  // cells (4 + 4 + 2 + 1) and for several mapped joint pairs, including postures through
  // the neutral pose (J⊕ singular at its centre); and agree with Jacobi SVD of MuJoCo's
  // matrices.
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  const Model& model = reference.model();
  JointVector posture(6);
  posture << 0.3, -1.2, 0.9, -0.6, 1.1, 0.2;
  Data data;
  int compared = 0;
  for (const JointVector& q : {posture, joint_vector(6, 0.0)}) {
    for (const auto& [axis_i, axis_j] : {std::pair{2, 4}, std::pair{0, 5}, std::pair{5, 1}}) {
      SigmaMapRequest request;
      request.axis_i = axis_i;
      request.axis_j = axis_j;
      request.resolution = 11;
      request.threads = 2;
      set_four_lanes(false);
      const SigmaMap portable = compute_sigma_map(model, q, request);
      set_four_lanes(true);
      const SigmaMap map = compute_sigma_map(model, q, request);
      ASSERT_EQ(map.cells.size(), 121u);
      for (int j = 0; j < 11; ++j) {
        for (int i = 0; i < 11; ++i) {
          JointVector x = q;
          x[axis_i] = map_cell_centre(i, 11);
          x[axis_j] = map_cell_centre(j, 11);
          const SigmaMinima single = evaluate_sigma_min(model, data, Pose::identity(), x);
          for (const SigmaMap* m : {&map, &portable}) {
            const SigmaMinima& cell = m->cells[j * 11 + i];
            EXPECT_EQ(cell.J, single.J) << axis_i << axis_j << " " << i << "," << j;
            EXPECT_EQ(cell.J_plus, single.J_plus) << axis_i << axis_j << " " << i << "," << j;
            EXPECT_EQ(cell.gamma, single.gamma) << axis_i << axis_j << " " << i << "," << j;
          }
          reference.set_state(Pose::identity(), x);
          const testing::MujocoMatrices theirs =
              testing::mujoco_matrices(reference, Pose::identity());
          const SigmaMinima& cell = map.cells[j * 11 + i];
          EXPECT_NEAR(cell.J, testing::smallest_singular_value(theirs.J), 1e-12);
          EXPECT_NEAR(cell.J_plus, testing::smallest_singular_value(theirs.J_plus), 1e-12);
          EXPECT_NEAR(cell.gamma, testing::smallest_singular_value(theirs.gamma), 1e-12);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 3 * 121);
}

}  // namespace
}  // namespace proofline::ffsm
