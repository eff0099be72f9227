#include "src/ffsm/sigma_min.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <type_traits>

namespace proofline::ffsm {
namespace {

// Whether the AVX2 kernels may run: the CPU's answer (asked on first use, after
// __builtin_cpu_init, whatever the order of static initialization), and set_four_lanes's.
bool cpu_has_avx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}

std::atomic<bool> four_lanes_enabled{true};

}  // namespace

bool four_lanes() { return cpu_has_avx2() && four_lanes_enabled.load(std::memory_order_relaxed); }

void set_four_lanes(bool enabled) { four_lanes_enabled.store(enabled, std::memory_order_relaxed); }

namespace {

// Lanes. The kernels below are written once for a "lane" type T: a double, or a GCC
// vector of 2 doubles (one SSE2 register) holding two independent problems, one a
// lane. Every operation is lane-wise IEEE arithmetic (+ − × ÷ √, comparisons,
// selects), so a lane's result is bit for bit the scalar kernel's on the same input:
// solving two matrices at once is exactly solving each alone, only faster (the
// kernels are chains of dependent steps; a second lane rides in the same
// instructions). No data-dependent branch touches a lane: the Householder steps
// select instead of skipping, and Laguerre's loop runs until both lanes have
// stopped, a stopped lane no longer moving. (Four lanes measured slower: without AVX
// they are two SSE2 halves, and the kernels run out of registers.)
//
// Wider lanes. Where the CPU has AVX2 (four_lanes()), the same kernels also run on a
// vector of 4 doubles, and the one-at-a-time and two-lane kernels run compiled for
// AVX2 (the gnu::target("avx2") functions below, dispatched at run time): AVX2 without FMA is
// still lane-wise IEEE arithmetic in the same order, so every result stays bit for bit
// the SSE2 kernel's, on any CPU.
using Pair = double __attribute__((vector_size(16)));
using PairBits = long long __attribute__((vector_size(16)));
// Every function taking or returning a Quad is inlined into an AVX2 one, so the
// calling convention GCC warns about (-Wpsabi: AVX vectors without AVX) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"
using Quad = double __attribute__((vector_size(32)));
using QuadBits = long long __attribute__((vector_size(32)));

template <typename T>
inline constexpr int kLanes = sizeof(T) / sizeof(double);

template <typename T>
[[gnu::always_inline]] inline T broadcast(double x) {
  if constexpr (kLanes<T> == 1) {
    return x;
  } else {
    return x - T{};  // every lane x (T{} is all zeros)
  }
}

template <typename T>
[[gnu::always_inline]] inline double lane(const T& x, int i) {
  if constexpr (kLanes<T> == 1) {
    return i == 0 ? x : 0.0;
  } else {
    return x[i];
  }
}

template <typename T>
[[gnu::always_inline]] inline void set_lane(T& x, int i, double value) {
  if constexpr (kLanes<T> == 1) {
    if (i == 0) x = value;
  } else {
    x[i] = value;
  }
}

// Masks: bool for a double, GCC's integer vector (all bits set where true) otherwise.
[[gnu::always_inline]] inline double select(bool m, double a, double b) { return m ? a : b; }
template <typename M, typename T>
[[gnu::always_inline]] inline T select(M m, T a, T b) {
  return m ? a : b;
}
[[gnu::always_inline]] inline bool any_lane(bool m) { return m; }
[[gnu::always_inline]] inline bool mask_lane(bool m, int) { return m; }
template <typename M>
[[gnu::always_inline]] inline bool mask_lane(M m, int i) {
  return m[i] != 0;
}
template <typename M>
[[gnu::always_inline]] inline bool any_lane(M m) {
  for (int i = 0; i < static_cast<int>(sizeof(M) / sizeof(m[0])); ++i) {
    if (m[i]) return true;
  }
  return false;
}

[[gnu::always_inline]] inline double sqrt_of(double x) { return std::sqrt(x); }
[[gnu::always_inline]] inline Pair sqrt_of(Pair x) {
#if defined(__SSE2__)
  return __builtin_ia32_sqrtpd(x);
#else
  return Pair{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
// Two SSE2 halves: the AVX builtin cannot be named in the generic kernels, and a
// square root costs the same either way.
[[gnu::always_inline]] inline Quad sqrt_of(Quad x) {
  const Pair low = sqrt_of(Pair{x[0], x[1]}), high = sqrt_of(Pair{x[2], x[3]});
  return Quad{low[0], low[1], high[0], high[1]};
}

template <typename T>
[[gnu::always_inline]] inline T abs_of(T x) {
  if constexpr (kLanes<T> == 1) {
    return std::abs(x);
  } else {
    return select(x < 0.0, -x, x);  // |−0| reads −0: only ever compared
  }
}

template <typename T>
[[gnu::always_inline]] inline T max_of(T a, T b) {
  return select(a < b, b, a);  // std::max's choice, lane-wise
}

template <typename T>
[[gnu::always_inline]] inline T min_of(T a, T b) {
  return select(b < a, b, a);  // std::min's choice, lane-wise
}

// |magnitude| with the sign bit of `sign` (std::copysign, lane-wise).
template <typename T>
[[gnu::always_inline]] inline T copysign_of(T magnitude, T sign) {
  if constexpr (kLanes<T> == 1) {
    return std::copysign(magnitude, sign);
  } else {
    using Bits = std::conditional_t<kLanes<T> == 2, PairBits, QuadBits>;
    const Bits mask = Bits{} + (1LL << 63);
    return reinterpret_cast<T>((reinterpret_cast<Bits>(magnitude) & ~mask) |
                               (reinterpret_cast<Bits>(sign) & mask));
  }
}

// x − x is 0 exactly for a finite x and NaN for ±∞ or NaN.
template <typename T>
[[gnu::always_inline]] inline auto finite(T x) {
  return x - x == 0.0;
}

// Σ x[B..B+C) as a balanced tree: depth ⌈log₂ C⌉ instead of a chain of C − 1 adds.
template <int B, int C, typename T, int M>
[[gnu::always_inline]] inline T tree_sum(const T (&x)[M]) {
  if constexpr (C == 1) {
    return x[B];
  } else {
    return tree_sum<B, C / 2>(x) + tree_sum<B + C / 2, C - C / 2>(x);
  }
}

// Householder reduction of the symmetric N×N matrix `s` (full storage, column-major
// like Eigen's: element (i, j) at s[i + N·j]; destroyed) to
// tridiagonal form: diagonal `d` (N) and subdiagonal `e` (N − 1). Step K reflects
// column K below the diagonal onto its first entry, H = I − τvvᵀ, and applies H from
// both sides to the trailing block S: S ← S − vwᵀ − wvᵀ with p = τSv, w = p − ½τ(vᵀp)v.
// A column already tridiagonal (zero below its first entry) gets τ = 0, so H = I.
// Each step is its own instantiation, so every loop has a compile-time trip count
// and unrolls; the sums are trees and Sv two interleaved chains, because a step is a
// chain of dependent reductions whose latency, not arithmetic, sets its time.
template <int N, int K, typename T>
[[gnu::always_inline]] inline void householder_step(T* s, T (&e)[N - 1]) {
  if constexpr (K + 2 < N) {
    constexpr int m = N - K - 1;  // length of the column below the diagonal
    const T* x = s + K * N + K + 1;
    T squares[m - 1];
    for (int i = 1; i < m; ++i) squares[i - 1] = x[i] * x[i];
    const T tail = tree_sum<0, m - 1>(squares);
    const T norm = sqrt_of(x[0] * x[0] + tail);
    const T alpha = select(x[0] > 0.0, -norm, norm);  // no cancellation in v₀ = x₀ − α
    const auto reflect = tail != 0.0;
    T v[m];
    v[0] = x[0] - alpha;
    for (int i = 1; i < m; ++i) v[i] = x[i];
    // 2 / vᵀv; where tail = 0, τ = 0 (and x₀ stays: e = x₀, which α is up to sign).
    const T tau =
        select(reflect, 1.0 / select(reflect, norm * norm - x[0] * alpha, broadcast<T>(1.0)), T{});
    e[K] = select(reflect, alpha, x[0]);

    T* block = s + (K + 1) * N + K + 1;  // S(0, 0); column j starts at block + j·N
    // Sv = Σ_j S_j·v_j: the terms j ≥ 1 (v_j = x_j) do not wait for the square root;
    // column 0's term, the one that does, comes last. p = τ·Sv and vᵀp = τ·vᵀSv.
    T even[m] = {}, odd[m] = {};
    for (int j = 2; j < m; j += 2) {
      const T* column = block + j * N;
      for (int i = 0; i < m; ++i) even[i] += column[i] * v[j];
    }
    for (int j = 1; j < m; j += 2) {
      const T* column = block + j * N;
      for (int i = 0; i < m; ++i) odd[i] += column[i] * v[j];
    }
    T sv[m], p[m], vp_terms[m];
    for (int i = 0; i < m; ++i) sv[i] = (even[i] + odd[i]) + block[i] * v[0];
    for (int i = 0; i < m; ++i) p[i] = tau * sv[i];
    for (int i = 0; i < m; ++i) vp_terms[i] = v[i] * sv[i];
    const T half = (0.5 * tau) * (tau * tree_sum<0, m>(vp_terms));  // τ² alone could overflow
    T w[m];
    for (int i = 0; i < m; ++i) w[i] = p[i] - half * v[i];
    for (int j = 0; j < m; ++j) {
      T* column = block + j * N;
      const T vj = v[j], wj = w[j];
      for (int i = 0; i < m; ++i) column[i] -= v[i] * wj + w[i] * vj;
    }
    householder_step<N, K + 1>(s, e);
  }
}

template <int N, typename T>
[[gnu::always_inline]] inline void tridiagonalize(T* s, T (&d)[N], T (&e)[N - 1]) {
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
// overflow, and no underflow either, since λ_max ≥ 1/N after scaling. One Laguerre
// object solves one tridiagonal a lane; step() advances every lane not yet stopped.
template <int N, typename T>
class Laguerre {
 public:
  Laguerre() = default;  ///< done, λ = 0
  /// Scales T and picks the start; a zero or non-finite T is done at once with λ = 0.
  [[gnu::always_inline]] Laguerre(const T (&d)[N], const T (&e)[N - 1]) {
    for (int k = 0; k < N; ++k) scale_ = max_of(scale_, abs_of(d[k]));
    for (int k = 0; k + 1 < N; ++k) scale_ = max_of(scale_, abs_of(e[k]));
    const T inv_scale = 1.0 / scale_;
    for (int k = 0; k < N; ++k) a_[k] = d[k] * inv_scale;
    T off[N - 1];  // |e_k| scaled: √β_k without a square root
    for (int k = 0; k + 1 < N; ++k) {
      const T scaled = e[k] * inv_scale;
      beta_[k] = scaled * scaled;
      off[k] = abs_of(scaled);
    }
    T gershgorin{}, trace{};
    for (int k = 0; k < N; ++k) {
      T radius{};
      if (k > 0) radius = off[k - 1];
      if (k < N - 1) radius = radius + off[k];
      gershgorin = max_of(gershgorin, a_[k] + radius);
      trace = trace + a_[k];
    }
    // The trace is exact up to O(Nε) rounding, which could put it a hair below λ_max.
    const T x =
        min_of(gershgorin, trace * (1.0 + 64.0 * N * std::numeric_limits<double>::epsilon()));
    const auto start = (scale_ > 0.0) & finite(scale_) & (x > 0.0);
    x_ = select(start, x, T{});
    running_ = start;
  }

  [[gnu::always_inline]] bool done() const { return !any_lane(running_); }
  [[gnu::always_inline]] T value() const { return x_ * scale_; }

  /// One Laguerre step in every lane still running. \pre !done().
  [[gnu::always_inline]] void step() {
    // p(x) = det(T − xI) as the product of two halves, so that two recurrences of N/2
    // terms run side by side instead of one of N: with f_k the leading minors (rows
    // [0, k)) and g_k the trailing ones (rows [k, N)), expanding the determinant across
    // the split gives p = f_H·g_H − β_{H−1}·f_{H−1}·g_{H+1}, and p', p'' by the product
    // rule. Every minor of the scaled T − xI is bounded by 5ᴺ, as for the single chain.
    constexpr int H = N / 2;
    T f0 = broadcast<T>(1.0), f0d{}, f0dd{};           // f_{k-1} and its derivatives
    T f = a_[0] - x_, fd = broadcast<T>(-1.0), fdd{};  // f_k
    for (int k = 1; k < H; ++k) {
      const T c = a_[k] - x_;
      const T next = c * f - beta_[k - 1] * f0;
      const T next_d = c * fd - f - beta_[k - 1] * f0d;
      const T next_dd = c * fdd - 2.0 * fd - beta_[k - 1] * f0dd;
      f0 = f, f0d = fd, f0dd = fdd;
      f = next, fd = next_d, fdd = next_dd;
    }
    T g0 = broadcast<T>(1.0), g0d{}, g0dd{};               // g_{k+1} and its derivatives
    T g = a_[N - 1] - x_, gd = broadcast<T>(-1.0), gdd{};  // g_k
    for (int k = N - 2; k >= H; --k) {
      const T c = a_[k] - x_;
      const T next = c * g - beta_[k] * g0;
      const T next_d = c * gd - g - beta_[k] * g0d;
      const T next_dd = c * gdd - 2.0 * gd - beta_[k] * g0dd;
      g0 = g, g0d = gd, g0dd = gdd;
      g = next, gd = next_d, gdd = next_dd;
    }
    const T b = beta_[H - 1];
    const T p = f * g - b * (f0 * g0);
    const T pd = (fd * g + f * gd) - b * (f0d * g0 + f0 * g0d);
    const T pdd =
        (fdd * g + 2.0 * (fd * gd) + f * gdd) - b * (f0dd * g0 + 2.0 * (f0d * g0d) + f0 * g0dd);
    // g = p'/p = Σ 1/(x − λ_i) and H = g² − p''/p = Σ 1/(x − λ_i)²; the step
    // N/(g ± √((N − 1)(NH − g²))), times p/p: N·p/(p' ± √((N − 1)((N − 1)p'² − N·p·p''))),
    // one division on the chain instead of two. Above the spectrum g > 0; once rounding
    // puts x a hair below λ_max, g < 0 and the step changes sign: the denominator's sign
    // that of g·p, i.e. of p', keeps Laguerre on the nearest (largest) root.
    const T root = sqrt_of(max_of(T{}, (N - 1) * ((N - 1) * (pd * pd) - N * (p * pdd))));
    const T step = (N * p) / (pd + copysign_of(root, pd));
    const auto moves = running_ & finite(step);  // p = 0: x is an eigenvalue, stop there
    const T x = x_ - step;
    // Near a simple root the error cubes each step, so the next step would be about
    // |step|·(step/previous)²: below 1e-16·x the root is found to working precision and
    // that step is not taken. (Where convergence is only linear, at a repeated root
    // with ratio c, the error left is 1/(c(1 − c)) ≥ 4 times the estimate.
    // tests/ffsm/sigma_min_test.cc checks repeated and clustered spectra.)
    const T ratio = step / previous_;
    const T size = abs_of(step);
    const auto converged = (size <= 1e-14 * x) | (size * ratio * ratio <= 1e-16 * x);
    x_ = select(moves, x, x_);
    previous_ = select(moves, step, previous_);
    running_ = moves & (converged == 0);
    if (++iterations_ == 50) running_ = Mask{};
  }

 private:
  using Mask = decltype(T{} < T{});
  T a_[N] = {}, beta_[N - 1] = {};
  T scale_{}, x_{};
  T previous_ = broadcast<T>(std::numeric_limits<double>::quiet_NaN());  // the last step
  Mask running_{};
  int iterations_ = 0;
};

template <int N, typename T>
[[gnu::always_inline]] inline T largest_tridiagonal_eigenvalue(const T (&d)[N],
                                                               const T (&e)[N - 1]) {
  Laguerre<N, T> laguerre(d, e);
  while (!laguerre.done()) laguerre.step();
  return laguerre.value();
}

// The tridiagonals of kLanes<T> symmetric N×N matrices (full storage), one a lane:
// packed into lanes and reduced together. A double lane works on the matrix in place
// (it is destroyed).
template <int N, typename T>
[[gnu::always_inline]] inline void tridiagonals(
    Eigen::Matrix<double, N, N>* const (&symmetric)[kLanes<T>], T (&d)[N], T (&e)[N - 1]) {
  if constexpr (kLanes<T> == 1) {
    tridiagonalize<N>(symmetric[0]->data(), d, e);
  } else {
    T s[N * N];
    for (int k = 0; k < N * N; ++k) {
      for (int l = 0; l < kLanes<T>; ++l) s[k][l] = symmetric[l]->data()[k];
    }
    tridiagonalize<N>(s, d, e);
  }
}

// λ_max of kLanes<T> symmetric N×N matrices, one a lane (destroyed for a double).
template <int N, typename T>
void largest_eigenvalues(Eigen::Matrix<double, N, N>* const (&symmetric)[kLanes<T>],
                         double (&out)[kLanes<T>]) {
  T d[N], e[N - 1];
  tridiagonals<N, T>(symmetric, d, e);
  const T value = largest_tridiagonal_eigenvalue<N>(d, e);
  for (int l = 0; l < kLanes<T>; ++l) out[l] = lane(value, l);
}

template <int N>
double largest_eigenvalue_of(const Eigen::Matrix<double, N, N>& symmetric) {
  Eigen::Matrix<double, N, N> s = symmetric.template selfadjointView<Eigen::Lower>();
  double value[1];
  largest_eigenvalues<N, double>({&s}, value);
  return value[0];
}

// Gram matrices, one a lane, in one order of summation whatever the lane count (so
// that every entry point gives the same bits): entry (i, j) = Σ_k X_ik·X_jk with k
// ascending, both triangles written. x and s are full column-major N×N storage.
template <int N, typename T>
[[gnu::always_inline]] inline void dense_gram(const T* x, T* s) {
  for (int j = 0; j < N; ++j) {
    for (int i = j; i < N; ++i) {
      T sum = x[i] * x[j];
      for (int k = 1; k < N; ++k) sum = sum + x[i + N * k] * x[j + N * k];
      s[i + N * j] = s[j + N * i] = sum;
    }
  }
}

// kLanes<T> matrices into lanes: packed[k] lane l = matrix l's data()[k].
template <int N, typename T>
[[gnu::always_inline]] inline void pack_lanes(
    const Eigen::Matrix<double, N, N>* const (&m)[kLanes<T>], T (&packed)[N * N]) {
  for (int k = 0; k < N * N; ++k) {
    for (int l = 0; l < kLanes<T>; ++l) set_lane(packed[k], l, m[l]->data()[k]);
  }
}

// XXᵀ (same non-zero eigenvalues as XᵀX), times 2^(2·exponent) (a power of two:
// exact), by dense_gram.
template <int N>
void scaled_gram(const Eigen::Matrix<double, N, N>& x, int exponent,
                 Eigen::Matrix<double, N, N>& gram) {
  if (exponent == 0) {
    dense_gram<N, double>(x.data(), gram.data());
  } else {
    const Eigen::Matrix<double, N, N> scaled = x * std::ldexp(1.0, exponent);
    dense_gram<N, double>(scaled.data(), gram.data());
  }
}

// 1/‖X‖₂ with ‖X‖₂² = λ_max(XXᵀ). Every |entry| of XXᵀ is at most its largest
// diagonal entry D (Cauchy-Schwarz). Outside [2⁻⁵⁰⁰, 2⁵⁰⁰] (X from a nearly singular
// or badly scaled A) the squares inside the Householder steps could overflow or
// underflow, so X is then rescaled by a power of two, which is exact, and ‖X‖₂
// scaled back.
// X's (rescaled) Gram matrix. \return false when σ_min is 0 (X not finite, or zero),
// leaving `gram` the zero matrix (whose λ_max is 0); `exponent` is the power of two X
// was scaled by.
template <int N>
bool gram_of_inverse(const Eigen::Matrix<double, N, N>& inverse, Eigen::Matrix<double, N, N>& gram,
                     int& exponent) {
  exponent = 0;
  if (!inverse.allFinite()) {
    gram.setZero();
    return false;
  }
  scaled_gram<N>(inverse, 0, gram);
  const double largest = gram.diagonal().maxCoeff();
  if (largest == 0.0) return false;
  if (!(largest >= 0x1p-500 && largest <= 0x1p500)) {
    if (std::isfinite(largest)) {
      exponent = -std::ilogb(largest) / 2;
    } else {  // XXᵀ overflowed: rescale by X's largest entry instead
      exponent = -std::ilogb(inverse.cwiseAbs().maxCoeff());
    }
    scaled_gram<N>(inverse, exponent, gram);
  }
  return true;
}

double sigma_from_norm_squared(double norm_squared, int exponent) {
  return norm_squared > 0.0 ? std::ldexp(1.0 / std::sqrt(norm_squared), exponent) : 0.0;
}

// sigma_min_from_inverse of kLanes<T> matrices, one a lane.
template <int N, typename T>
void sigma_min_of_inverses(const Eigen::Matrix<double, N, N>* const (&inverses)[kLanes<T>],
                           double (&sigmas)[kLanes<T>]) {
  using Matrix = Eigen::Matrix<double, N, N>;
  Matrix grams[kLanes<T>];
  Matrix* gram_pointers[kLanes<T>];
  int exponents[kLanes<T>];
  bool regular[kLanes<T>];
  for (int l = 0; l < kLanes<T>; ++l) {
    regular[l] = gram_of_inverse<N>(*inverses[l], grams[l], exponents[l]);
    gram_pointers[l] = &grams[l];
  }
  double norms_squared[kLanes<T>];
  largest_eigenvalues<N, T>(gram_pointers, norms_squared);
  for (int l = 0; l < kLanes<T>; ++l) {
    sigmas[l] = regular[l] ? sigma_from_norm_squared(norms_squared[l], exponents[l]) : 0.0;
  }
}

template <int N>
double sigma_min_of_inverse(const Eigen::Matrix<double, N, N>& inverse) {
  double sigma[1];
  sigma_min_of_inverses<N, double>({&inverse}, sigma);
  return sigma[0];
}

// Householder QR of the 6×C matrix `a` (column-major: a[j][i] is entry (i, j); the
// first six columns are A, the others G), one problem a lane: on return the upper
// triangle of the first six columns holds R and the other columns QᵀG. Step k
// reflects column k from the diagonal down onto its first entry, H = I − τvvᵀ with
// v = x − αe₁, α = −sign(x₀)‖x‖ (no cancellation), τ = 2/vᵀv, and applies H to the
// columns on its right. A zero column gets τ = 0 and R_kk = 0. No pivoting and no
// branch: every lane runs the same instructions.
template <int C, int K, typename T>
[[gnu::always_inline]] inline void householder_qr_step(T (&a)[C][6]) {
  if constexpr (K < 6) {
    T* x = a[K];
    T squares[6 - K];
    squares[0] = T{};
    for (int i = K + 1; i < 6; ++i) squares[i - K] = x[i] * x[i];
    const T tail = tree_sum<0, 6 - K>(squares);
    const T norm = sqrt_of(x[K] * x[K] + tail);
    const T alpha = select(x[K] > 0.0, -norm, norm);
    const auto reflect = norm > 0.0;
    const T tau =
        select(reflect, 1.0 / select(reflect, norm * norm - x[K] * alpha, broadcast<T>(1.0)), T{});
    // v = (x_K − α, x_{K+1}, …): vᵀy's terms below the diagonal do not wait for the
    // square root; the diagonal's, which does, is added last.
    const T v0 = x[K] - alpha;
    for (int j = K + 1; j < C; ++j) {
      T* y = a[j];
      T below{};
      if constexpr (K < 5) {
        T products[5 - K];
        for (int i = K + 1; i < 6; ++i) products[i - K - 1] = x[i] * y[i];
        below = tree_sum<0, 5 - K>(products);
      }
      const T w = tau * (below + v0 * y[K]);
      y[K] = y[K] - w * v0;
      for (int i = K + 1; i < 6; ++i) y[i] = y[i] - w * x[i];
    }
    x[K] = alpha;  // R_KK
    householder_qr_step<C, K + 1>(a);
  }
}

template <int C, typename T>
[[gnu::always_inline]] inline void householder_qr(T (&a)[C][6]) {
  householder_qr_step<C, 0>(a);
}

// R⁻¹ of the upper triangle of r (column-major, r[j][i] = R_ij) by back substitution,
// column by column: U_jj = 1/R_jj, U_ij = −(Σ_{i<k≤j} R_ik U_kj)/R_ii. A zero R_jj gives
// a non-finite U, which σ_min reads as 0.
template <int C, int J, typename T>
[[gnu::always_inline]] inline void upper_inverse_column(const T (&r)[C][6],
                                                        const T (&inv_diagonal)[6], T (&u)[6][6]) {
  if constexpr (J < 6) {
    for (int i = J + 1; i < 6; ++i) u[J][i] = T{};
    u[J][J] = inv_diagonal[J];
    for (int i = J - 1; i >= 0; --i) {
      T sum{};
      for (int k = i + 1; k <= J; ++k) sum = sum + r[k][i] * u[J][k];
      u[J][i] = -(sum * inv_diagonal[i]);
    }
    upper_inverse_column<C, J + 1>(r, inv_diagonal, u);
  }
}

template <int C, typename T>
[[gnu::always_inline]] inline void upper_inverse(const T (&r)[C][6], T (&u)[6][6]) {
  T inv_diagonal[6];
  for (int i = 0; i < 6; ++i) inv_diagonal[i] = 1.0 / r[i][i];
  upper_inverse_column<C, 0>(r, inv_diagonal, u);
}

// triangular_inverses for kLanes<T> problems, one a lane.
template <typename T>
[[gnu::always_inline]] inline void triangular_inverses_of(const Matrix6* const (&a)[kLanes<T>],
                                                          const Matrix6x3* const (&g)[kLanes<T>],
                                                          Matrix6* const (&r_inverse)[kLanes<T>],
                                                          Matrix6x3* const (&qt_g)[kLanes<T>]) {
  T m[9][6];
  for (int l = 0; l < kLanes<T>; ++l) {
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 6; ++i) set_lane(m[j][i], l, (*a[l])(i, j));
    }
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 6; ++i) set_lane(m[6 + j][i], l, g[l] ? (*g[l])(i, j) : 0.0);
    }
  }
  householder_qr<9>(m);
  T u[6][6];
  upper_inverse<9>(m, u);
  for (int l = 0; l < kLanes<T>; ++l) {
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 6; ++i) (*r_inverse[l])(i, j) = lane(u[j][i], l);
    }
    if (qt_g[l]) {
      for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 6; ++i) (*qt_g[l])(i, j) = lane(m[6 + j][i], l);
      }
    }
  }
}

