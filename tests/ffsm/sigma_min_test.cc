// The fast σ_min kernels against Eigen's own decompositions: invert against
// PartialPivLU, largest_eigenvalue against SelfAdjointEigenSolver, σ_min against
// JacobiSVD on matrices built from prescribed singular values (A = U·diag(σ)·Vᵀ with
// random orthogonal U, V), so the expected answer is known independently of both.
#include "src/ffsm/sigma_min.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <array>
#include <limits>
#include <random>

namespace proofline::ffsm {
namespace {

template <int N>
Eigen::Matrix<double, N, N> random_orthogonal(std::mt19937& engine) {
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, N, N> g;
  for (int i = 0; i < N * N; ++i) g.data()[i] = normal(engine);
  return Eigen::HouseholderQR<Eigen::Matrix<double, N, N>>(g).householderQ();
}

// U·diag(sigma)·Vᵀ: a matrix whose singular values are exactly `sigma` (to rounding).
template <int N>
Eigen::Matrix<double, N, N> with_singular_values(const Eigen::Matrix<double, N, 1>& sigma,
                                                 std::mt19937& engine) {
  return random_orthogonal<N>(engine) * sigma.asDiagonal() *
         random_orthogonal<N>(engine).transpose();
}

template <int N>
Eigen::Matrix<double, N, 1> log_uniform_spectrum(double smallest, std::mt19937& engine) {
  std::uniform_real_distribution<double> exponent(std::log10(smallest), 0.0);
  Eigen::Matrix<double, N, 1> sigma;
  for (int i = 0; i < N; ++i) sigma(i) = std::pow(10.0, exponent(engine));
  sigma(0) = 1.0;
  sigma(N - 1) = smallest;
  return sigma;
}

class SigmaMinTest : public ::testing::Test {
 protected:
  std::mt19937 engine_{2026};
};

TEST_F(SigmaMinTest, InverseEqualsEigensPartialPivLu) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  for (int s = 0; s < 200; ++s) {
    Matrix6 a;
    for (int i = 0; i < 36; ++i) a.data()[i] = entry(engine_);
    Matrix6 ours;
    ASSERT_TRUE(invert(a, ours));
    const Matrix6 eigen = Eigen::PartialPivLU<Matrix6>(a).inverse();
    const double scale = eigen.cwiseAbs().maxCoeff();
    EXPECT_LT((ours - eigen).cwiseAbs().maxCoeff(), 1e-12 * scale) << "sample " << s;
    EXPECT_LT((a * ours - Matrix6::Identity()).cwiseAbs().maxCoeff(), 1e-12 * scale);
  }
}

TEST_F(SigmaMinTest, InverseNeedsPivoting) {
  // A zero leading entry: LU without row exchanges would divide by zero.
  Matrix6 a = Matrix6::Identity();
  a.block<2, 2>(0, 0) << 0.0, 1.0, 1.0, 0.0;
  Matrix6 inverse;
  ASSERT_TRUE(invert(a, inverse));
  EXPECT_EQ(inverse, a);  // a permutation is its own inverse here
}

TEST_F(SigmaMinTest, InverseRefusesAnExactlySingularMatrix) {
  Matrix6 a = Matrix6::Random();
  a.col(4) = 2.0 * a.col(1);
  a.row(5).setZero();
  Matrix6 inverse;
  EXPECT_FALSE(invert(a, inverse));
  EXPECT_EQ(sigma_min(a), 0.0);
}

TEST_F(SigmaMinTest, LargestEigenvalueEqualsSelfAdjointEigenSolver) {
  for (int s = 0; s < 200; ++s) {
    const Matrix12 x = with_singular_values<12>(log_uniform_spectrum<12>(1e-6, engine_), engine_);
    const Matrix12 spd = x.transpose() * x;
    const double expected = Eigen::SelfAdjointEigenSolver<Matrix12>(spd).eigenvalues()(11);
    EXPECT_NEAR(largest_eigenvalue(spd), expected, 1e-13 * expected) << "sample " << s;
    const Matrix6 y = with_singular_values<6>(log_uniform_spectrum<6>(1e-6, engine_), engine_);
    const Matrix6 spd6 = y.transpose() * y;
    const double expected6 = Eigen::SelfAdjointEigenSolver<Matrix6>(spd6).eigenvalues()(5);
    EXPECT_NEAR(largest_eigenvalue(spd6), expected6, 1e-13 * expected6) << "sample " << s;
  }
}

TEST_F(SigmaMinTest, LargestEigenvalueOfClusteredAndRepeatedSpectra) {
  // Repeated top eigenvalue, a cluster 1e-12 apart, and an already diagonal matrix
  // (every Householder step skipped).
  Eigen::Matrix<double, 12, 1> repeated = Eigen::Matrix<double, 12, 1>::Constant(0.5);
  repeated.head<3>().setConstant(2.0);
  Eigen::Matrix<double, 12, 1> cluster = Eigen::Matrix<double, 12, 1>::LinSpaced(12, 0.1, 1.0);
  cluster(10) = 1.0 - 1e-12;
  for (const auto& spectrum : {repeated, cluster}) {
    const Matrix12 q = random_orthogonal<12>(engine_);
    const Matrix12 spd = q * spectrum.asDiagonal() * q.transpose();
    // q·Λ·qᵀ itself carries O(Nε) relative rounding.
    EXPECT_NEAR(largest_eigenvalue(spd), spectrum.maxCoeff(), 1e-14 * spectrum.maxCoeff());
    EXPECT_NEAR(largest_eigenvalue(Matrix12(spectrum.asDiagonal())), spectrum.maxCoeff(), 1e-15);
  }
  EXPECT_EQ(largest_eigenvalue(Matrix12(Matrix12::Zero())), 0.0);
  EXPECT_EQ(largest_eigenvalue(Matrix6(Matrix6::Identity())), 1.0);
}

TEST_F(SigmaMinTest, SigmaMinEqualsTheSmallestPrescribedSingularValue) {
  // Condition numbers up to 1e15: the error stays O(ε·σ_max), as for an SVD.
  for (double smallest : {1e-1, 1e-4, 1e-8, 1e-12, 1e-15}) {
    for (int s = 0; s < 50; ++s) {
      const Matrix6 a =
          with_singular_values<6>(log_uniform_spectrum<6>(smallest, engine_), engine_);
      const double svd = Eigen::JacobiSVD<Matrix6>(a).singularValues()(5);
      EXPECT_NEAR(sigma_min(a), svd, 1e-14 + 1e-10 * svd) << "smallest " << smallest;
      EXPECT_NEAR(sigma_min(a), smallest, 1e-14 + 1e-10 * smallest) << "smallest " << smallest;
      const Matrix12 b =
          with_singular_values<12>(log_uniform_spectrum<12>(smallest, engine_), engine_);
      const double svd12 = Eigen::JacobiSVD<Matrix12>(b).singularValues()(11);
      const Matrix12 b_inverse = Eigen::PartialPivLU<Matrix12>(b).inverse();
      EXPECT_NEAR(sigma_min_from_inverse(b_inverse), svd12, 1e-14 + 1e-10 * svd12)
          << "smallest " << smallest;
    }
  }
}

TEST_F(SigmaMinTest, SigmaMinDoesNotOverflowOrUnderflowAtExtremeScales) {
  // σ_min scales with A: at 1e±150 the Gram matrix of an unscaled A⁻¹ would overflow
  // or underflow to zero.
  const Matrix6 a = with_singular_values<6>(log_uniform_spectrum<6>(1e-3, engine_), engine_);
  const double reference = sigma_min(a);
  for (double scale : {1e-150, 1e150}) {
    EXPECT_NEAR(sigma_min(Matrix6(scale * a)) / scale, reference, 1e-12 * reference)
        << "scale " << scale;
  }
}

TEST_F(SigmaMinTest, SigmaMinFromInverseOfAKnownDiagonal) {
  Matrix12 inverse = Matrix12::Zero();
  for (int i = 0; i < 12; ++i) inverse(i, i) = 1.0 / (i + 1.0);  // σ(A) = 1..12
  const Matrix12 q = random_orthogonal<12>(engine_);
  EXPECT_NEAR(sigma_min_from_inverse(Matrix12(q * inverse * q.transpose())), 1.0, 1e-14);
  EXPECT_EQ(sigma_min_from_inverse(Matrix12(inverse)), 1.0);
}

TEST_F(SigmaMinTest, NonFiniteInverseGivesZero) {
  Matrix12 inverse = Matrix12::Identity();
  inverse(3, 7) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sigma_min_from_inverse(inverse), 0.0);
  inverse(3, 7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sigma_min_from_inverse(inverse), 0.0);
}

