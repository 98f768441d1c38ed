#include "firmware/arm/joint_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "generated/panda_kinematics.hpp"

namespace harmoni::arm {
namespace {

TEST(JointTrajectory, StartsAndEndsAtRestOnTheGivenPoses) {
  JointTrajectory t;
  const JointVector a = {0, 0, 0, -1.5, 0, 1.5, 0.7};
  const JointVector b = {0.8, -0.3, 0.2, -2.0, 0.1, 1.9, 0.2};
  t.plan(a, b, panda_limits_scaled(0.2));
  JointVector q, dq;
  t.sample(0, q, dq);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(q[i], a[i]);
    EXPECT_EQ(dq[i], 0.0);
  }
  t.sample(t.duration_frames(), q, dq);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(q[i], b[i], 1e-15);
    EXPECT_NEAR(dq[i], 0.0, 1e-12);
  }
  EXPECT_TRUE(t.done(t.duration_frames()));
  EXPECT_FALSE(t.done(t.duration_frames() - 1));
}

TEST(JointTrajectory, StaysWithinVelocityAccelerationAndJerkLimits) {
  JointTrajectory t;
  const JointLimits lim = panda_limits_scaled(0.2);
  const JointVector a = {0, 0, 0, -1.5, 0, 1.5, 0.7};
  const JointVector b = {1.5, -0.8, 0.9, -2.5, 1.0, 2.5, -0.5};
  t.plan(a, b, lim);
  JointVector q, dq, dq_prev{}, acc_prev{};
  for (std::uint32_t f = 0; f <= t.duration_frames(); ++f) {
    t.sample(f, q, dq);
    for (int i = 0; i < 7; ++i) {
      EXPECT_LE(std::fabs(dq[i]), lim.dq_max_radps[i] * 1.0001);
      const double acc = (dq[i] - dq_prev[i]) / 0.001;
      EXPECT_LE(std::fabs(acc), lim.ddq_max_radps2[i] * 1.01);
      if (f > 1) {
        EXPECT_LE(std::fabs((acc - acc_prev[i]) / 0.001), lim.dddq_max_radps3[i] * 1.05);
      }
      acc_prev[i] = acc;
      dq_prev[i] = dq[i];
    }
  }
}

TEST(JointTrajectory, ReplanningFromItsOwnTargetKeepsTheWholeMove) {
  JointTrajectory t;
  const JointVector a = {0, 0, 0, -1.5, 0, 1.5, 0.7};
  const JointVector b = {1.9, 0.25, 0.0, -1.9, 0.0, 2.15, 0.785};
  t.plan(a, b, panda_limits_scaled(0.2));
  const std::uint32_t there = t.duration_frames();
  t.plan(t.target(), a, panda_limits_scaled(0.2));  // back again, starting from target()
  EXPECT_EQ(t.duration_frames(), there);
  JointVector q, dq;
  t.sample(0, q, dq);
  EXPECT_EQ(q[0], b[0]);
}

TEST(JointTrajectory, ZeroMoveTakesTheMinimumDuration) {
  JointTrajectory t;
  const JointVector a = {0, 0, 0, -1.5, 0, 1.5, 0.7};
  t.plan(a, a, panda_limits_scaled(0.2), 50);
  EXPECT_EQ(t.duration_frames(), 50u);
}

TEST(JointTrajectory, FullVelocityLimitsAreTheUrdfsAndScaleWithTheFraction) {
  EXPECT_EQ(panda_limits_scaled(1.0).dq_max_radps, gen::panda::kJointVelocity_radps);
  const JointLimits half = panda_limits_scaled(0.5);
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(half.dq_max_radps[i], 0.5 * gen::panda::kJointVelocity_radps[i]);
}

}  // namespace
}  // namespace harmoni::arm