// Σ_k X(r₀, c₀ + k)·X(r₁, c₀ + k) over k < C, k ascending (X 12×12, column-major): a
// row of one block of X times a row of another.
template <int C, typename T>
[[gnu::always_inline]] inline T block_rows(const T* x, int r0, int r1, int c0) {
  T sum = x[r0 + 12 * c0] * x[r1 + 12 * c0];
  for (int k = 1; k < C; ++k) sum = sum + x[r0 + 12 * (c0 + k)] * x[r1 + 12 * (c0 + k)];
  return sum;
}

// XXᵀ of X = [[I₃, A, B], [0, I₃, 0], [0, C, K]] (blocks 3, 3, 6) from its blocks:
//   [[I + AAᵀ + BBᵀ, A, ACᵀ + BKᵀ], [Aᵀ, I, Cᵀ], [CAᵀ + KBᵀ, C, CCᵀ + KKᵀ]],
// a third of the multiplications of the dense product. One lane per matrix; x and s
// are full column-major 12×12 storage (x's identity and zero blocks are not read).
template <typename T>
[[gnu::always_inline]] inline void gamma_gram_lanes(const T* x, T* s) {
  constexpr int N = 12;
  for (int j = 0; j < 3; ++j) {
    for (int i = j; i < 3; ++i) {
      const T value = block_rows<3>(x, i, j, 3) + block_rows<6>(x, i, j, 6);  // AAᵀ + BBᵀ
      s[i + N * j] = s[j + N * i] = i == j ? value + 1.0 : value;
    }
    for (int i = 6; i < 12; ++i) {  // CAᵀ + KBᵀ
      s[i + N * j] = s[j + N * i] = block_rows<3>(x, i, j, 3) + block_rows<6>(x, i, j, 6);
    }
    for (int i = 0; i < 3; ++i) s[3 + i + N * j] = s[j + N * (3 + i)] = x[j + N * (3 + i)];  // A
  }
  for (int j = 3; j < 6; ++j) {
    for (int i = 3; i < 6; ++i) s[i + N * j] = broadcast<T>(i == j ? 1.0 : 0.0);
    for (int i = 6; i < 12; ++i) s[i + N * j] = s[j + N * i] = x[i + N * j];  // C
  }
  for (int j = 6; j < 12; ++j) {
    for (int i = j; i < 12; ++i) {  // CCᵀ + KKᵀ
      s[i + N * j] = s[j + N * i] = block_rows<3>(x, i, j, 3) + block_rows<6>(x, i, j, 6);
    }
  }
}