TEST_F(SigmaMinTest, TwoInversesAtOnceGiveEachPrescribedSmallestSingularValue) {
  // sigma_min_from_inverses against the prescribed spectra of A and B, including a pair
  // where one matrix is far worse conditioned than the other (different iteration
  // counts) and one where an inverse is not finite (σ_min 0, the other unaffected).
  int compared = 0;
  for (double smallest_a : {1e-1, 1e-6, 1e-13}) {
    for (double smallest_b : {3e-1, 1e-9}) {
      const Matrix6 a =
          with_singular_values<6>(log_uniform_spectrum<6>(smallest_a, engine_), engine_);
      const Matrix6 b =
          with_singular_values<6>(log_uniform_spectrum<6>(smallest_b, engine_), engine_);
      const Matrix6 a_inverse = Eigen::PartialPivLU<Matrix6>(a).inverse();
      const Matrix6 b_inverse = Eigen::PartialPivLU<Matrix6>(b).inverse();
      double sa = -1.0, sb = -1.0;
      sigma_min_from_inverses(a_inverse, b_inverse, sa, sb);
      EXPECT_NEAR(sa, smallest_a, 1e-14 + 1e-8 * smallest_a) << smallest_a << " " << smallest_b;
      EXPECT_NEAR(sb, smallest_b, 1e-14 + 1e-8 * smallest_b) << smallest_a << " " << smallest_b;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6);
  Matrix6 bad = Matrix6::Identity();
  bad(2, 4) = std::numeric_limits<double>::quiet_NaN();
  double s_bad = -1.0, s_good = -1.0;
  sigma_min_from_inverses(bad, 0.5 * Matrix6::Identity(), s_bad, s_good);
  EXPECT_EQ(s_bad, 0.0);
  EXPECT_DOUBLE_EQ(s_good, 2.0);
}

TEST_F(SigmaMinTest, TwoInversesInLanesEqualOneAtATimeAndThePrescribedSpectra) {
  // The lane kernels: each lane is the single kernel bit for bit, whatever the other
  // lane holds (condition numbers from 3 to 1e13, a non-finite inverse), and both
  // equal the prescribed smallest singular value (and Jacobi SVD) to O(ε·σ_max).
  const double smallest[] = {3e-1, 1e-4, 1e-9, 1e-13, 2e-2, 1e-6, 1e-11, 5e-1};
  for (int s = 0; s < 8; ++s) {
    std::array<Matrix6, 2> a, inverse;
    for (int l = 0; l < 2; ++l) {
      a[l] = with_singular_values<6>(log_uniform_spectrum<6>(smallest[(s + 3 * l) % 8], engine_),
                                     engine_);
      inverse[l] = Eigen::PartialPivLU<Matrix6>(a[l]).inverse();
    }
    if (s == 5) inverse[1](1, 3) = std::numeric_limits<double>::infinity();
    double lanes[2];
    sigma_min_from_inverses(inverse[0], inverse[1], lanes[0], lanes[1]);
    for (int l = 0; l < 2; ++l) {
      EXPECT_EQ(lanes[l], sigma_min_from_inverse(inverse[l])) << s << " lane " << l;
      if (s == 5 && l == 1) {
        EXPECT_EQ(lanes[l], 0.0);
        continue;
      }
      const double expected = smallest[(s + 3 * l) % 8];
      const double svd = Eigen::JacobiSVD<Matrix6>(a[l]).singularValues()(5);
      EXPECT_NEAR(lanes[l], expected, 1e-14 + 1e-8 * expected) << s << " lane " << l;
      EXPECT_NEAR(lanes[l], svd, 1e-14 + 1e-8 * svd) << s << " lane " << l;
    }
  }
}

// Γ's shape (conditioning.h, free_flyer.h, with R_tb = I): [[I₃, P, V], [0, I₃, 0],
// [0, G, J⊕]] with random blocks and J⊕ of a prescribed spectrum.
Matrix12 random_gamma(double smallest, std::mt19937& engine) {
  std::normal_distribution<double> normal;
  Matrix12 g = Matrix12::Zero();
  g.block<3, 3>(0, 0).setIdentity();
  g.block<3, 3>(3, 3).setIdentity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) g(i, 3 + j) = 0.3 * normal(engine);
    for (int j = 0; j < 6; ++j) g(i, 6 + j) = 0.3 * normal(engine);
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 3; ++j) g(6 + i, 3 + j) = normal(engine);
  }
  g.block<6, 6>(6, 6) = with_singular_values<6>(log_uniform_spectrum<6>(smallest, engine), engine);
  return g;
}

