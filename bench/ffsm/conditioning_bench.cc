// One full conditioning evaluation (FK, J_nu_e, Jv_bar, J⊕, Γ and the three σ_min)
// through ffsm's own kinematics and through MuJoCo's routines (mj_kinematics,
// mj_comPos, mj_jacSite, mj_jacSubtreeCom), in one binary. Γ is assembled by the
// same code for both; the σ_min step is either the fast method of sigma_min.h or
// a plain Eigen::JacobiSVD, so the four combinations separate kinematics from
// linear algebra. The headline ratio: MujocoJacobiSvd / OursFastSigma.
//
// Baseline6* rows run today's code frozen: the fixed-six-joint pipeline as it was
// before the chain length became a model parameter (fixed6_baseline.h) with the σ_min
// kernels as they were before the n = 6 fast path (fixed6_sigma_min.cc), on the same
// configurations. OursFastSigma / Baseline6FastSigma is the speed of the new n = 6
// path against today's; the fixture refuses to run unless both give the same σ_min to
// 1e-12 (absolute; see check_against_baseline) at every configuration. Seven-joint rows (Ours7...)
// time the same pipeline on the default arm with one more hinge (the QR path of conditioning.h).
#include <benchmark/benchmark.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "bench/ffsm/fixed6_baseline.h"
#include "src/common/angles.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/free_flyer.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/ffsm/sigma_map.h"

namespace proofline::ffsm {
namespace {

constexpr int kConfigurations = 1024;

struct Fixture {
  Fixture()
      : mj_model(compile_default_mjcf()),
        mj_data(mj_makeData(mj_model.get())),
        model(model_from_mujoco(*mj_model, kDefaultFrame, "default")),
        site(mj_name2id(mj_model.get(), mjOBJ_SITE, kDefaultFrame)),
        base_body(mj_name2id(mj_model.get(), mjOBJ_BODY, model.base_name.c_str())),
        jacp(3 * mj_model->nv),
        jacr(3 * mj_model->nv) {
    std::mt19937 engine(1);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int k = 0; k < kConfigurations; ++k) {
      JointVector q(6);
      for (int i = 0; i < 6; ++i) q[i] = angle(engine);
      configurations.push_back(q);
      configurations6.push_back(fixed6::Vector6j(q));
    }
    model6 = fixed6::to_fixed6(model);
    check_against_baseline();
  }

  // The new code must give today's numbers: every configuration's three σ_min agree
  // with the frozen baseline's to 1e-12, or the benchmark refuses to run. Absolute, not
  // relative: both are backward stable, so they agree to O(ε·‖A‖) (‖A‖ ≈ 1 here), and a
  // σ_min far below ‖A‖ differs by more than 1e-12 of itself between any two such
  // methods (FMA contraction alone moves some of these postures by 1e-12 relative).
  void check_against_baseline() {
    Data data;
    fixed6::Data6 data6;
    double worst_absolute = 0.0, worst_relative = 0.0;
    for (int k = 0; k < kConfigurations; ++k) {
      const SigmaMinima ours = evaluate_sigma_min(model, data, Pose::identity(), configurations[k]);
      const fixed6::Minima old =
          fixed6::evaluate_sigma_min(model6, data6, Pose::identity(), configurations6[k]);
      for (const auto& [a, b] : {std::pair{ours.J, old.J}, std::pair{ours.J_plus, old.J_plus},
                                 std::pair{ours.gamma, old.gamma}}) {
        worst_absolute = std::max(worst_absolute, std::abs(a - b));
        worst_relative = std::max(worst_relative, std::abs(a - b) / std::max(std::abs(b), 1e-300));
      }
    }
    std::fprintf(stderr,
                 "largest difference from the baseline's sigma_min: %.3g absolute, %.3g relative\n",
                 worst_absolute, worst_relative);
    if (!(worst_absolute <= 1e-12)) std::abort();
  }