// 12-vectors for certified_power_eigenvalue, in two layouts with the same arithmetic
// element by element. LaneVector<T>: element i is a T, one problem a lane (the lane
// kernels). RowVector: one problem, its rows in three four-double vectors, so that
// one instruction serves four rows (one evaluation at a time). The sums run in one
// order in both: a product's terms by a balanced tree over j, a dot product as
// h_l = (p_l + p_{l+4}) + p_{l+8} for l < 4, then (h₀ + h₁) + (h₂ + h₃).
template <typename T>
struct LaneVector {
  using Scalar = T;
  using Chunk = T;
  static constexpr int kChunks = 12;
  T c[12];
  [[gnu::always_inline]] static LaneVector column(const T* a, int j) {
    LaneVector v;
    for (int i = 0; i < 12; ++i) v.c[i] = a[i + 12 * j];
    return v;
  }
  [[gnu::always_inline]] T operator[](int i) const { return c[i]; }
  [[gnu::always_inline]] static T spread(T x) { return x; }
};

struct RowVector {
  using Scalar = double;
  using Chunk = Quad;
  static constexpr int kChunks = 3;
  Quad c[3];
  [[gnu::always_inline]] static RowVector column(const double* a, int j) {
    RowVector v;
    for (int k = 0; k < 3; ++k) {
      const double* p = a + 12 * j + 4 * k;
      v.c[k] = Quad{p[0], p[1], p[2], p[3]};
    }
    return v;
  }
  [[gnu::always_inline]] double operator[](int i) const { return c[i / 4][i % 4]; }
  [[gnu::always_inline]] static Quad spread(double x) { return broadcast<Quad>(x); }
};

