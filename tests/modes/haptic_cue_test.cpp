#include "firmware/modes/haptic_cue.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace harmoni::modes {
namespace {

TEST(HapticCue, PullsForwardTowardsATargetAhead) {
  HapticCueConfig cfg;
  const HapticCue c = compute_haptic_cue({1.0, 2.0, 0.0}, {1.1, 2.0, 0.0}, true, cfg);
  EXPECT_NEAR(c.along_track_m, 0.1, 1e-12);
  EXPECT_NEAR(c.F_x_N, 4.0, 1e-12);  // 40 N/m * 0.1 m
  EXPECT_EQ(c.M_z_Nm, 0.0);
}

TEST(HapticCue, AlongTrackErrorIsInTheBaseFrame) {
  HapticCueConfig cfg;
  // Base facing +y; a target 0.1 m along +y is straight ahead.
  const HapticCue c = compute_haptic_cue({0, 0, M_PI / 2}, {0.0, 0.1, M_PI / 2}, true, cfg);
  EXPECT_NEAR(c.along_track_m, 0.1, 1e-12);
}

TEST(HapticCue, TurnCueHasTheSignOfEq8) {
  HapticCueConfig cfg;
  // Target heading +0.2 rad (turn left). With K_r = -1 the LRA must turn by -0.2 about its
  // flange z (a twist to the left seen from above): the moment about that axis is negative.
  const HapticCue c = compute_haptic_cue({0, 0, 0}, {0, 0, 0.2}, true, cfg);
  EXPECT_NEAR(c.heading_rad, 0.2, 1e-12);
  EXPECT_NEAR(c.M_z_Nm, -0.4, 1e-12);
}

TEST(HapticCue, HeadingErrorWrapsAcrossPi) {
  HapticCueConfig cfg;
  const HapticCue c = compute_haptic_cue({0, 0, 3.0}, {0, 0, -3.0}, true, cfg);
  EXPECT_NEAR(c.heading_rad, 2 * M_PI - 6.0, 1e-12);
}

TEST(HapticCue, ForcesAreCapped) {
  HapticCueConfig cfg;
  const HapticCue c = compute_haptic_cue({0, 0, 0}, {5.0, 0, 3.0}, true, cfg);
  EXPECT_EQ(c.F_x_N, cfg.f_max_N);
  EXPECT_EQ(std::fabs(c.M_z_Nm), cfg.m_max_Nm);
}

TEST(HapticCue, NoHapticConditionStillComputesTheReference) {
  HapticCueConfig cfg;
  cfg.enabled = false;
  const HapticCue c = compute_haptic_cue({0, 0, 0}, {0.2, 0, 0.1}, true, cfg);
  EXPECT_NEAR(c.along_track_m, 0.2, 1e-12);
  EXPECT_NEAR(c.heading_rad, 0.1, 1e-12);
  EXPECT_EQ(c.F_x_N, 0.0);
  EXPECT_EQ(c.M_z_Nm, 0.0);
}

TEST(HapticCue, NoTrajectoryNoForce) {
  HapticCueConfig cfg;
  const HapticCue c = compute_haptic_cue({0, 0, 0}, {1, 0, 0}, false, cfg);
  EXPECT_EQ(c.F_x_N, 0.0);
  EXPECT_EQ(c.along_track_m, 0.0);
}

}  // namespace
}  // namespace harmoni::modes