  // MuJoCo's kinematics, converted into the fields Γ's assembly reads.
  void mujoco_pipeline(const JointVector& q, Data& data) {
    mjData* d = mj_data.get();
    d->qpos[0] = d->qpos[1] = d->qpos[2] = 0.0;
    d->qpos[3] = 1.0;
    d->qpos[4] = d->qpos[5] = d->qpos[6] = 0.0;
    for (int i = 0; i < 6; ++i) d->qpos[7 + i] = q[i];
    mj_kinematics(mj_model.get(), d);
    mj_comPos(mj_model.get(), d);
    mj_jacSite(mj_model.get(), d, jacp.data(), jacr.data(), site);
    const int nv = mj_model->nv;
    Pose frame;
    for (int r = 0; r < 3; ++r) {
      frame.translation[r] = d->site_xpos[3 * site + r];
      for (int c = 0; c < 3; ++c) frame.rotation(r, c) = d->site_xmat[9 * site + 3 * r + c];
    }
    ArmJacobian world(6, 6);
    data.Jv_bar.resize(3, 6);
    for (int r = 0; r < 3; ++r) {
      for (int i = 0; i < 6; ++i) {
        world(r, i) = jacp[r * nv + 6 + i];
        world(3 + r, i) = jacr[r * nv + 6 + i];
      }
    }
    mj_jacSubtreeCom(mj_model.get(), d, jacp.data(), base_body);
    for (int r = 0; r < 3; ++r) {
      for (int i = 0; i < 6; ++i) data.Jv_bar(r, i) = jacp[r * nv + 6 + i];  // R_tb = I
    }
    data.base_pose = Pose::identity();
    data.frame_pose = frame;
    data.com = Vector3(d->subtree_com[3 * base_body], d->subtree_com[3 * base_body + 1],
                       d->subtree_com[3 * base_body + 2]);
    const Matrix3 r_et = frame.rotation.transpose();
    data.J.topRows<3>() = r_et * world.topRows<3>();
    data.J.bottomRows<3>() = r_et * world.bottomRows<3>();
    data.J_plus = data.J;
    data.J_plus.topRows<3>() -= r_et * data.Jv_bar;  // R_eb with R_tb = I
  }

  void ours_pipeline(const JointVector& q, Data& data) {
    forward_kinematics(model, data, Pose::identity(), q);
    center_of_mass(model, data);
    com_jacobian(model, data);
    circumcentroidal_jacobian(model, data);
  }