// The layout for a lane type: rows in vectors for one problem, lanes otherwise.
template <typename T>
using PowerVector = std::conditional_t<kLanes<T> == 1, RowVector, LaneVector<T>>;

template <typename T>
[[gnu::always_inline]] inline T dot12(const LaneVector<T>& x, const LaneVector<T>& y) {
  T h[4];
  for (int l = 0; l < 4; ++l)
    h[l] = (x.c[l] * y.c[l] + x.c[l + 4] * y.c[l + 4]) + x.c[l + 8] * y.c[l + 8];
  return (h[0] + h[1]) + (h[2] + h[3]);
}

[[gnu::always_inline]] inline double dot12(const RowVector& x, const RowVector& y) {
  const Quad h = (x.c[0] * y.c[0] + x.c[1] * y.c[1]) + x.c[2] * y.c[2];
  return (h[0] + h[1]) + (h[2] + h[3]);
}

// Σ_j x_j, a balanced tree over j, element by element.
template <typename V>
[[gnu::always_inline]] inline V sum12(const V (&x)[12]) {
  V sum;
  for (int k = 0; k < V::kChunks; ++k) {
    typename V::Chunk terms[12];
    for (int j = 0; j < 12; ++j) terms[j] = x[j].c[k];
    sum.c[k] = tree_sum<0, 12>(terms);
  }
  return sum;
}