TEST_F(SigmaMinTest, TwoGammaInversesInLanesEqualOneAtATimeAndJacobiSvd) {
  int compared = 0;
  for (double smallest_x : {1e-1, 1e-7, 1e-12}) {
    for (double smallest_y : {5e-1, 1e-10}) {
      const Matrix12 gx = random_gamma(smallest_x, engine_);
      const Matrix12 gy = random_gamma(smallest_y, engine_);
      const Matrix12 x = Eigen::PartialPivLU<Matrix12>(gx).inverse();
      const Matrix12 y = Eigen::PartialPivLU<Matrix12>(gy).inverse();
      double sx = -1.0, sy = -1.0;
      sigma_min_from_gamma_inverses(x, y, sx, sy);
      EXPECT_EQ(sx, sigma_min_from_gamma_inverse(x));
      EXPECT_EQ(sy, sigma_min_from_gamma_inverse(y));
      const double svd_x = Eigen::JacobiSVD<Matrix12>(gx).singularValues()(11);
      const double svd_y = Eigen::JacobiSVD<Matrix12>(gy).singularValues()(11);
      EXPECT_NEAR(sx, svd_x, 1e-14 + 1e-8 * svd_x) << smallest_x << " " << smallest_y;
      EXPECT_NEAR(sy, svd_y, 1e-14 + 1e-8 * svd_y) << smallest_x << " " << smallest_y;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6);
  // A non-finite lane reads 0 and leaves the other alone; a huge X takes the dense path.
  const Matrix12 good = Eigen::PartialPivLU<Matrix12>(random_gamma(1e-3, engine_)).inverse();
  Matrix12 bad = good;
  bad(7, 8) = std::numeric_limits<double>::quiet_NaN();
  double s_bad = -1.0, s_good = -1.0;
  sigma_min_from_gamma_inverses(bad, good, s_bad, s_good);
  EXPECT_EQ(s_bad, 0.0);
  EXPECT_EQ(s_good, sigma_min_from_gamma_inverse(good));
  Matrix12 huge = good;
  huge.block<6, 6>(6, 6) *= 1e200;
  sigma_min_from_gamma_inverses(huge, good, s_bad, s_good);
  EXPECT_EQ(s_bad, sigma_min_from_inverse(huge));
  EXPECT_GT(s_bad, 0.0);
  EXPECT_EQ(s_good, sigma_min_from_gamma_inverse(good));
}

TEST_F(SigmaMinTest, ThreeAtOnceEqualsEachAloneAndJacobiSvd) {
  // sigma_min_of_three: the two 6×6 and the Γ solve in one loop give each single
  // kernel's result exactly, at condition numbers from 10 to 1e12 and with a
  // non-finite 6×6 inverse (0, the others unaffected).
  for (double smallest : {1e-1, 1e-6, 1e-12}) {
    const Matrix6 a = with_singular_values<6>(log_uniform_spectrum<6>(smallest, engine_), engine_);
    const Matrix6 b =
        with_singular_values<6>(log_uniform_spectrum<6>(0.5 * smallest, engine_), engine_);
    const Matrix12 g = random_gamma(smallest, engine_);
    const Matrix6 a_inverse = Eigen::PartialPivLU<Matrix6>(a).inverse();
    Matrix6 b_inverse = Eigen::PartialPivLU<Matrix6>(b).inverse();
    const Matrix12 x = Eigen::PartialPivLU<Matrix12>(g).inverse();
    double sa = -1.0, sb = -1.0, sg = -1.0;
    sigma_min_of_three(a_inverse, b_inverse, x, sa, sb, sg);
    EXPECT_EQ(sa, sigma_min_from_inverse(a_inverse)) << smallest;
    EXPECT_EQ(sb, sigma_min_from_inverse(b_inverse)) << smallest;
    EXPECT_EQ(sg, sigma_min_from_gamma_inverse(x)) << smallest;
    const double svd = Eigen::JacobiSVD<Matrix12>(g).singularValues()(11);
    EXPECT_NEAR(sg, svd, 1e-14 + 1e-8 * svd) << smallest;
    EXPECT_NEAR(sb, 0.5 * smallest, 1e-14 + 1e-8 * smallest) << smallest;
    b_inverse(0, 0) = std::numeric_limits<double>::quiet_NaN();
    sigma_min_of_three(a_inverse, b_inverse, x, sa, sb, sg);
    EXPECT_EQ(sb, 0.0);
    EXPECT_EQ(sa, sigma_min_from_inverse(a_inverse));
    EXPECT_EQ(sg, sigma_min_from_gamma_inverse(x));
  }
}

TEST_F(SigmaMinTest, TriangularInversesMatchEigensQrAndSolve) {
  // R⁻¹ and QᵀG against Eigen: R equals HouseholderQR's R up to the sign of each row,
  // R⁻¹QᵀG equals A⁻¹G (PartialPivLU's solve), σ_min from R⁻¹ equals Jacobi SVD's and
  // the prescribed value; a lane's result does not depend on the other lane.
  std::normal_distribution<double> normal;
  const double smallest[] = {2e-1, 1e-5, 1e-10, 1e-14};
  std::array<Matrix6, 4> a, u;
  std::array<Matrix6x3, 4> g, qt_g;
  for (int l = 0; l < 4; ++l) {
    a[l] = with_singular_values<6>(log_uniform_spectrum<6>(smallest[l], engine_), engine_);
    for (int i = 0; i < 18; ++i) g[l].data()[i] = normal(engine_);
  }
  for (int l = 0; l < 4; l += 2) {
    triangular_inverses({&a[l], &a[l + 1]}, {&g[l], &g[l + 1]}, {&u[l], &u[l + 1]},
                        {&qt_g[l], &qt_g[l + 1]});
  }
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(u[l].triangularView<Eigen::StrictlyLower>().toDenseMatrix(), Matrix6::Zero());
    const Matrix6 eigen_r = Eigen::HouseholderQR<Matrix6>(a[l])
                                .matrixQR()
                                .triangularView<Eigen::Upper>()
                                .toDenseMatrix();
    const Matrix6 r = u[l].inverse();
    const double scale = a[l].norm();
    EXPECT_LT((r.cwiseAbs() - eigen_r.cwiseAbs()).cwiseAbs().maxCoeff(), 1e-13 * scale) << l;
    const Eigen::Matrix<double, 6, 3> solved = Eigen::PartialPivLU<Matrix6>(a[l]).solve(g[l]);
    const Eigen::Matrix<double, 6, 3> ours = u[l] * qt_g[l];
    // Both solves err by O(ε·κ) relative (κ = 1/smallest here): checked where that is small.
    if (l < 3) {
      EXPECT_LT((ours - solved).norm(), 1e-14 / smallest[l] * solved.norm()) << l;
    }
    const double svd = Eigen::JacobiSVD<Matrix6>(a[l]).singularValues()(5);
    EXPECT_NEAR(sigma_min_from_inverse(u[l]), svd, 1e-14 + 1e-8 * svd) << l;
    EXPECT_NEAR(sigma_min_from_inverse(u[l]), smallest[l], 1e-14 + 1e-8 * smallest[l]) << l;
  }
  Matrix6 u_pair[2];
  Matrix6x3 qt_g_pair;
  triangular_inverses({&a[2], &a[1]}, {nullptr, &g[1]}, {&u_pair[0], &u_pair[1]},
                      {nullptr, &qt_g_pair});
  EXPECT_EQ(u_pair[0], u[2]);
  EXPECT_EQ(u_pair[1], u[1]);
  EXPECT_EQ(qt_g_pair, qt_g[1]);
  // An exactly singular A (a zero column) leaves R⁻¹ non-finite: σ_min 0.
  Matrix6 singular = a[0];
  singular.col(3).setZero();
  triangular_inverses({&singular, &a[0]}, {nullptr, nullptr}, {&u_pair[0], &u_pair[1]},
                      {nullptr, nullptr});
  EXPECT_FALSE(u_pair[0].allFinite());
  EXPECT_EQ(sigma_min_from_inverse(u_pair[0]), 0.0);
  EXPECT_EQ(u_pair[1], u[0]);
}

