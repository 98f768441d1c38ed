// Kinematics and the eq. 3 projector run every millisecond: they must not touch the heap.
#include <gtest/gtest.h>

#include "firmware/arm/damped_pinv.hpp"
#include "generated/panda_kinematics.hpp"
#include "tests/support/alloc_guard.hpp"

namespace harmoni {
namespace {

TEST(KinZeroAlloc, KinematicsAndProjectorAllocateNothing) {
  gen::panda::Kinematics k;
  gen::panda::Pose pose;
  gen::panda::Jacobian J;
  arm::Matrix7d N;
  arm::Vector7d tau;
  gen::panda::JointVector q = gen::panda::JointVector::Constant(-0.5);
  const arm::NullspaceDamping damping;
  double sink = 0.0;
  test::alloc_guard_reset();
  for (int n = 0; n < 1000; ++n) {
    q(n % 7) += 1e-3;
    gen::panda::compute(q, k);
    gen::panda::pose_jacobian_flange(q, pose, J);
    arm::nullspace_projector(J, 0.2, N);
    arm::project_nullspace(J, 0.2, q, tau);
    sink += N(0, 0) + tau(3) + k.frames[9].p(2);
    arm::nullspace_projector(J, damping, N);
    arm::project_nullspace(J, damping, q, tau);
    sink += N(1, 1) + tau(2) + arm::smallest_singular_value(J);
  }
  EXPECT_EQ(test::alloc_guard_counts().total(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace harmoni