// A·y for A given by its columns a_j: Σ_j a_j·y_j.
template <typename V>
[[gnu::always_inline]] inline V multiply12(const V (&a)[12], const V& y) {
  V terms[12];
  for (int j = 0; j < 12; ++j) {
    const typename V::Chunk yj = V::spread(y[j]);
    for (int k = 0; k < V::kChunks; ++k) terms[j].c[k] = a[j].c[k] * yj;
  }
  return sum12(terms);
}

// λ_max of the symmetric positive semi-definite 12×12 S (full column-major storage, one
// matrix a lane, or one matrix in RowVectors) by power iteration, where it can be
// certified; `certified` says in which lanes (the others get 0 and need another method).
//
// The certificate (Kato–Temple, with a bound on λ₂ from the Frobenius norm). Let y ≠ 0,
// ρ = yᵀSy/yᵀy, r = Sy − ρy, and α ≥ λ₂ with α < ρ. Then ρ ≤ λ₁ ≤ ρ + ‖r‖²/(yᵀy·(ρ − α)).
// Proof: with y = Σ cᵢvᵢ over S's orthonormal eigenvectors, every term of
// Σ cᵢ²(λᵢ − λ₁)(λᵢ − α) is ≥ 0 (zero for i = 1; two factors ≤ 0 for i ≥ 2, as
// λᵢ ≤ λ₂ ≤ α < λ₁), and expanding it with Σcᵢ²λᵢ² = ‖Sy‖² = ‖r‖² + ρ²yᵀy (r ⊥ y) and
// Σcᵢ²λᵢ = ρ·yᵀy gives ‖r‖² + (ρ − λ₁)(ρ − α)·yᵀy ≥ 0. And α: Σλᵢ² = ‖S‖_F², so
// λ₂² ≤ ‖S‖_F² − λ₁² ≤ ‖S‖_F² − ρ².
// The test uses ρ − α ≥ (ρ² − α²)/(2ρ) = (2ρ² − ‖S‖_F²)/(2ρ), valid for 0 ≤ α ≤ ρ, so it
// needs neither a square root nor a division: a lane is accepted when
// 2ρ² − ‖S‖_F² ≥ ρ²/4 (so ρ − α ≥ ρ/8) and ‖r‖²/yᵀy ≤ 2⁻⁵¹·(2ρ² − ‖S‖_F²) ≤ 2⁻⁵⁰·ρ(ρ − α):
// then ρ ≤ λ₁ ≤ ρ(1 + 2⁻⁵⁰), up to rounding.
// Rounding: S is first divided by its largest diagonal entry D (D ≤ λ₁ ≤ 12·D, so the
// iterates neither overflow nor underflow over kPowerSteps steps); the computed ‖S‖_F²
// is raised by 1e-13 of itself; the computed ‖r‖ may fall short of the true residual of
// the computed ρ by the rounding of Sy, at most 12·ε·‖|S|‖₂‖y‖ ≤ 12·√12·ε·λ₁‖y‖ < 1e-13·ρ‖y‖,
// so ‖r‖² is taken as 2‖r‖² + 2·(1e-13)²·(ρ²yᵀy + ‖r‖²); and the gap ρ − α ≥ ρ/8 keeps
// ρ's own rounding, O(12ε)·ρ, from being amplified more than eightfold. The result is
// λ₁ to within a relative 2⁻⁵⁰ plus rounding, about what the tridiagonal path achieves.
//
// The iterates: y₀ = the column of S with the largest diagonal entry (S·e_j for the
// row of X with the largest norm), kPlainSteps power steps, then Chebyshev acceleration on
// [0, β] with β = min(α, ρ) of that step (an upper bound on λ₂ once ρ ≤ λ₁; a poor β
// only slows it down): yₖ = Tₖ((S − c)/e)·y in the three-term form normalized by the
// estimate ρ (Saad's Chebyshev iteration, Numerical Methods for Large Eigenvalue Problems), c = e =
// β/2. Whatever the iterates, the certificate is checked at each; the iteration stops once every
// lane is accepted, or after kPowerSteps products. A lane's result depends only on its own
// iterates, so it is the same bits whatever its neighbours do. Tested against Eigen::JacobiSVD and
// SelfAdjointEigenSolver in tests/ffsm/sigma_min_test.cc, where spectra that refuse it take the
// tridiagonal path.
constexpr int kPowerSteps = 24, kPlainSteps = 1;

