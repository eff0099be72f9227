#include "src/ffsm/sigma_min.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace proofline::ffsm {
namespace {

// Householder reduction of the symmetric N×N matrix `s` (full storage, column-major
// like Eigen's: element (i, j) at s[i + N·j]; destroyed) to
// tridiagonal form: diagonal `d` (N) and subdiagonal `e` (N − 1). Step K reflects
// column K below the diagonal onto its first entry, H = I − τvvᵀ, and applies H from
// both sides to the trailing block S: S ← S − vwᵀ − wvᵀ with p = τSv, w = p − ½τ(vᵀp)v.
// Each step is its own instantiation, so every loop has a compile-time trip count
// and unrolls; the kernels are inlined into each σ_min entry point (GCC would
// otherwise keep one out-of-line copy once two callers share them, which measured
// slower).
template <int N, int K>
[[gnu::always_inline]] inline void householder_step(double* s, double (&e)[N - 1]) {
  if constexpr (K + 2 < N) {
    constexpr int m = N - K - 1;  // length of the column below the diagonal
    const double* x = s + K * N + K + 1;
    double tail = 0.0;
    for (int i = 1; i < m; ++i) tail += x[i] * x[i];
    if (tail == 0.0) {  // already tridiagonal in this column
      e[K] = x[0];
    } else {
      const double norm = std::sqrt(x[0] * x[0] + tail);
      const double alpha = x[0] > 0.0 ? -norm : norm;  // no cancellation in v₀ = x₀ − α
      double v[m];
      v[0] = x[0] - alpha;
      for (int i = 1; i < m; ++i) v[i] = x[i];
      const double tau = 1.0 / (norm * norm - x[0] * alpha);  // 2 / vᵀv
      e[K] = alpha;

      double* block = s + (K + 1) * N + K + 1;  // S(0, 0); column j starts at block + j·N
      double p[m] = {};
      for (int j = 0; j < m; ++j) {
        const double* column = block + j * N;
        const double vj = tau * v[j];
        for (int i = 0; i < m; ++i) p[i] += column[i] * vj;
      }
      double vp = 0.0;
      for (int i = 0; i < m; ++i) vp += v[i] * p[i];
      const double half = 0.5 * tau * vp;
      double w[m];
      for (int i = 0; i < m; ++i) w[i] = p[i] - half * v[i];
      for (int j = 0; j < m; ++j) {
        double* column = block + j * N;
        const double vj = v[j], wj = w[j];
        for (int i = 0; i < m; ++i) column[i] -= v[i] * wj + w[i] * vj;
      }
    }
    householder_step<N, K + 1>(s, e);
  }
}

template <int N>
[[gnu::always_inline]] inline void tridiagonalize(double* s, double (&d)[N], double (&e)[N - 1]) {
  householder_step<N, 0>(s, e);
  for (int i = 0; i < N; ++i) d[i] = s[i * N + i];
  e[N - 2] = s[(N - 2) * N + N - 1];
}

// The largest root of p(x) = det(T − xI) for the symmetric tridiagonal T = (d, e) with
// non-negative eigenvalues, by Laguerre's method from above: for x over every
// eigenvalue its iterates decrease monotonically to the largest one and converge
// cubically (3-4 steps here). Start: the smaller of Gershgorin's bound and the trace,
// both upper bounds for a positive semi-definite T; the trace is tight when one
// eigenvalue dominates, the usual case for the Gram matrix of a near-singular A⁻¹.
// p, p' and p'' come from the three-term recurrence of T's leading minors, which
// needs no division (the pivot form needs one per row, a long dependency chain). T
// is first divided by its largest |entry|, which bounds every minor by 5ᴺ: no
// overflow, and no underflow either, since λ_max ≥ 1/N after scaling. A Laguerre
// object holds one such solve, so that two can advance in the same loop
// (sigma_min_from_inverses): each alone is a latency-bound chain.
template <int N>
class Laguerre {
 public:
  /// Scales T and picks the start; a zero or non-finite T is done at once with λ = 0.
  [[gnu::always_inline]] Laguerre(const double (&d)[N], const double (&e)[N - 1]) {
    for (int k = 0; k < N; ++k) scale_ = std::max(scale_, std::abs(d[k]));
    for (int k = 0; k + 1 < N; ++k) scale_ = std::max(scale_, std::abs(e[k]));
    if (!(scale_ > 0.0) || !std::isfinite(scale_)) return;
    const double inv_scale = 1.0 / scale_;
    for (int k = 0; k < N; ++k) a_[k] = d[k] * inv_scale;
    for (int k = 0; k + 1 < N; ++k) beta_[k] = (e[k] * inv_scale) * (e[k] * inv_scale);
    double gershgorin = 0.0, trace = 0.0;
    for (int k = 0; k < N; ++k) {
      const double radius =
          (k > 0 ? std::sqrt(beta_[k - 1]) : 0.0) + (k < N - 1 ? std::sqrt(beta_[k]) : 0.0);
      gershgorin = std::max(gershgorin, a_[k] + radius);
      trace += a_[k];
    }
    // The trace is exact up to O(Nε) rounding, which could put it a hair below λ_max.
    const double x =
        std::min(gershgorin, trace * (1.0 + 64.0 * N * std::numeric_limits<double>::epsilon()));
    if (x > 0.0) x_ = x, done_ = false;
  }