  MjModelPtr mj_model;
  MjDataPtr mj_data;
  Model model;
  int site;
  int base_body;
  std::vector<mjtNum> jacp, jacr;
  std::vector<JointVector> configurations;
  std::vector<fixed6::Vector6j> configurations6;
  fixed6::Model6 model6;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

SigmaMinima jacobi_sigma_min(const Model& model, Data& data) {
  gamma(model, data);
  SigmaMinima s;
  s.J = Eigen::JacobiSVD<Matrix6>(Matrix6(data.J)).singularValues()(5);
  s.J_plus = Eigen::JacobiSVD<Matrix6>(Matrix6(data.J_plus)).singularValues()(5);
  s.gamma = Eigen::JacobiSVD<Matrix12>(Matrix12(data.gamma)).singularValues()(11);
  return s;
}

SigmaMinima fast_sigma_min(const Model& model, Data& data) {
  SigmaMinima s;
  s.J = sigma_min(Matrix6(data.J));
  s.J_plus = sigma_min(Matrix6(data.J_plus));
  gamma_inverse(model, data);
  s.gamma = sigma_min_from_inverse(data.gamma_inv);
  return s;
}

// kWide: as MapMillionCells.
template <bool kWide>
void OursFastSigma(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  size_t k = 0;
  set_four_lanes(kWide);
  for (auto _ : state) {
    const SigmaMinima s = evaluate_sigma_min(f.model, data, Pose::identity(),
                                             f.configurations[k++ % kConfigurations]);
    benchmark::DoNotOptimize(s);
  }
  set_four_lanes(true);
}

void OursJacobiSvd(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  size_t k = 0;
  for (auto _ : state) {
    f.ours_pipeline(f.configurations[k++ % kConfigurations], data);
    const SigmaMinima s = jacobi_sigma_min(f.model, data);
    benchmark::DoNotOptimize(s);
  }
}

void MujocoFastSigma(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  size_t k = 0;
  for (auto _ : state) {
    f.mujoco_pipeline(f.configurations[k++ % kConfigurations], data);
    const SigmaMinima s = fast_sigma_min(f.model, data);
    benchmark::DoNotOptimize(s);
  }
}

void MujocoJacobiSvd(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  size_t k = 0;
  for (auto _ : state) {
    f.mujoco_pipeline(f.configurations[k++ % kConfigurations], data);
    const SigmaMinima s = jacobi_sigma_min(f.model, data);
    benchmark::DoNotOptimize(s);
  }
}

// Kinematics alone (no σ): where the two pipelines differ.
void OursKinematicsOnly(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  size_t k = 0;
  for (auto _ : state) {
    f.ours_pipeline(f.configurations[k++ % kConfigurations], data);
    benchmark::DoNotOptimize(data.J_plus);
  }
}

void MujocoKinematicsOnly(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  size_t k = 0;
  for (auto _ : state) {
    f.mujoco_pipeline(f.configurations[k++ % kConfigurations], data);
    benchmark::DoNotOptimize(data.J_plus);
  }
}

// The σ_min steps alone, on the matrices of one configuration.
template <bool kBaseline>
void SigmaMinSixBySix(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  f.ours_pipeline(f.configurations[0], data);
  Matrix6 j = Matrix6(data.J_plus);
  for (auto _ : state) {
    if constexpr (kBaseline) {
      benchmark::DoNotOptimize(fixed6::sigma_min(j));
    } else {
      benchmark::DoNotOptimize(sigma_min(j));
    }
    j(0, 0) += 1e-12;
  }
}

// Γ's σ_min from its closed-form inverse (identity base: R_tb = I, the structured
// shape sigma_min_from_gamma_inverse needs), new kernel and the frozen one.
template <bool kBaseline>
void SigmaMinGammaFromInverse(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  f.ours_pipeline(f.configurations[0], data);
  gamma_inverse(f.model, data);
  Matrix12 inverse = data.gamma_inv;
  for (auto _ : state) {
    if constexpr (kBaseline) {
      benchmark::DoNotOptimize(fixed6::sigma_min_from_inverse(inverse));
    } else {
      benchmark::DoNotOptimize(sigma_min_from_gamma_inverse(inverse));
    }
    inverse(6, 6) += 1e-12;
  }
}

// Two Γ at once, one a SIMD lane (what the map does for two neighbouring cells): the
// time is for the pair.
void SigmaMinGammaFromInversePair(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  f.ours_pipeline(f.configurations[0], data);
  gamma_inverse(f.model, data);
  Matrix12 x = data.gamma_inv, y = data.gamma_inv;
  x.block<3, 3>(0, 0).setIdentity();
  y.block<3, 3>(0, 0).setIdentity();
  y(6, 6) += 0.1;
  for (auto _ : state) {
    double sx = 0.0, sy = 0.0;
    sigma_min_from_gamma_inverses(x, y, sx, sy);
    benchmark::DoNotOptimize(sx);
    benchmark::DoNotOptimize(sy);
    x(6, 6) += 1e-12;
  }
}

// σ_min of two 6×6 from their inverses, one a lane: the time is for both.
void SigmaMinSixFromInversesPair(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  f.ours_pipeline(f.configurations[0], data);
  Matrix6 a, b;
  invert(Matrix6(data.J), a);
  invert(Matrix6(data.J_plus), b);
  for (auto _ : state) {
    double sa = 0.0, sb = 0.0;
    sigma_min_from_inverses(a, b, sa, sb);
    benchmark::DoNotOptimize(sa);
    benchmark::DoNotOptimize(sb);
    a(0, 0) += 1e-12;
  }
}

void Baseline6FastSigma(benchmark::State& state) {
  Fixture& f = fixture();
  fixed6::Data6 data;
  size_t k = 0;
  for (auto _ : state) {
    const fixed6::Minima s = fixed6::evaluate_sigma_min(f.model6, data, Pose::identity(),
                                                        f.configurations6[k++ % kConfigurations]);
    benchmark::DoNotOptimize(s);
  }
}

void Baseline6JacobiSvd(benchmark::State& state) {
  Fixture& f = fixture();
  fixed6::Data6 data;
  size_t k = 0;
  for (auto _ : state) {
    const fixed6::Minima s = fixed6::evaluate_svd(f.model6, data, Pose::identity(),
                                                  f.configurations6[k++ % kConfigurations]);
    benchmark::DoNotOptimize(s);
  }
}

// The whole `ffsm conditioning` evaluation (every spectrum, H and J*), new code.
void OursFullConditioning(benchmark::State& state) {
  Fixture& f = fixture();
  Data data;
  size_t k = 0;
  for (auto _ : state) {
    const Conditioning c = evaluate_conditioning(f.model, data, Pose::identity(),
                                                 f.configurations[k++ % kConfigurations]);
    benchmark::DoNotOptimize(c);
  }
}

// A seven-joint chain: the default arm with a hinge about the camera axis inserted
// before the frame (the thin-SVD path of conditioning.h).
void Ours7FastSigma(benchmark::State& state) {
  Fixture& f = fixture();
  Model seven = f.model;
  seven.joint_placement.push_back(seven.frame_placement);
  seven.joint_axis.push_back(Vector3::UnitX());
  seven.link.push_back(LinkInertia{0.1, Vector3::Zero(), 1e-4 * Matrix3::Identity()});
  seven.joint_names.push_back("extra");
  seven.frame_placement = Pose::identity();
  Data data;
  size_t k = 0;
  JointVector q(7);
  for (auto _ : state) {
    q.head(6) = f.configurations[k++ % kConfigurations];
    q[6] = 0.3;
    const SigmaMinima s = evaluate_sigma_min(seven, data, Pose::identity(), q);
    benchmark::DoNotOptimize(s);
  }
}

// `ffsm map` at 10⁶ cells (1000 × 1000, joints 3 and 5, two threads): the library's
// compute_sigma_map against the same grid, row split and thread count run through
// today's frozen path (fixed6::evaluate_sigma_min). Wall time.
constexpr int kMapResolution = 1000;
constexpr unsigned kMapThreads = 2;

JointVector map_posture() {
  JointVector q(6);
  q << 0.4, -1.1, 0.7, -0.7, 1.2, 0.3;
  return q;
}

// The map must give today's numbers too: every 7th cell (143 000 of them, every row
// and column) against the frozen path at the same posture, to 1e-12 absolute, or the
// benchmark aborts.
void check_map_against_baseline(const Fixture& f, const SigmaMap& map) {
  fixed6::Data6 data;
  double worst = 0.0;
  for (size_t k = 0; k < map.cells.size(); k += 7) {
    const int i = static_cast<int>(k % kMapResolution), j = static_cast<int>(k / kMapResolution);
    fixed6::Vector6j x = fixed6::Vector6j(map_posture());
    x[2] = map_cell_centre(i, kMapResolution);
    x[4] = map_cell_centre(j, kMapResolution);
    const fixed6::Minima old = fixed6::evaluate_sigma_min(f.model6, data, Pose::identity(), x);
    const SigmaMinima& cell = map.cells[k];
    worst = std::max({worst, std::abs(cell.J - old.J), std::abs(cell.J_plus - old.J_plus),
                      std::abs(cell.gamma - old.gamma)});
  }
  std::fprintf(stderr, "largest difference of the map from the baseline's cells: %.3g absolute\n",
               worst);
  if (!(worst <= 1e-12)) std::abort();
}

// `wide`: with the AVX2 kernels where the CPU has them (sigma_min.h four_lanes), or the
// SSE2 build of the same code.
template <bool kWide>
void MapMillionCells(benchmark::State& state) {
  Fixture& f = fixture();
  SigmaMapRequest request;
  request.axis_i = 2;
  request.axis_j = 4;
  request.resolution = kMapResolution;
  request.threads = kMapThreads;
  set_four_lanes(kWide);
  bool checked = false;
  for (auto _ : state) {
    const SigmaMap map = compute_sigma_map(f.model, map_posture(), request);
    benchmark::DoNotOptimize(map.cells.data());
    if (!checked) {
      state.PauseTiming();
      check_map_against_baseline(f, map);
      checked = true;
      state.ResumeTiming();
    }
  }
  set_four_lanes(true);
}

void Baseline6MapMillionCells(benchmark::State& state) {
  Fixture& f = fixture();
  const fixed6::Vector6j q = fixed6::Vector6j(map_posture());
  std::vector<fixed6::Minima> cells(static_cast<size_t>(kMapResolution) * kMapResolution);
  for (auto _ : state) {
    auto rows = [&](unsigned t) {
      fixed6::Data6 data;
      fixed6::Vector6j x = q;
      for (int j = static_cast<int>(t); j < kMapResolution; j += kMapThreads) {
        x[4] = map_cell_centre(j, kMapResolution);
        for (int i = 0; i < kMapResolution; ++i) {
          x[2] = map_cell_centre(i, kMapResolution);
          cells[static_cast<size_t>(j) * kMapResolution + i] =
              fixed6::evaluate_sigma_min(f.model6, data, Pose::identity(), x);
        }
      }
    };
    std::thread second(rows, 1u);
    rows(0);
    second.join();
    benchmark::DoNotOptimize(cells.data());
  }
}

BENCHMARK(OursFastSigma<true>)->Name("OursFastSigma");
BENCHMARK(OursFastSigma<false>)->Name("OursFastSigmaSse2");
BENCHMARK(Baseline6FastSigma);
BENCHMARK(Baseline6JacobiSvd);
BENCHMARK(OursFullConditioning);
BENCHMARK(Ours7FastSigma);
BENCHMARK(MujocoJacobiSvd);
BENCHMARK(MujocoFastSigma);
BENCHMARK(OursJacobiSvd);
BENCHMARK(OursKinematicsOnly);
BENCHMARK(MujocoKinematicsOnly);
BENCHMARK(MapMillionCells<true>)
    ->Name("MapMillionCells")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(MapMillionCells<false>)
    ->Name("MapMillionCellsSse2")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(Baseline6MapMillionCells)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(SigmaMinSixBySix<false>)->Name("SigmaMinSixBySix");
BENCHMARK(SigmaMinSixBySix<true>)->Name("Baseline6SigmaMinSixBySix");
BENCHMARK(SigmaMinGammaFromInverse<false>)->Name("SigmaMinGammaFromInverse");
BENCHMARK(SigmaMinGammaFromInverse<true>)->Name("Baseline6SigmaMinGammaFromInverse");
BENCHMARK(SigmaMinGammaFromInversePair);
BENCHMARK(SigmaMinSixFromInversesPair);

}  // namespace
}  // namespace proofline::ffsm

BENCHMARK_MAIN();
