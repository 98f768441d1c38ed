// The Cholesky-based pseudo-inverse and null-space projector (eq. 3) against a reference built
// from Eigen's JacobiSVD with the damped singular values σ/(σ² + λ²) of franka_ros; the smallest
// singular value by Jacobi sweeps against JacobiSVD's; the task-space leak of the projector with
// a constant λ and with damping only near singularities.
#include "firmware/arm/damped_pinv.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "generated/panda_kinematics.hpp"
#include "tests/kin/kin_test_util.hpp"

namespace harmoni {
namespace {

using arm::Jacobian6x7;
using arm::Matrix7d;
using arm::NullspaceDamping;
using arm::Vector7d;

// (Jᵀ)⁺ with damping, from the SVD of Jᵀ = U·Σ·Vᵀ: V·diag(σ/(σ² + λ²))·Uᵀ.
Jacobian6x7 svd_damped_pinv_of_transpose(const Jacobian6x7& J, double lambda) {
  const Eigen::Matrix<double, 7, 6> Jt = J.transpose();
  Eigen::JacobiSVD<Eigen::Matrix<double, 7, 6>> svd(Jt, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, 6, 1> s = svd.singularValues();
  for (int i = 0; i < 6; ++i) s(i) = s(i) / (s(i) * s(i) + lambda * lambda);
  return svd.matrixV() * s.asDiagonal() * svd.matrixU().leftCols<6>().transpose();
}

Matrix7d svd_projector(const Jacobian6x7& J, double lambda) {
  return Matrix7d::Identity() - J.transpose() * svd_damped_pinv_of_transpose(J, lambda);
}

// Panda Jacobians at random configurations, and random dense matrices.
Jacobian6x7 sample_jacobian(std::mt19937_64& rng, int n) {
  if (n % 2 == 0) {
    gen::panda::Kinematics k;
    gen::panda::compute(
        test::random_config<7>(rng, gen::panda::kJointLower_rad, gen::panda::kJointUpper_rad), k);
    return k.jacobian(n % 4 == 0 ? gen::panda::Tip::kFlange : gen::panda::Tip::kTcp);
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Jacobian6x7 J;
  for (int i = 0; i < 42; ++i) J.data()[i] = u(rng);
  return J;
}

TEST(DampedPinv, MatchesDampedSvdReference) {
  std::mt19937_64 rng(21);
  double worst_pinv = 0.0, worst_n = 0.0;
  for (int n = 0; n < 4000 / test::kSampleScale; ++n) {
    const Jacobian6x7 J = sample_jacobian(rng, n);
    for (double lambda : {0.2, 0.05, 1.0}) {
      Jacobian6x7 P;
      Matrix7d N;
      ASSERT_TRUE(arm::damped_pinv_of_transpose(J, lambda, P));
      ASSERT_TRUE(arm::nullspace_projector(J, lambda, N));
      worst_pinv =
          std::max(worst_pinv, (P - svd_damped_pinv_of_transpose(J, lambda)).cwiseAbs().maxCoeff());
      worst_n = std::max(worst_n, (N - svd_projector(J, lambda)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst_pinv, 1e-12);
  EXPECT_LE(worst_n, 1e-12);
}

TEST(DampedPinv, UndampedProjectorIsAnExactNullSpaceProjectorAtFullRank) {
  std::mt19937_64 rng(22);
  for (int n = 0; n < 500 / test::kSampleScale; ++n) {
    const Jacobian6x7 J = sample_jacobian(rng, n);
    // Away from singularities, where the undamped inverse is well conditioned.
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
    if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(JJt).eigenvalues()(0) <
        0.05 * 0.05) {
      continue;
    }
    Matrix7d N;
    ASSERT_TRUE(arm::nullspace_projector(J, 0.0, N));
    EXPECT_EQ(N, N.transpose());
    EXPECT_LE((N * N - N).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE((J * N).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(N.trace(), 1.0, 1e-9);  // rank 7 - 6
  }
}

TEST(DampedPinv, ProjectingAVectorEqualsMultiplyingByTheProjector) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 1000 / test::kSampleScale; ++n) {
    const Jacobian6x7 J = sample_jacobian(rng, n);
    Vector7d v;
    for (int i = 0; i < 7; ++i) v(i) = u(rng);
    Matrix7d N;
    Vector7d out;
    ASSERT_TRUE(arm::nullspace_projector(J, 0.2, N));
    ASSERT_TRUE(arm::project_nullspace(J, 0.2, v, out));
    EXPECT_LE((out - N * v).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// eq. 3 as the controller will call it: tau_ns = N·(alpha·(q_ns − q) − beta·dq), beta = 2√alpha.
TEST(DampedPinv, Eq3NullSpaceTorqueMatchesSvdFormulation) {
  std::mt19937_64 rng(24);
  const double alpha = 0.5, beta = 2.0 * std::sqrt(alpha), lambda = 0.2;
  for (int n = 0; n < 200; ++n) {
    const auto q =
        test::random_config<7>(rng, gen::panda::kJointLower_rad, gen::panda::kJointUpper_rad);
    const auto q_ns =
        test::random_config<7>(rng, gen::panda::kJointLower_rad, gen::panda::kJointUpper_rad);
    Vector7d dq;
    for (int i = 0; i < 7; ++i) dq(i) = std::uniform_real_distribution<double>(-1, 1)(rng);
    gen::panda::Kinematics k;
    gen::panda::compute(q, k);
    const Jacobian6x7& J = k.jacobian(gen::panda::Tip::kFlange);
    const Vector7d v = alpha * (q_ns - q) - beta * dq;
    Vector7d tau_ns;
    ASSERT_TRUE(arm::project_nullspace(J, lambda, v, tau_ns));
    EXPECT_LE((tau_ns - svd_projector(J, lambda) * v).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(DampedPinv, RankDeficientJacobianFailsUndampedAndWorksDamped) {
  std::mt19937_64 rng(25);
  Jacobian6x7 J = sample_jacobian(rng, 1);
  J.row(4).setZero();  // loses one task direction entirely
  Matrix7d N;
  Jacobian6x7 P;
  EXPECT_FALSE(arm::nullspace_projector(J, 0.0, N));
  EXPECT_TRUE(N.isZero(0.0));
  EXPECT_FALSE(arm::damped_pinv_of_transpose(J, 0.0, P));
  EXPECT_TRUE(P.isZero(0.0));
  ASSERT_TRUE(arm::nullspace_projector(J, 0.2, N));
  EXPECT_LE((N - svd_projector(J, 0.2)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DampedPinv, NonFiniteJacobianFailsWithZeroOutputs) {
  std::mt19937_64 rng(26);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Jacobian6x7 J = sample_jacobian(rng, 0);
    J(2, 5) = bad;
    Matrix7d N;
    Vector7d out;
    EXPECT_FALSE(arm::nullspace_projector(J, 0.2, N));
    EXPECT_TRUE(N.isZero(0.0));
    EXPECT_FALSE(arm::project_nullspace(J, 0.2, Vector7d::Ones(), out));
    EXPECT_TRUE(out.isZero(0.0));
  }
}

double svd_sigma_min(const Jacobian6x7& J) {
  return Eigen::JacobiSVD<Jacobian6x7>(J).singularValues()(5);
}

Jacobian6x7 flange_jacobian(const Eigen::Matrix<double, 7, 1>& q) {
  gen::panda::Pose p;
  gen::panda::Jacobian J;
  gen::panda::pose_jacobian_flange(q, p, J);
  return J;
}

// Joint 4 at its stretched limit (-0.0698 rad), the wrist straight: the elbow and wrist
// singularities of the Panda (σ_min about 0.04).
Eigen::Matrix<double, 7, 1> stretched_config() {
  Eigen::Matrix<double, 7, 1> q;
  q << 0.0, 0.0, 0.0, gen::panda::kJointUpper_rad[3], 0.0, 0.0, 0.0;
  return q;
}

TEST(SingularityDamping, SmallestSingularValueMatchesJacobiSvd) {
  std::mt19937_64 rng(31);
  double worst = 0.0;
  for (int n = 0; n < 4000 / test::kSampleScale; ++n) {
    Jacobian6x7 J = sample_jacobian(rng, n);
    if (n % 3 == 0) {
      // Rank deficient and nearly so: one row a combination of two others, plus a little noise.
      J.row(5) = 0.3 * J.row(1) - 0.7 * J.row(2) + (n % 2 == 0 ? 1e-6 : 0.0) * J.row(0);
    }
    worst = std::max(worst, std::fabs(arm::smallest_singular_value(J) - svd_sigma_min(J)));
  }
  // The Gram matrix squares σ: at a rank-deficient J the absolute error is about √eps·‖J‖.
  EXPECT_LE(worst, 1e-7);
}

TEST(SingularityDamping, SmallestSingularValueIsAccurateAwayFromSingularities) {
  std::mt19937_64 rng(32);
  for (int n = 0; n < 4000 / test::kSampleScale; ++n) {
    const Jacobian6x7 J = sample_jacobian(rng, n);
    const double ref = svd_sigma_min(J);
    if (ref < 1e-3) continue;
    EXPECT_LE(std::fabs(arm::smallest_singular_value(J) - ref), 1e-12 * (1.0 + 1.0 / ref)) << n;
  }
}

TEST(SingularityDamping, NonFiniteJacobianHasNaNSigmaAndFailsWithZeroOutputs) {
  Jacobian6x7 J = flange_jacobian(stretched_config());
  J(3, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(arm::smallest_singular_value(J)));
  const NullspaceDamping d;
  EXPECT_EQ(arm::singularity_damping(std::numeric_limits<double>::quiet_NaN(), d), d.lambda_max);
  Matrix7d N;
  Vector7d out;
  EXPECT_FALSE(arm::nullspace_projector(J, d, N));
  EXPECT_TRUE(N.isZero(0.0));
  EXPECT_FALSE(arm::project_nullspace(J, d, Vector7d::Ones(), out));
  EXPECT_TRUE(out.isZero(0.0));
}

TEST(SingularityDamping, LambdaIsZeroAboveTheThresholdAndGrowsToLambdaMaxBelowIt) {
  NullspaceDamping d;
  d.sigma_threshold = 0.05;
  d.lambda_max = 0.2;
  EXPECT_EQ(arm::singularity_damping(0.05, d), 0.0);
  EXPECT_EQ(arm::singularity_damping(0.3, d), 0.0);
  EXPECT_DOUBLE_EQ(arm::singularity_damping(0.0, d), 0.2);
  EXPECT_DOUBLE_EQ(arm::singularity_damping(0.025, d), 0.2 * std::sqrt(0.75));
  double last = 0.0;
  for (double s = 0.05; s >= 0.0; s -= 0.001) {  // continuous and rising as σ_min falls
    const double l = arm::singularity_damping(s, d);
    EXPECT_GE(l, last);
    EXPECT_LE(l - last, 0.05);
    last = l;
  }
}

TEST(SingularityDamping, ParametersComeFromTheTable) {
  core::ParamStore p;
  const NullspaceDamping def;
  EXPECT_EQ(arm::nullspace_damping_from_params(p).sigma_threshold, def.sigma_threshold);
  EXPECT_EQ(arm::nullspace_damping_from_params(p).lambda_max, def.lambda_max);
  const core::ParamAssignment a[] = {
      {static_cast<std::uint16_t>(core::ParamId::kArmNsSigmaThreshold),
       {core::ParamType::Float, 0.1}},
      {static_cast<std::uint16_t>(core::ParamId::kArmNsLambdaMax), {core::ParamType::Float, 0.3}}};
  ASSERT_TRUE(p.apply_batch(a, 2, false).ok());
  EXPECT_EQ(arm::nullspace_damping_from_params(p).sigma_threshold, 0.1);
  EXPECT_EQ(arm::nullspace_damping_from_params(p).lambda_max, 0.3);
}

// With the σ_min-dependent λ the projector equals the SVD one with that λ, everywhere.
TEST(SingularityDamping, ProjectorMatchesTheSvdReferenceAtItsLambda) {
  std::mt19937_64 rng(33);
  const NullspaceDamping d;
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 2000 / test::kSampleScale; ++n) {
    const Jacobian6x7 J = sample_jacobian(rng, n);
    const double lambda = arm::singularity_damping(svd_sigma_min(J), d);
    Matrix7d N;
    ASSERT_TRUE(arm::nullspace_projector(J, d, N));
    EXPECT_LE((N - svd_projector(J, lambda)).cwiseAbs().maxCoeff(), 1e-9) << n;
    Vector7d v;
    for (int i = 0; i < 7; ++i) v(i) = u(rng);
    Vector7d out;
    ASSERT_TRUE(arm::project_nullspace(J, d, v, out));
    EXPECT_LE((out - N * v).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// The wrench-free property eq. 3 is for: ‖J·N·v‖ / ‖v‖, the task-space velocity the null-space
// torque's direction has, over 10,000 random configurations inside the Panda's limits.
struct Leak {
  double median = 0.0;
  double max = 0.0;
  double max_away = 0.0;  // over configurations with σ_min >= ε
  int damped = 0;         // configurations with σ_min < ε
};

template <typename Project>
Leak task_space_leak(Project project, double eps) {
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> leaks;
  Leak r;
  for (int n = 0; n < 10000 / test::kSampleScale; ++n) {
    const Jacobian6x7 J = flange_jacobian(
        test::random_config<7>(rng, gen::panda::kJointLower_rad, gen::panda::kJointUpper_rad));
    Vector7d v;
    for (int i = 0; i < 7; ++i) v(i) = u(rng);
    Vector7d tau;
    EXPECT_TRUE(project(J, v, tau));
    const double leak = (J * tau).norm() / v.norm();
    leaks.push_back(leak);
    r.max = std::max(r.max, leak);
    if (svd_sigma_min(J) >= eps) {
      r.max_away = std::max(r.max_away, leak);
    } else {
      ++r.damped;
    }
  }
  std::sort(leaks.begin(), leaks.end());
  r.median = leaks[leaks.size() / 2];
  return r;
}

TEST(SingularityDamping, NullSpaceTorqueNoLongerLeaksIntoTheTaskAwayFromSingularities) {
  const NullspaceDamping d;
  const Leak before =
      task_space_leak([](const Jacobian6x7& J, const Vector7d& v,
                         Vector7d& out) { return arm::project_nullspace(J, 0.2, v, out); },
                      d.sigma_threshold);
  const Leak after =
      task_space_leak([&](const Jacobian6x7& J, const Vector7d& v,
                          Vector7d& out) { return arm::project_nullspace(J, d, v, out); },
                      d.sigma_threshold);
  std::printf(
      "task-space leak |J N v| / |v| over %d configurations (%d with sigma_min < %g):\n"
      "  constant lambda 0.2: median %.3g, max %.3g, max away from singularities %.3g\n"
      "  damped near singularities (lambda_max %g): median %.3g, max %.3g, max away %.3g\n",
      10000 / test::kSampleScale, after.damped, d.sigma_threshold, before.median, before.max,
      before.max_away, d.lambda_max, after.median, after.max, after.max_away);
  EXPECT_GT(before.median, 1e-3);  // the old constant damping leaks everywhere
  EXPECT_LE(after.median, 1e-12);
  EXPECT_LE(after.max_away, 1e-11);
  // Near a singularity the damped projector leaks, but never more than the λ_max / 2 bound of
  // λ²σ/(σ² + λ²).
  EXPECT_LE(after.max, d.lambda_max / 2.0);
}

// Through a singularity N stays finite, symmetric, with eigenvalues in [0, 1], and changes
// continuously with q.
TEST(SingularityDamping, ProjectorStaysBoundedAtAndNearTheStretchedElbow) {
  const NullspaceDamping d;
  Eigen::Matrix<double, 7, 1> q = stretched_config();
  Matrix7d prev;
  bool have_prev = false;
  for (int k = 0; k <= 400; ++k) {
    q(3) = gen::panda::kJointUpper_rad[3] - 0.0005 * k;  // from stretched to 0.2 rad bent
    q(5) = 0.0005 * k;
    const Jacobian6x7 J = flange_jacobian(q);
    Matrix7d N;
    ASSERT_TRUE(arm::nullspace_projector(J, d, N)) << k;
    ASSERT_TRUE(N.allFinite()) << k;
    EXPECT_EQ(N, N.transpose());
    const auto ev = Eigen::SelfAdjointEigenSolver<Matrix7d>(N).eigenvalues();
    EXPECT_GE(ev.minCoeff(), -1e-12) << k;
    EXPECT_LE(ev.maxCoeff(), 1.0 + 1e-12) << k;
    if (have_prev) {
      // Steps of 0.5 mrad in two joints: N moves by less than 0.02 per step.
      EXPECT_LE((N - prev).cwiseAbs().maxCoeff(), 0.02) << k;
    }
    prev = N;
    have_prev = true;
  }
  // At the stretched pose itself σ_min is below ε: damped, and the torque stays bounded.
  const Jacobian6x7 J = flange_jacobian(stretched_config());
  EXPECT_LT(arm::smallest_singular_value(J), d.sigma_threshold);
  Vector7d tau;
  ASSERT_TRUE(arm::project_nullspace(J, d, Vector7d::Constant(10.0), tau));
  EXPECT_LE(tau.norm(), Vector7d::Constant(10.0).norm() + 1e-9);
}

// An exactly rank-deficient J (σ_min = 0): the undamped inverse fails, the variable damping
// gives λ = λ_max and a finite projector.
TEST(SingularityDamping, ExactlySingularJacobianGetsFullDamping) {
  std::mt19937_64 rng(35);
  Jacobian6x7 J = sample_jacobian(rng, 0);
  J.row(4).setZero();
  const NullspaceDamping d;
  EXPECT_LE(arm::smallest_singular_value(J), 1e-7);
  Matrix7d N;
  ASSERT_TRUE(arm::nullspace_projector(J, d, N));
  EXPECT_LE((N - svd_projector(J, d.lambda_max)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(N.allFinite());
}

}  // namespace
}  // namespace harmoni