  bool done() const { return done_; }
  double value() const { return x_ * scale_; }

  /// One Laguerre step. \pre !done().
  [[gnu::always_inline]] void step() {
    double p0 = 1.0, p0d = 0.0, p0dd = 0.0;       // p_{k-1} and its derivatives
    double p = a_[0] - x_, pd = -1.0, pdd = 0.0;  // p_k
    for (int k = 1; k < N; ++k) {
      const double c = a_[k] - x_;
      const double next = c * p - beta_[k - 1] * p0;
      const double next_d = c * pd - p - beta_[k - 1] * p0d;
      const double next_dd = c * pdd - 2.0 * pd - beta_[k - 1] * p0dd;
      p0 = p, p0d = pd, p0dd = pdd;
      p = next, pd = next_d, pdd = next_dd;
    }
    // g = p'/p = Σ 1/(x − λ_i) and H = g² − p''/p = Σ 1/(x − λ_i)². Above the spectrum
    // g > 0; once rounding puts x a hair below λ_max, g < 0 and the step changes sign:
    // taking the denominator's sign from g keeps Laguerre on the nearest (largest) root.
    const double inv_p = 1.0 / p;
    const double g = pd * inv_p;
    const double h = g * g - pdd * inv_p;
    const double root = std::sqrt(std::max(0.0, (N - 1) * (N * h - g * g)));
    const double step = N / (g + std::copysign(root, g));
    if (!std::isfinite(step) || ++iterations_ == 50) {  // p = 0: x is an eigenvalue
      done_ = true;
      if (!std::isfinite(step)) return;
    }
    x_ -= step;
    // Near a simple root the error cubes each step, so the next step would be about
    // |step|·(step/previous)²: below 1e-16·x the root is found to working precision and
    // that step is not taken. (Where convergence is only linear, at a repeated root
    // with ratio c, the error left is 1/(c(1 − c)) ≥ 4 times the estimate.
    // tests/ffsm/sigma_min_test.cc checks repeated and clustered spectra.)
    const double ratio = step / previous_;
    if (std::abs(step) <= 1e-14 * x_ || std::abs(step) * ratio * ratio <= 1e-16 * x_) done_ = true;
    previous_ = step;
  }

