#include "firmware/arm/torque_shaping.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "generated/panda_kinematics.hpp"

namespace harmoni::arm {
namespace {

TEST(TorqueShaper, RateLimitsEachJointPerCycle) {
  TorqueShaper s;
  JointTorques out{};
  const JointTorques req = {10, -10, 0.5, 0, 0, 0, 0};
  const auto r = s.shape(req, 1.0, out);
  EXPECT_TRUE(r.rate_limited);
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], -1.0);
  EXPECT_EQ(out[2], 0.5);
  s.shape(req, 1.0, out);
  EXPECT_EQ(out[0], 2.0);
}

TEST(TorqueShaper, ClampsToPandaLimits) {
  TorqueShaper s;
  JointTorques out{};
  const JointTorques req = {200, 200, 200, 200, 200, 200, -200};
  for (int i = 0; i < 200; ++i) s.shape(req, 1.0, out);
  EXPECT_EQ(out[0], 87.0);
  EXPECT_EQ(out[3], 87.0);
  EXPECT_EQ(out[4], 12.0);
  EXPECT_EQ(out[6], -12.0);
}

TEST(TorqueShaper, PandaLimitsAreTheUrdfsEffortLimits) {
  EXPECT_EQ(kPandaTauMax_Nm, gen::panda::kJointEffort_Nm);
  TorqueShaper s;
  JointTorques out{};
  JointTorques req{};
  for (std::size_t j = 0; j < req.size(); ++j) req[j] = 2.0 * gen::panda::kJointEffort_Nm[j];
  for (int i = 0; i < 200; ++i) s.shape(req, 1.0, out);
  EXPECT_EQ(out, gen::panda::kJointEffort_Nm);
}

TEST(TorqueShaper, NonFiniteRequestHoldsLastSafeTorque) {
  TorqueShaper s;
  JointTorques out{};
  s.shape({0.5, 0.5, 0, 0, 0, 0, 0}, 1.0, out);
  JointTorques bad = {0.7, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0, 0};
  const auto r = s.shape(bad, 1.0, out);
  EXPECT_TRUE(r.non_finite);
  EXPECT_EQ(out[0], 0.5);
  EXPECT_EQ(out[1], 0.5);
  bad[1] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(s.shape(bad, 1.0, out).non_finite);
  EXPECT_EQ(out[1], 0.5);
}

TEST(TorqueShaper, NonFiniteStepDoesNotOpenTheRateLimit) {
  TorqueShaper s;
  JointTorques out{};
  s.shape({50, 0, 0, 0, 0, 0, 0}, std::numeric_limits<double>::infinity(), out);
  EXPECT_EQ(out[0], 0.0);
}

}  // namespace
}  // namespace harmoni::arm