TEST_F(SigmaMinTest, FourAtOnceEqualOneAtATimeWithAndWithoutAvx2) {
  // sigma_min_of_three_quad and triangular_inverses_quad: each lane is the single
  // kernel's result bit for bit, on the AVX2 build and on the SSE2 one (set_four_lanes),
  // whatever the other lanes hold: condition numbers 10 to 1e13, a NaN inverse, inverses
  // scaled by 2^±300 (outside the Gram's unscaled range: the rescaling path) and a huge
  // Γ⁻¹ block (the dense path); and each equals the prescribed σ_min or Jacobi SVD's.
  const double smallest[] = {1e-1, 1e-6, 1e-13, 3e-3};
  std::array<Matrix6, 8> six, six_inverse;
  std::array<Matrix12, 4> gamma, x;
  for (int k = 0; k < 8; ++k) {
    six[k] = with_singular_values<6>(log_uniform_spectrum<6>(smallest[k % 4], engine_), engine_);
    six_inverse[k] = Eigen::PartialPivLU<Matrix6>(six[k]).inverse();
  }
  for (int c = 0; c < 4; ++c) {
    gamma[c] = random_gamma(smallest[(c + 1) % 4], engine_);
    x[c] = Eigen::PartialPivLU<Matrix12>(gamma[c]).inverse();
  }
  six_inverse[5](2, 4) = std::numeric_limits<double>::quiet_NaN();
  six_inverse[6] *= 0x1p300;
  six_inverse[7] *= 0x1p-300;
  x[3].block<6, 6>(6, 6) *= 1e200;
  for (bool wide : {true, false}) {
    set_four_lanes(wide);
    std::array<double, 8> six_sigma;
    std::array<double, 4> gamma_sigma;
    sigma_min_of_three_quad({&six_inverse[0], &six_inverse[1], &six_inverse[2], &six_inverse[3],
                             &six_inverse[4], &six_inverse[5], &six_inverse[6], &six_inverse[7]},
                            {&x[0], &x[1], &x[2], &x[3]}, six_sigma, gamma_sigma);
    for (int k = 0; k < 8; ++k) {
      EXPECT_EQ(six_sigma[k], sigma_min_from_inverse(six_inverse[k])) << wide << " " << k;
    }
    EXPECT_EQ(six_sigma[5], 0.0);
    for (int k : {0, 1, 2, 3, 4}) {
      EXPECT_NEAR(six_sigma[k], smallest[k % 4], 1e-14 + 1e-8 * smallest[k % 4]) << k;
    }
    // A's scaled by 2^∓300: σ_min too, to the same O(ε·σ_max) accuracy.
    EXPECT_NEAR(six_sigma[6] * 0x1p300, smallest[2], 1e-14 + 1e-8 * smallest[2]);
    EXPECT_NEAR(six_sigma[7] * 0x1p-300, smallest[3], 1e-14 + 1e-8 * smallest[3]);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(gamma_sigma[c], sigma_min_from_gamma_inverse(x[c])) << wide << " " << c;
      const double svd = Eigen::JacobiSVD<Matrix12>(gamma[c]).singularValues()(11);
      EXPECT_NEAR(gamma_sigma[c], svd, 1e-14 + 1e-8 * svd) << wide << " " << c;
    }
    EXPECT_EQ(gamma_sigma[3], sigma_min_from_inverse(x[3]));
    EXPECT_GT(gamma_sigma[3], 0.0);
    // The same lanes through sigma_min_of_three, one evaluation at a time.
    for (int c = 0; c < 4; ++c) {
      double a = -1.0, b = -1.0, g = -1.0;
      sigma_min_of_three(six_inverse[2 * c], six_inverse[2 * c + 1], x[c], a, b, g);
      EXPECT_EQ(a, six_sigma[2 * c]) << wide << " " << c;
      EXPECT_EQ(b, six_sigma[2 * c + 1]) << wide << " " << c;
      EXPECT_EQ(g, gamma_sigma[c]) << wide << " " << c;
    }
    std::normal_distribution<double> normal;
    std::array<Matrix6x3, 4> g, qt_g, qt_g_pair;
    for (Matrix6x3& m : g) {
      for (int i = 0; i < 18; ++i) m.data()[i] = normal(engine_);
    }
    std::array<Matrix6, 4> u, u_pair;
    triangular_inverses_quad({&six[0], &six[1], &six[2], &six[3]}, {&g[0], nullptr, &g[2], &g[3]},
                             {&u[0], &u[1], &u[2], &u[3]}, {&qt_g[0], nullptr, &qt_g[2], &qt_g[3]});
    for (int l = 0; l < 4; l += 2) {
      triangular_inverses({&six[l], &six[l + 1]}, {&g[l], l == 0 ? nullptr : &g[l + 1]},
                          {&u_pair[l], &u_pair[l + 1]},
                          {&qt_g_pair[l], l == 0 ? nullptr : &qt_g_pair[l + 1]});
    }
    for (int l = 0; l < 4; ++l) {
      EXPECT_EQ(u[l], u_pair[l]) << wide << " " << l;
      if (l != 1) {
        EXPECT_EQ(qt_g[l], qt_g_pair[l]) << wide << " " << l;
      }
      EXPECT_NEAR(sigma_min_from_inverse(u[l]), smallest[l], 1e-14 + 1e-8 * smallest[l]) << l;
    }
  }
  set_four_lanes(true);
}

