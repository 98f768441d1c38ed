// Kinematics benchmarks, one binary and one run (issue 3 targets, 2-core VM):
//   generated FK + Jacobian (flange) <= 200 ns and >= 8x faster than KDL FK + Jacobian;
//   Cholesky null-space projector >= 10x faster than a fixed-size JacobiSVD one.
// And eq. 3's projector before (constant λ = 0.2) and after (σ_min by Jacobi sweeps, damped only
// below ε), as N and as the N·v the controller calls, medians from the same run.
// A reporter keeps each benchmark's median (or its single run) and the ratios print at the end.
#include <benchmark/benchmark.h>

#include <Eigen/SVD>
#include <cstdio>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "firmware/arm/damped_pinv.hpp"
#include "generated/panda_kinematics.hpp"
#include "tests/kin/kdl_oracle.hpp"
#include "tests/kin/kin_test_util.hpp"

namespace {

namespace pk = harmoni::gen::panda;
constexpr int kPool = 1024;
constexpr double kLambda = 0.2;

const std::vector<pk::JointVector>& configs() {
  static const std::vector<pk::JointVector> pool = [] {
    std::mt19937_64 rng(41);
    std::vector<pk::JointVector> v;
    for (int i = 0; i < kPool; ++i) {
      v.push_back(harmoni::test::random_config<7>(rng, pk::kJointLower_rad, pk::kJointUpper_rad));
    }
    return v;
  }();
  return pool;
}

const std::vector<pk::Jacobian>& jacobians() {
  static const std::vector<pk::Jacobian> pool = [] {
    std::vector<pk::Jacobian> v;
    for (const auto& q : configs()) {
      pk::Pose p;
      pk::Jacobian J;
      pk::pose_jacobian_flange(q, p, J);
      v.push_back(J);
    }
    return v;
  }();
  return pool;
}

void BM_GeneratedFkJacFlange(benchmark::State& state) {
  pk::Pose pose;
  pk::Jacobian J;
  std::size_t i = 0;
  for (auto _ : state) {
    pk::pose_jacobian_flange(configs()[i++ % kPool], pose, J);
    benchmark::DoNotOptimize(pose);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_GeneratedFkJacFlange);

// For information: all 10 frames and both Jacobians (flange and TCP).
void BM_GeneratedComputeAll(benchmark::State& state) {
  pk::Kinematics k;
  std::size_t i = 0;
  for (auto _ : state) {
    pk::compute(configs()[i++ % kPool], k);
    benchmark::DoNotOptimize(k);
  }
}
BENCHMARK(BM_GeneratedComputeAll);

void BM_KdlFkJacFlange(benchmark::State& state) {
  KDL::Chain chain;
  std::string err;
  if (!harmoni::test::kdl_chain_from_urdf(HARMONI_SOURCE_DIR "/host/codegen/panda.urdf",
                                          "panda_link0", "panda_link8", chain, err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  std::vector<KDL::JntArray> qs;
  for (const auto& q : configs()) {
    KDL::JntArray a(7);
    for (int j = 0; j < 7; ++j) a(j) = q(j);
    qs.push_back(a);
  }
  KDL::Frame f;
  KDL::Jacobian J(7);
  std::size_t i = 0;
  for (auto _ : state) {
    const KDL::JntArray& q = qs[i++ % kPool];
    fk.JntToCart(q, f);
    jac.JntToJac(q, J);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK(BM_KdlFkJacFlange);

void BM_ProjectorCholesky(benchmark::State& state) {
  harmoni::arm::Matrix7d N;
  std::size_t i = 0;
  for (auto _ : state) {
    harmoni::arm::nullspace_projector(jacobians()[i++ % kPool], kLambda, N);
    benchmark::DoNotOptimize(N);
  }
}
BENCHMARK(BM_ProjectorCholesky);

// The damping only near singularities: σ_min of J by Jacobi sweeps on J·Jᵀ, then λ(σ_min).
void BM_ProjectorSingularityDamped(benchmark::State& state) {
  harmoni::arm::Matrix7d N;
  const harmoni::arm::NullspaceDamping damping;
  std::size_t i = 0;
  for (auto _ : state) {
    harmoni::arm::nullspace_projector(jacobians()[i++ % kPool], damping, N);
    benchmark::DoNotOptimize(N);
  }
}
BENCHMARK(BM_ProjectorSingularityDamped);

// What the controller calls every frame (eq. 3): N·v, before and after.
void BM_ProjectNullspaceConstantLambda(benchmark::State& state) {
  harmoni::arm::Vector7d v = harmoni::arm::Vector7d::LinSpaced(-1.0, 1.0);
  harmoni::arm::Vector7d tau;
  std::size_t i = 0;
  for (auto _ : state) {
    harmoni::arm::project_nullspace(jacobians()[i++ % kPool], kLambda, v, tau);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_ProjectNullspaceConstantLambda);

void BM_ProjectNullspaceSingularityDamped(benchmark::State& state) {
  harmoni::arm::Vector7d v = harmoni::arm::Vector7d::LinSpaced(-1.0, 1.0);
  harmoni::arm::Vector7d tau;
  const harmoni::arm::NullspaceDamping damping;
  std::size_t i = 0;
  for (auto _ : state) {
    harmoni::arm::project_nullspace(jacobians()[i++ % kPool], damping, v, tau);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_ProjectNullspaceSingularityDamped);

void BM_SmallestSingularValueJacobi(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(harmoni::arm::smallest_singular_value(jacobians()[i++ % kPool]));
  }
}
BENCHMARK(BM_SmallestSingularValueJacobi);

// The franka_ros formulation on fixed-size types: N = I − Jᵀ·(Jᵀ)⁺ with the damped SVD of Jᵀ.
void BM_ProjectorJacobiSvd(benchmark::State& state) {
  harmoni::arm::Matrix7d N;
  std::size_t i = 0;
  for (auto _ : state) {
    const pk::Jacobian& J = jacobians()[i++ % kPool];
    const Eigen::Matrix<double, 7, 6> Jt = J.transpose();
    Eigen::JacobiSVD<Eigen::Matrix<double, 7, 6>> svd(Jt,
                                                      Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix<double, 6, 1> s = svd.singularValues();
    for (int k = 0; k < 6; ++k) s(k) = s(k) / (s(k) * s(k) + kLambda * kLambda);
    N = harmoni::arm::Matrix7d::Identity() -
        Jt * (svd.matrixV() * s.asDiagonal() * svd.matrixU().leftCols<6>().transpose());
    benchmark::DoNotOptimize(N);
  }
}
BENCHMARK(BM_ProjectorJacobiSvd);

// Console output as usual, plus each benchmark's median CPU time per iteration in ns (CPU time,
// not wall time, so other load on a shared 2-core VM does not count against either side).
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> median_ns;

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.run_name.function_name;
      const double ns = r.GetAdjustedCPUTime() *
                        benchmark::GetTimeUnitMultiplier(benchmark::kNanosecond) /
                        benchmark::GetTimeUnitMultiplier(r.time_unit);
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") median_ns[name] = ns;
      } else if (median_ns.find(name) == median_ns.end() || !saw_aggregate_) {
        single_[name].push_back(ns);
      }
      if (r.run_type == Run::RT_Aggregate) saw_aggregate_ = true;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    for (auto& [name, v] : single_) {
      if (median_ns.count(name)) continue;
      std::sort(v.begin(), v.end());
      median_ns[name] = v[v.size() / 2];
    }
  }

 private:
  std::map<std::string, std::vector<double>> single_;
  bool saw_aggregate_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  // Five repetitions unless told otherwise: the ratios use medians.
  std::vector<char*> args(argv, argv + argc);
  bool has_reps = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).rfind("--benchmark_repetitions", 0) == 0) has_reps = true;
  }
  static char reps[] = "--benchmark_repetitions=5";
  if (!has_reps) args.push_back(reps);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  auto get = [&](const char* name) {
    const auto it = reporter.median_ns.find(name);
    return it == reporter.median_ns.end() ? 0.0 : it->second;
  };
  const double gen = get("BM_GeneratedFkJacFlange"), kdl = get("BM_KdlFkJacFlange");
  const double chol = get("BM_ProjectorCholesky"), svd = get("BM_ProjectorJacobiSvd");
  std::printf(
      "\nmedian CPU time (ns): generated FK+J %.1f, KDL FK+J %.1f, Cholesky projector %.1f, "
      "JacobiSVD projector %.1f\n",
      gen, kdl, chol, svd);
  if (gen > 0 && kdl > 0) {
    std::printf("ratio KDL / generated FK+J:        %6.2fx (target >= 8x; generated %s 200 ns)\n",
                kdl / gen, gen <= 200.0 ? "<=" : ">");
  }
  if (chol > 0 && svd > 0) {
    std::printf("ratio JacobiSVD / Cholesky projector: %6.2fx (target >= 10x)\n", svd / chol);
  }
  const double n_damped = get("BM_ProjectorSingularityDamped");
  const double nv_const = get("BM_ProjectNullspaceConstantLambda");
  const double nv_damped = get("BM_ProjectNullspaceSingularityDamped");
  const double sigma = get("BM_SmallestSingularValueJacobi");
  std::printf(
      "eq. 3 projector, constant lambda -> damped near singularities (ns): N %.1f -> %.1f, "
      "N*v %.1f -> %.1f; sigma_min by Jacobi %.1f\n",
      chol, n_damped, nv_const, nv_damped, sigma);
  if (svd > 0 && n_damped > 0) {
    std::printf("ratio JacobiSVD / damped projector:   %6.2fx\n", svd / n_damped);
  }
  return 0;
}