template <typename V, typename In>
[[gnu::always_inline]] inline typename V::Scalar certified_power_eigenvalue(
    const In* s, decltype(typename V::Scalar{} < typename V::Scalar{}) & certified) {
  using T = typename V::Scalar;
  using Chunk = typename V::Chunk;
  using Mask = decltype(T{} < T{});
  constexpr int kChunks = V::kChunks;
  T top = s[0];
  for (int i = 1; i < 12; ++i) top = max_of(top, s[13 * i]);
  const Mask usable = (top > 0.0) & finite(top);
  const Chunk inv_top = V::spread(1.0 / select(usable, top, broadcast<T>(1.0)));
  V a[12];
  T columns[12];
  for (int j = 0; j < 12; ++j) {
    const V column = V::column(s, j);
    for (int k = 0; k < kChunks; ++k) a[j].c[k] = column.c[k] * inv_top;
    columns[j] = dot12(a[j], a[j]);
  }
  const T frobenius = tree_sum<0, 12>(columns) * (1.0 + 1e-13);
  // y₀: the column of S with the largest diagonal entry (the first, in a tie).
  V y = a[0], previous{};
  In largest = s[0];
  for (int j = 1; j < 12; ++j) {
    const auto larger = s[13 * j] > largest;
    largest = select(larger, s[13 * j], largest);
    for (int k = 0; k < kChunks; ++k) y.c[k] = select(larger, a[j].c[k], y.c[k]);
  }
  certified = Mask{};
  T value{}, centre{}, inv_half_width{}, sigma_1{}, two_over_sigma_1{}, sigma{};
  for (int step = 0; step < kPowerSteps; ++step) {
    const V z = multiply12(a, y);
    const T yy = dot12(y, y);
    const T rho = dot12(y, z) / yy;
    const Chunk rho_v = V::spread(rho);
    V r;
    for (int k = 0; k < kChunks; ++k) r.c[k] = z.c[k] - rho_v * y.c[k];
    const T rr = dot12(r, r);
    // ρ − α ≥ (ρ² − α²)/(2ρ) = (2ρ² − ‖S‖_F²)/(2ρ) while α ≤ ρ: the gap and the bound
    // without a square root or a division.
    const T squared = rho * rho;
    const T twice_gap_rho = (squared + squared) - frobenius;
    const T residual = 2.0 * rr + 2e-26 * (squared * yy + rr);  // 2‖r‖² + 2·(1e-13)²·(…)
    const Mask accepted = usable & (twice_gap_rho >= 0.25 * squared) &
                          (residual <= 0x1p-51 * twice_gap_rho * yy) & (certified == 0);
    value = select(accepted, rho * top, value);
    certified = certified | accepted;
    if (!any_lane(certified == 0)) break;
    V next;
    if (step < kPlainSteps) {
      next = z;
    } else {
      T f{}, g{};
      if (step == kPlainSteps) {
        const T alpha = sqrt_of(max_of(T{}, frobenius - squared));
        const T beta = max_of(min_of(alpha, rho), 1e-3 * rho);
        centre = 0.5 * beta;
        inv_half_width = 1.0 / centre;
        sigma_1 = centre / (rho - centre);
        two_over_sigma_1 = 2.0 / sigma_1;
        sigma = sigma_1;
        f = sigma_1 * inv_half_width;
      } else {
        const T sigma_next = 1.0 / (two_over_sigma_1 - sigma);
        f = 2.0 * sigma_next * inv_half_width, g = sigma * sigma_next;
        sigma = sigma_next;
      }
      const Chunk c = V::spread(centre), fv = V::spread(f), gv = V::spread(g);
      for (int k = 0; k < kChunks; ++k) next.c[k] = fv * (z.c[k] - c * y.c[k]) - gv * previous.c[k];
    }
    previous = y;
    y = next;
  }
  return value;
}