// The certified power iteration that σ_min(Γ) tries first: whenever it claims a result
// (certified), the result is λ_max to within its 2⁻⁵⁰ plus rounding (eight times 10ε,
// its bound on ρ's own rounding amplified by the gap), against SelfAdjointEigenSolver;
// it claims every well-separated spectrum; and it refuses an exactly repeated λ_max,
// where no gap exists (then the tridiagonal path answers).
TEST_F(SigmaMinTest, CertifiedPowerEigenvalueIsRightWheneverItClaimsAResult) {
  constexpr double kTolerance = 0x1p-50 + 80.0 * std::numeric_limits<double>::epsilon();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int claimed = 0, refused = 0;
  // {λ₂, the largest of λ₃…λ₁₂} with λ₁ = 1: separated, then harder and harder.
  const std::array<std::pair<double, double>, 9> shapes = {{{1e-3, 1e-4},
                                                            {0.1, 0.01},
                                                            {0.3, 0.05},
                                                            {0.5, 0.05},
                                                            {0.7, 0.7},
                                                            {0.9, 0.9},
                                                            {0.99, 0.5},
                                                            {1.0 - 1e-9, 0.9},
                                                            {1.0, 1.0}}};
  for (size_t shape = 0; shape < shapes.size(); ++shape) {
    const auto [second, rest] = shapes[shape];
    for (int s = 0; s < 150; ++s) {
      Eigen::Matrix<double, 12, 1> spectrum;
      spectrum(0) = 1.0;
      spectrum(1) = second;
      for (int i = 2; i < 12; ++i) spectrum(i) = rest * unit(engine_);
      const double scale = s % 3 == 0 ? 1e-150 : s % 3 == 1 ? 1.0 : 1e150;
      const Matrix12 q = random_orthogonal<12>(engine_);
      Matrix12 spd = q * (scale * spectrum).asDiagonal() * q.transpose();
      spd = (0.5 * (spd + spd.transpose())).eval();
      const double expected = Eigen::SelfAdjointEigenSolver<Matrix12>(spd).eigenvalues()(11);
      bool certified = false;
      const double ours = certified_largest_eigenvalue(spd, certified);
      if (certified) {
        ++claimed;
        EXPECT_NEAR(ours, expected, kTolerance * expected) << "shape " << shape << " sample " << s;
      } else {
        ++refused;
        EXPECT_EQ(ours, 0.0);
      }
      if (shape < 4) {
        EXPECT_TRUE(certified) << "shape " << shape << " sample " << s;
      }
      if (second == 1.0) {
        EXPECT_FALSE(certified) << "sample " << s;
      }
    }
  }
  EXPECT_GE(claimed, 600);
  EXPECT_GT(refused, 150);
  bool certified = true;
  EXPECT_EQ(certified_largest_eigenvalue(Matrix12::Zero(), certified), 0.0);
  EXPECT_FALSE(certified);
}

