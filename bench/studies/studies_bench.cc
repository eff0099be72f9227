// Speed of the studies' building blocks, each beside its baseline in this binary:
//   targets (issue 3): closed-form IK ≤ 2 µs per pose (all 8 branches), numerical IK
//   ≤ 50 µs median, a full five-point α study on both legs ≤ 1 ms.
// Baselines: one forward_kinematics + LOCAL Jacobian (the unit of work of one
// numerical IK iteration) and one evaluate_sigma_min (one point of a leg).
// Success rates are counters: the fraction of random reachable poses (FK of random
// q) that the solver reaches to 1e-10.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "src/ffsm/conditioning.h"
#include "src/ffsm/ik.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/ffsm/studies.h"
#include "src/ffsm/ur_ik.h"

namespace {

namespace ff = proofline::ffsm;
constexpr double kPi = 3.14159265358979323846;
constexpr int kPoses = 1024;

struct Fixture {
  ff::Model model = ff::load_default_model();
  ff::UrGeometry geometry = ff::ur_geometry_from_model(model).geometry;
  std::vector<ff::JointVector> q;
  std::vector<ff::Pose> poses;
  Fixture() {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    ff::Data data;
    for (int i = 0; i < kPoses; ++i) {
      ff::JointVector x(6);
      for (int j = 0; j < 6; ++j) x[j] = angle(rng);
      ff::forward_kinematics(model, data, ff::Pose::identity(), x);
      q.push_back(x);
      poses.push_back(data.frame_pose);
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

bool reaches(const ff::Model& model, ff::Data& data, const ff::JointVector& q,
             const ff::Pose& target) {
  ff::forward_kinematics(model, data, ff::Pose::identity(), q);
  return (data.frame_pose.translation - target.translation).cwiseAbs().maxCoeff() <= 1e-10 &&
         (data.frame_pose.rotation - target.rotation).cwiseAbs().maxCoeff() <= 1e-10;
}

void BM_BaselineForwardKinematicsAndJacobian(benchmark::State& state) {
  const Fixture& f = fixture();
  ff::Data data;
  std::size_t i = 0;
  for (auto _ : state) {
    ff::forward_kinematics(f.model, data, ff::Pose::identity(), f.q[i++ % kPoses]);
    benchmark::DoNotOptimize(ff::frame_jacobian(f.model, data, ff::ReferenceFrame::LOCAL));
  }
}
BENCHMARK(BM_BaselineForwardKinematicsAndJacobian);

void BM_UrIkClosedFormAllBranches(benchmark::State& state) {
  const Fixture& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ff::ur_inverse(f.geometry, f.poses[i++ % kPoses]));
  ff::Data data;
  int reached = 0;
  for (int k = 0; k < kPoses; ++k) {
    bool any = false;
    for (const ff::UrIkSolution& s : ff::ur_inverse(f.geometry, f.poses[k])) {
      any = any || (s.valid && reaches(f.model, data, s.q, f.poses[k]));
    }
    reached += any ? 1 : 0;
  }
  state.counters["success_rate"] = static_cast<double>(reached) / kPoses;
}
BENCHMARK(BM_UrIkClosedFormAllBranches);

// Seeds: argument 0 = the generating q perturbed by N(0, 0.1 rad) per joint (a
// tracking solve), 1 = default_posture() for every pose (a cold solve).
void BM_IkNumerical(benchmark::State& state) {
  const Fixture& f = fixture();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<ff::JointVector> seeds;
  for (int k = 0; k < kPoses; ++k) {
    ff::JointVector seed = f.q[k];
    for (int j = 0; j < seed.size(); ++j) seed[j] += noise(rng);
    seeds.push_back(state.range(0) == 0 ? seed : ff::default_posture());
  }
  ff::Data data;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kPoses;
    benchmark::DoNotOptimize(ff::solve_ik(f.model, data, f.poses[k], seeds[k]));
  }
  int reached = 0;
  for (int k = 0; k < kPoses; ++k) {
    const ff::IkSummary s = ff::solve_ik(f.model, data, f.poses[k], seeds[k]);
    reached += s.converged && reaches(f.model, data, s.q, f.poses[k]) ? 1 : 0;
  }
  state.counters["success_rate"] = static_cast<double>(reached) / kPoses;
}
BENCHMARK(BM_IkNumerical)->Arg(0)->Arg(1)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_BaselineSigmaMinOnePoint(benchmark::State& state) {
  const Fixture& f = fixture();
  ff::Data data;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ff::evaluate_sigma_min(f.model, data, ff::Pose::identity(), ff::default_posture()));
  }
}
BENCHMARK(BM_BaselineSigmaMinOnePoint);

void BM_FivePointStudyBothLegs(benchmark::State& state) {
  const Fixture& f = fixture();
  ff::FixedBendParameters bend;
  ff::FixedStandoffParameters standoff;
  standoff.standoff = ff::standoff_of(f.model, standoff.reference);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ff::fixed_bend_leg(f.model, bend));
    benchmark::DoNotOptimize(ff::fixed_standoff_leg(f.model, standoff));
  }
}
BENCHMARK(BM_FivePointStudyBothLegs)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