 private:
  double a_[N] = {}, beta_[N - 1] = {};
  double scale_ = 0.0, x_ = 0.0;
  double previous_ = std::numeric_limits<double>::quiet_NaN();  // the last step
  int iterations_ = 0;
  bool done_ = true;
};

template <int N>
[[gnu::always_inline]] inline double largest_tridiagonal_eigenvalue(const double (&d)[N],
                                                                    const double (&e)[N - 1]) {
  Laguerre<N> laguerre(d, e);
  while (!laguerre.done()) laguerre.step();
  return laguerre.value();
}

template <int N>
double largest_eigenvalue_of(const Eigen::Matrix<double, N, N>& symmetric) {
  Eigen::Matrix<double, N, N> s = symmetric.template selfadjointView<Eigen::Lower>();
  double d[N], e[N - 1];
  tridiagonalize<N>(s.data(), d, e);
  return largest_tridiagonal_eigenvalue<N>(d, e);
}

// XXᵀ (same non-zero eigenvalues as XᵀX), times 2^(2·exponent) (a power of two:
// exact). Eigen's coefficient-based product, unrolled and vectorized for fixed sizes.
template <int N>
void scaled_gram(const Eigen::Matrix<double, N, N>& x, int exponent,
                 Eigen::Matrix<double, N, N>& gram) {
  if (exponent == 0) {
    gram.noalias() = x.lazyProduct(x.transpose());
  } else {
    const Eigen::Matrix<double, N, N> scaled = x * std::ldexp(1.0, exponent);
    gram.noalias() = scaled.lazyProduct(scaled.transpose());
  }
}

// 1/‖X‖₂ with ‖X‖₂² = λ_max(XXᵀ). Every |entry| of XXᵀ is at most its largest
// diagonal entry D (Cauchy-Schwarz). Outside [2⁻⁵⁰⁰, 2⁵⁰⁰] (X from a nearly singular
// or badly scaled A) the squares inside the Householder steps could overflow or
// underflow, so X is then rescaled by a power of two, which is exact, and ‖X‖₂
// scaled back.
// The tridiagonal of X's (rescaled) Gram matrix. \return false when σ_min is 0 (X
// not finite, or zero); `exponent` is the power of two X was scaled by.
template <int N>
[[gnu::always_inline]] inline bool gram_tridiagonal(const Eigen::Matrix<double, N, N>& inverse,
                                                    double (&d)[N], double (&e)[N - 1],
                                                    int& exponent) {
  if (!inverse.allFinite()) return false;
  Eigen::Matrix<double, N, N> gram;
  scaled_gram<N>(inverse, 0, gram);
  const double largest = gram.diagonal().maxCoeff();
  if (largest == 0.0) return false;
  exponent = 0;
  if (!(largest >= 0x1p-500 && largest <= 0x1p500)) {
    if (std::isfinite(largest)) {
      exponent = -std::ilogb(largest) / 2;
    } else {  // XXᵀ overflowed: rescale by X's largest entry instead
      exponent = -std::ilogb(inverse.cwiseAbs().maxCoeff());
    }
    scaled_gram<N>(inverse, exponent, gram);
  }
  tridiagonalize<N>(gram.data(), d, e);
  return true;
}

double sigma_from_norm_squared(double norm_squared, int exponent) {
  return norm_squared > 0.0 ? std::ldexp(1.0 / std::sqrt(norm_squared), exponent) : 0.0;
}

template <int N>
double sigma_min_of_inverse(const Eigen::Matrix<double, N, N>& inverse) {
  double d[N], e[N - 1];
  int exponent = 0;
  if (!gram_tridiagonal<N>(inverse, d, e, exponent)) return 0.0;
  return sigma_from_norm_squared(largest_tridiagonal_eigenvalue<N>(d, e), exponent);
}

// XXᵀ of X = [[I₃, A, B], [0, I₃, 0], [0, C, K]] (blocks 3, 3, 6) from its blocks:
//   [[I + AAᵀ + BBᵀ, A, ACᵀ + BKᵀ], [Aᵀ, I, Cᵀ], [CAᵀ + KBᵀ, C, CCᵀ + KKᵀ]],
// a third of the multiplications of the dense product.
void gamma_inverse_gram(const Matrix12& x, Matrix12& gram) {
  const auto a = x.block<3, 3>(0, 3);
  const auto b = x.block<3, 6>(0, 6);
  const auto c = x.block<6, 3>(6, 3);
  const auto k = x.block<6, 6>(6, 6);
  gram.block<3, 3>(0, 0).noalias() = a.lazyProduct(a.transpose()) + b.lazyProduct(b.transpose());
  gram.block<3, 3>(0, 0).diagonal().array() += 1.0;
  gram.block<3, 3>(3, 0) = a.transpose();
  gram.block<3, 3>(0, 3) = a;
  gram.block<6, 3>(6, 0).noalias() = c.lazyProduct(a.transpose()) + k.lazyProduct(b.transpose());
  gram.block<3, 6>(0, 6) = gram.block<6, 3>(6, 0).transpose();
  gram.block<3, 3>(3, 3).setIdentity();
  gram.block<6, 3>(6, 3) = c;
  gram.block<3, 6>(3, 6) = c.transpose();
  gram.block<6, 6>(6, 6).noalias() = c.lazyProduct(c.transpose()) + k.lazyProduct(k.transpose());
}

// Step K of the forward elimination of invert() on the augmented rows [A | I]; one
// instantiation per step, so that the row updates have compile-time lengths.
// \return false at an exactly zero pivot.
template <int K>
bool eliminate(double (&row)[6][12], double (&inv_pivot)[6]) {
  if constexpr (K == 6) {
    return true;
  } else {
    int pivot = K;
    for (int i = K + 1; i < 6; ++i) {
      if (std::abs(row[i][K]) > std::abs(row[pivot][K])) pivot = i;
    }
    if (row[pivot][K] == 0.0) return false;
    if (pivot != K) std::swap(row[K], row[pivot]);
    inv_pivot[K] = 1.0 / row[K][K];
    for (int i = K + 1; i < 6; ++i) {
      const double l = row[i][K] * inv_pivot[K];
      for (int j = K + 1; j < 12; ++j) row[i][j] -= l * row[K][j];
    }
    return eliminate<K + 1>(row, inv_pivot);
  }
}

}  // namespace