// X = [[I₃, A, B], [0, I₃, 0], [0, C, K]] built with exact identity blocks (the shape
// conditioning.cc builds), so that 1/σ_max(X) by JacobiSVD of the same X is the
// reference; σ_max(X) from 1 to 1e15 (Γ nearly singular), and X whose two largest
// singular values are equal (the power iteration cannot certify; the tridiagonal
// path answers). Each one-at-a-time result also equals the lane and three-at-once
// kernels' bit for bit.
TEST_F(SigmaMinTest, GammaSigmaMinEqualsJacobiSvdOfTheSameInverseAtAnyCondition) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> exponent(-15.0, 0.0);
  const Matrix6 identity_inverse = Matrix6::Identity();
  for (int s = 0; s < 400; ++s) {
    Matrix12 x = Matrix12::Zero();
    x.block<3, 3>(0, 0).setIdentity();
    x.block<3, 3>(3, 3).setIdentity();
    const bool repeated = s % 8 == 7;
    const double coupling = repeated ? 0.0 : 1.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) x(i, 3 + j) = coupling * normal(engine_);
      for (int j = 0; j < 6; ++j) x(i, 6 + j) = coupling * normal(engine_);
    }
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 3; ++j) x(6 + i, 3 + j) = coupling * normal(engine_);
    }
    Eigen::Matrix<double, 6, 1> sigma =
        log_uniform_spectrum<6>(std::pow(10.0, exponent(engine_)), engine_);
    if (repeated) sigma(1) = sigma(0) = 50.0;
    x.block<6, 6>(6, 6) = with_singular_values<6>(sigma, engine_) / sigma.minCoeff();
    const double expected = 1.0 / Eigen::JacobiSVD<Matrix12>(x).singularValues()(0);
    const double ours = sigma_min_from_gamma_inverse(x);
    EXPECT_NEAR(ours, expected, 1e-14 * expected) << "sample " << s;
    bool certified = true;
    certified_largest_eigenvalue(Matrix12(x * x.transpose()), certified);
    if (repeated) {
      EXPECT_FALSE(certified) << "sample " << s;
    }
    double pair[2], six_a = 0.0, six_b = 0.0, three = 0.0;
    sigma_min_from_gamma_inverses(x, Matrix12::Identity(), pair[0], pair[1]);
    sigma_min_of_three(identity_inverse, identity_inverse, x, six_a, six_b, three);
    EXPECT_EQ(pair[0], ours) << "sample " << s;
    EXPECT_EQ(pair[1], 1.0);
    EXPECT_EQ(three, ours) << "sample " << s;
  }
}

}  // namespace
}  // namespace proofline::ffsm
