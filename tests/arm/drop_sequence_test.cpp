#include "firmware/arm/drop_sequence.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace harmoni::arm {
namespace {

constexpr JointVector kFrom = {0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8};
constexpr JointVector kBin = {1.9, 0.25, 0.0, -1.9, 0.0, 2.15, 0.8};
constexpr JointVector kCarry = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};

DropConfig config() {
  DropConfig c;
  c.q_bin_rad = kBin;
  c.q_carry_rad = kCarry;
  c.limits = panda_limits_scaled(0.3);
  c.open_frames = 200;
  return c;
}

double max_diff(const JointVector& a, const JointVector& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
  return m;
}

TEST(DropSequence, GoesToTheBinOpensWaitsThenGoesToTheCarryPose) {
  const DropConfig cfg = config();
  DropSequence d;
  EXPECT_TRUE(d.done());  // nothing started
  d.start(kFrom, cfg);
  EXPECT_EQ(d.phase(), DropSequence::Phase::kToBin);
  JointVector q{};
  JointVector dq{};
  JointTrajectory to_bin;
  to_bin.plan(kFrom, kBin, cfg.limits);
  const std::uint32_t bin_frames = to_bin.duration_frames();
  ASSERT_GT(bin_frames, 100u);
  // The first sample is the start; the trajectory runs to the bin and opens exactly once there.
  ASSERT_FALSE(d.step(cfg, q, dq));
  EXPECT_LT(max_diff(q, kFrom), 1e-12);
  std::uint32_t frames = 1;
  std::uint32_t opened_at = 0;
  while (d.phase() == DropSequence::Phase::kToBin && frames < 100000) {
    if (d.step(cfg, q, dq)) opened_at = frames;
    ++frames;
  }
  EXPECT_EQ(opened_at + 1, bin_frames);
  EXPECT_EQ(d.phase(), DropSequence::Phase::kOpen);
  EXPECT_LT(max_diff(q, kBin), 1e-9);
  // Open for open_frames, at rest over the bin.
  std::uint32_t open = 0;
  while (d.phase() == DropSequence::Phase::kOpen) {
    EXPECT_FALSE(d.step(cfg, q, dq));
    EXPECT_LT(max_diff(q, kBin), 1e-9);
    EXPECT_LT(max_diff(dq, JointVector{}), 1e-9);
    ++open;
  }
  EXPECT_EQ(open, cfg.open_frames);
  EXPECT_EQ(d.phase(), DropSequence::Phase::kToCarry);
  while (!d.done() && frames < 200000) {
    EXPECT_FALSE(d.step(cfg, q, dq));
    ++frames;
  }
  EXPECT_TRUE(d.done());
  EXPECT_LT(max_diff(q, kCarry), 1e-9);
  // Done, it stays at the carry pose at rest.
  EXPECT_FALSE(d.step(cfg, q, dq));
  EXPECT_LT(max_diff(q, kCarry), 1e-12);
  EXPECT_LT(max_diff(dq, JointVector{}), 1e-12);
}

TEST(DropSequence, StaysInsideTheScaledVelocityLimits) {
  const DropConfig cfg = config();
  DropSequence d;
  d.start(kFrom, cfg);
  JointVector q{};
  JointVector dq{};
  for (int f = 0; f < 100000 && !d.done(); ++f) {
    d.step(cfg, q, dq);
    for (std::size_t i = 0; i < 7; ++i) {
      ASSERT_LE(std::fabs(dq[i]), cfg.limits.dq_max_radps[i] + 1e-9) << f << " joint " << i;
    }
  }
  EXPECT_TRUE(d.done());
}

TEST(DropSequence, CancelEndsIt) {
  const DropConfig cfg = config();
  DropSequence d;
  d.start(kFrom, cfg);
  JointVector q{};
  JointVector dq{};
  d.step(cfg, q, dq);
  d.cancel();
  EXPECT_TRUE(d.done());
  EXPECT_FALSE(d.step(cfg, q, dq));  // no release after a cancel
}

}  // namespace
}  // namespace harmoni::arm