void sigma_min_from_inverses(const Matrix6& a_inverse, const Matrix6& b_inverse, double& a_sigma,
                             double& b_sigma) {
  double d[2][6] = {}, e[2][5] = {};  // a zero tridiagonal where σ_min is 0
  int exponent[2] = {0, 0};
  const bool a_ok = gram_tridiagonal<6>(a_inverse, d[0], e[0], exponent[0]);
  const bool b_ok = gram_tridiagonal<6>(b_inverse, d[1], e[1], exponent[1]);
  Laguerre<6> a(d[0], e[0]), b(d[1], e[1]);
  while (!a.done() || !b.done()) {  // two independent chains in one loop: they overlap
    if (!a.done()) a.step();
    if (!b.done()) b.step();
  }
  a_sigma = a_ok ? sigma_from_norm_squared(a.value(), exponent[0]) : 0.0;
  b_sigma = b_ok ? sigma_from_norm_squared(b.value(), exponent[1]) : 0.0;
}

double sigma_min_from_gamma_inverse(const Matrix12& x) {
  if (!x.allFinite()) return 0.0;
  Matrix12 gram;
  gamma_inverse_gram(x, gram);
  const double largest = gram.diagonal().maxCoeff();
  // Outside this range the dense path rescales X (sigma_min_of_inverse); the
  // identity blocks make the Gram's diagonal ≥ 1, so only a huge X gets there.
  if (!(largest <= 0x1p500)) return sigma_min_of_inverse<12>(x);
  double d[12], e[11];
  tridiagonalize<12>(gram.data(), d, e);
  const double norm_squared = largest_tridiagonal_eigenvalue<12>(d, e);
  return norm_squared > 0.0 ? 1.0 / std::sqrt(norm_squared) : 0.0;
}

bool invert(const Matrix6& a, Matrix6& inverse) {
  // Gaussian elimination with partial pivoting on the augmented rows [A | I], stored
  // row-major so that every row operation runs over contiguous memory: forward
  // elimination gives [U | L⁻¹P], back substitution then gives [I | A⁻¹]. The same
  // arithmetic as PA = LU followed by solves with every column of P.
  constexpr int N = 6, W = 2 * N;
  double row[N][W];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      row[i][j] = a(i, j);
      row[i][N + j] = i == j ? 1.0 : 0.0;
    }
  }
  double inv_pivot[N];
  if (!eliminate<0>(row, inv_pivot)) return false;
  for (int i = N - 1; i >= 0; --i) {
    double* x = row[i] + N;
    for (int k = i + 1; k < N; ++k) {
      const double u = row[i][k];
      for (int j = 0; j < N; ++j) x[j] -= u * row[k][N + j];
    }
    for (int j = 0; j < N; ++j) x[j] *= inv_pivot[i];
  }
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) inverse(i, j) = row[i][N + j];
  }
  return inverse.allFinite();
}

double largest_eigenvalue(const Matrix6& symmetric) { return largest_eigenvalue_of<6>(symmetric); }

double largest_eigenvalue(const Matrix12& symmetric) {
  return largest_eigenvalue_of<12>(symmetric);
}

double sigma_min_from_inverse(const Matrix6& a_inverse) {
  return sigma_min_of_inverse<6>(a_inverse);
}

double sigma_min_from_inverse(const Matrix12& a_inverse) {
  return sigma_min_of_inverse<12>(a_inverse);
}

double sigma_min(const Matrix6& a) {
  Matrix6 inverse;
  return invert(a, inverse) ? sigma_min_of_inverse<6>(inverse) : 0.0;
}

}  // namespace proofline::ffsm