void gamma_inverse_gram(const Matrix12& x, Matrix12& gram) {
  gamma_gram_lanes<double>(x.data(), gram.data());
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

[[gnu::target("avx2")]] void triangular_inverses_pair_wide(const Matrix6* const (&a)[2],
                                                           const Matrix6x3* const (&g)[2],
                                                           Matrix6* const (&r_inverse)[2],
                                                           Matrix6x3* const (&qt_g)[2]) {
  triangular_inverses_of<Pair>(a, g, r_inverse, qt_g);
}

[[gnu::target("avx2")]] void triangular_inverses_quad_wide(const Matrix6* const (&a)[4],
                                                           const Matrix6x3* const (&g)[4],
                                                           Matrix6* const (&r_inverse)[4],
                                                           Matrix6x3* const (&qt_g)[4]) {
  triangular_inverses_of<Quad>(a, g, r_inverse, qt_g);
}

}  // namespace

void triangular_inverses(const std::array<const Matrix6*, 2>& a,
                         const std::array<const Matrix6x3*, 2>& g,
                         const std::array<Matrix6*, 2>& r_inverse,
                         const std::array<Matrix6x3*, 2>& qt_g) {
  if (four_lanes()) {
    triangular_inverses_pair_wide({a[0], a[1]}, {g[0], g[1]}, {r_inverse[0], r_inverse[1]},
                                  {qt_g[0], qt_g[1]});
  } else {
    triangular_inverses_of<Pair>({a[0], a[1]}, {g[0], g[1]}, {r_inverse[0], r_inverse[1]},
                                 {qt_g[0], qt_g[1]});
  }
}

void triangular_inverses_quad(const std::array<const Matrix6*, 4>& a,
                              const std::array<const Matrix6x3*, 4>& g,
                              const std::array<Matrix6*, 4>& r_inverse,
                              const std::array<Matrix6x3*, 4>& qt_g) {
  if (four_lanes()) {
    triangular_inverses_quad_wide({a[0], a[1], a[2], a[3]}, {g[0], g[1], g[2], g[3]},
                                  {r_inverse[0], r_inverse[1], r_inverse[2], r_inverse[3]},
                                  {qt_g[0], qt_g[1], qt_g[2], qt_g[3]});
  } else {
    triangular_inverses({a[0], a[1]}, {g[0], g[1]}, {r_inverse[0], r_inverse[1]},
                        {qt_g[0], qt_g[1]});
    triangular_inverses({a[2], a[3]}, {g[2], g[3]}, {r_inverse[2], r_inverse[3]},
                        {qt_g[2], qt_g[3]});
  }
}

void sigma_min_from_inverses(const Matrix6& a_inverse, const Matrix6& b_inverse, double& a_sigma,
                             double& b_sigma) {
  double sigmas[2];
  sigma_min_of_inverses<6, Pair>({&a_inverse, &b_inverse}, sigmas);
  a_sigma = sigmas[0];
  b_sigma = sigmas[1];
}

namespace {

// Γ's structured Gram (gamma_inverse_gram) of X into `gram`. \return false, leaving
// `gram` zero, where X is not finite or too large for it (then gamma_sigma takes the
// dense path).
bool gamma_gram(const Matrix12& x, Matrix12& gram) {
  bool structured = x.allFinite();
  if (structured) {
    gamma_inverse_gram(x, gram);
    // Outside this range the dense path rescales X (sigma_min_of_inverse); the
    // identity blocks make the Gram's diagonal ≥ 1, so only a huge X gets there.
    structured = gram.diagonal().maxCoeff() <= 0x1p500;
  }
  if (!structured) gram.setZero();
  return structured;
}

// σ_min(Γ) from λ_max of gamma_gram's result, or by the dense path.
double gamma_sigma(bool structured, double norm_squared, const Matrix12& x) {
  if (structured) return norm_squared > 0.0 ? 1.0 / std::sqrt(norm_squared) : 0.0;
  return x.allFinite() ? sigma_min_of_inverse<12>(x) : 0.0;
}

// sigma_min_from_gamma_inverse of kLanes<T> matrices, one a lane.
template <typename T>
void sigma_min_of_gamma_inverses(const Matrix12* const (&xs)[kLanes<T>],
                                 double (&sigmas)[kLanes<T>]) {
  Matrix12 grams[kLanes<T>];
  Matrix12* gram_pointers[kLanes<T>];
  bool structured[kLanes<T>];
  for (int l = 0; l < kLanes<T>; ++l) {
    gram_pointers[l] = &grams[l];
    structured[l] = gamma_gram(*xs[l], grams[l]);
  }
  const Matrix12* packed[kLanes<T>];
  for (int l = 0; l < kLanes<T>; ++l) packed[l] = gram_pointers[l];
  T s[144];
  pack_lanes<12, T>(packed, s);
  decltype(T{} < T{}) certified;
  T value = certified_power_eigenvalue<PowerVector<T>>(s, certified);
  if (any_lane(certified == 0)) {
    T d[12], e[11];
    tridiagonalize<12>(s, d, e);
    value = select(certified, value, largest_tridiagonal_eigenvalue<12>(d, e));
  }
  for (int l = 0; l < kLanes<T>; ++l)
    sigmas[l] = gamma_sigma(structured[l], lane(value, l), *xs[l]);
}

}  // namespace

double sigma_min_from_gamma_inverse(const Matrix12& x) {
  double sigma[1];
  sigma_min_of_gamma_inverses<double>({&x}, sigma);
  return sigma[0];
}

void sigma_min_from_gamma_inverses(const Matrix12& x, const Matrix12& y, double& x_sigma,
                                   double& y_sigma) {
  double sigmas[2];
  sigma_min_of_gamma_inverses<Pair>({&x, &y}, sigmas);
  x_sigma = sigmas[0];
  y_sigma = sigmas[1];
}

namespace {

// sigma_min_of_three for kLanes<G> evaluations (G: the Γ lanes): their 6×6 problems
// kLanes<S> a vector of lane type S, their Γ one a lane, every Laguerre solve in one loop.
template <typename G, typename S>
[[gnu::always_inline]] inline void three_of(const Matrix6* const (&six_inverses)[2 * kLanes<G>],
                                            const Matrix12* const (&gamma_x)[kLanes<G>],
                                            double (&six_sigmas)[2 * kLanes<G>],
                                            double (&gamma_sigmas)[kLanes<G>]) {
  constexpr int L = kLanes<G>, W = kLanes<S>, kGroups = 2 * L / W;
  static_assert(kGroups * W == 2 * L, "the 6×6 problems fill whole vectors");
  // The Grams in lanes; a lane outside gram_of_inverse's unscaled range (or not
  // finite) is redone by gram_of_inverse itself, which then gives the same bits.
  int exponents[2 * L] = {};
  bool regular[2 * L];
  Laguerre<6, S> six[kGroups];
  for (int c = 0; c < kGroups; ++c) {
    const Matrix6* members[W];
    for (int l = 0; l < W; ++l) members[l] = six_inverses[W * c + l];
    S x[36], s[36];
    pack_lanes<6, S>(members, x);
    dense_gram<6, S>(x, s);
    auto below = s[0] <= 0x1p500;
    auto above = s[0] >= 0x1p-500;
    for (int i = 1; i < 6; ++i) {
      below = below & (s[7 * i] <= 0x1p500);
      above = above | (s[7 * i] >= 0x1p-500);
    }
    const auto plain = below & above;
    for (int l = 0; l < W; ++l) {
      regular[W * c + l] = true;
      if (mask_lane(plain, l)) continue;
      Matrix6 gram;
      regular[W * c + l] = gram_of_inverse<6>(*members[l], gram, exponents[W * c + l]);
      for (int k = 0; k < 36; ++k) set_lane(s[k], l, gram.data()[k]);
    }
    S d[6], e[5];
    tridiagonalize<6>(s, d, e);
    six[c] = Laguerre<6, S>(d, e);
  }
  // Γ: gamma_gram in lanes (its test, every diagonal entry ≤ 2⁵⁰⁰, also fails for a
  // non-finite X: each entry of X is squared into one), a failing lane zeroed.
  bool structured[L];
  G d[12], e[11];
  decltype(G{} < G{}) certified;
  G power;
  Laguerre<12, G> twelve;  // the tridiagonal path, for the lanes the power iteration leaves
  {
    G x[144], s[144];
    pack_lanes<12, G>(gamma_x, x);
    gamma_gram_lanes<G>(x, s);
    auto fits = s[0] <= 0x1p500;
    for (int i = 1; i < 12; ++i) fits = fits & (s[13 * i] <= 0x1p500);
    for (int l = 0; l < L; ++l) {
      structured[l] = mask_lane(fits, l);
      if (!structured[l]) {
        for (int k = 0; k < 144; ++k) set_lane(s[k], l, 0.0);
      }
    }
    power = certified_power_eigenvalue<PowerVector<G>>(s, certified);
    if (any_lane(certified == 0)) {
      tridiagonalize<12>(s, d, e);
      twelve = Laguerre<12, G>(d, e);
    }
  }
  bool running = true;
  while (running) {  // independent chains in one loop: they overlap
    running = false;
    for (int c = 0; c < kGroups; ++c) {
      if (!six[c].done()) six[c].step(), running = true;
    }
    if (!twelve.done()) twelve.step(), running = true;
  }
  for (int c = 0; c < kGroups; ++c) {
    const S norms_squared = six[c].value();
    for (int l = 0; l < W; ++l) {
      const int k = W * c + l;
      six_sigmas[k] =
          regular[k] ? sigma_from_norm_squared(lane(norms_squared, l), exponents[k]) : 0.0;
    }
  }
  for (int c = 0; c < L; ++c)
    gamma_sigmas[c] =
        gamma_sigma(structured[c], lane(select(certified, power, twelve.value()), c), *gamma_x[c]);
}

// The AVX2 builds of the kernels (see "Wider lanes" above); called only where
// four_lanes() holds.
[[gnu::target("avx2")]] void three_of_one_wide(const Matrix6* const (&six)[2],
                                               const Matrix12* const (&gamma_x)[1],
                                               double (&six_sigmas)[2], double (&gamma)[1]) {
  three_of<double, Pair>(six, gamma_x, six_sigmas, gamma);
}

[[gnu::target("avx2")]] void three_of_pair_wide(const Matrix6* const (&six)[4],
                                                const Matrix12* const (&gamma_x)[2],
                                                double (&six_sigmas)[4], double (&gamma)[2]) {
  three_of<Pair, Pair>(six, gamma_x, six_sigmas, gamma);
}

[[gnu::target("avx2")]] void three_of_quad_wide(const Matrix6* const (&six)[8],
                                                const Matrix12* const (&gamma_x)[4],
                                                double (&six_sigmas)[8], double (&gamma)[4]) {
  three_of<Quad, Quad>(six, gamma_x, six_sigmas, gamma);
}

}  // namespace

void sigma_min_of_three(const Matrix6& a_inverse, const Matrix6& b_inverse, const Matrix12& gamma_x,
                        double& a_sigma, double& b_sigma, double& gamma_sigma_out) {
  double six[2], gamma[1];
  if (four_lanes()) {
    three_of_one_wide({&a_inverse, &b_inverse}, {&gamma_x}, six, gamma);
  } else {
    three_of<double, Pair>({&a_inverse, &b_inverse}, {&gamma_x}, six, gamma);
  }
  a_sigma = six[0];
  b_sigma = six[1];
  gamma_sigma_out = gamma[0];
}

void sigma_min_of_three_pair(const std::array<const Matrix6*, 4>& six_inverses,
                             const std::array<const Matrix12*, 2>& gamma_x,
                             std::array<double, 4>& six_sigmas,
                             std::array<double, 2>& gamma_sigmas) {
  double six[4], gamma[2];
  const Matrix6* const six_in[4] = {six_inverses[0], six_inverses[1], six_inverses[2],
                                    six_inverses[3]};
  const Matrix12* const gamma_in[2] = {gamma_x[0], gamma_x[1]};
  if (four_lanes()) {
    three_of_pair_wide(six_in, gamma_in, six, gamma);
  } else {
    three_of<Pair, Pair>(six_in, gamma_in, six, gamma);
  }
  for (int k = 0; k < 4; ++k) six_sigmas[k] = six[k];
  for (int c = 0; c < 2; ++c) gamma_sigmas[c] = gamma[c];
}

void sigma_min_of_three_quad(const std::array<const Matrix6*, 8>& six_inverses,
                             const std::array<const Matrix12*, 4>& gamma_x,
                             std::array<double, 8>& six_sigmas,
                             std::array<double, 4>& gamma_sigmas) {
  if (!four_lanes()) {
    for (int h = 0; h < 2; ++h) {
      std::array<double, 4> six;
      std::array<double, 2> gamma;
      sigma_min_of_three_pair({six_inverses[4 * h], six_inverses[4 * h + 1],
                               six_inverses[4 * h + 2], six_inverses[4 * h + 3]},
                              {gamma_x[2 * h], gamma_x[2 * h + 1]}, six, gamma);
      for (int k = 0; k < 4; ++k) six_sigmas[4 * h + k] = six[k];
      for (int c = 0; c < 2; ++c) gamma_sigmas[2 * h + c] = gamma[c];
    }
    return;
  }
  double six[8], gamma[4];
  const Matrix6* six_in[8];
  for (int k = 0; k < 8; ++k) six_in[k] = six_inverses[k];
  three_of_quad_wide(six_in, {gamma_x[0], gamma_x[1], gamma_x[2], gamma_x[3]}, six, gamma);
  for (int k = 0; k < 8; ++k) six_sigmas[k] = six[k];
  for (int c = 0; c < 4; ++c) gamma_sigmas[c] = gamma[c];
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

double certified_largest_eigenvalue(const Matrix12& symmetric, bool& certified) {
  const Matrix12 s = symmetric.selfadjointView<Eigen::Lower>();
  return certified_power_eigenvalue<RowVector>(s.data(), certified);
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
