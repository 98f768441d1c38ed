#include "firmware/modes/nav_mapping.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace harmoni::modes {
namespace {

TEST(NavMapping, DeadBandGivesNoSpeed) {
  NavMapping m;
  NavMappingConfig cfg;
  EXPECT_EQ(m.update(0.04, 0.0, false, cfg).v_x_mps, 0.0);
  EXPECT_EQ(m.update(-0.049, 0.0, false, cfg).v_x_mps, 0.0);
}

TEST(NavMapping, Eq7ScalesDisplacementByKvOverTheBand) {
  NavMapping m;
  NavMappingConfig cfg;
  // 0.5 * 0.2 / 0.35
  EXPECT_NEAR(m.update(0.2, 0.0, false, cfg).v_x_mps, 0.2857142857142857, 1e-15);
  EXPECT_NEAR(m.update(0.2, 0.0, true, cfg).v_x_mps, 0.2 * 0.2 / 0.35, 1e-15);
  EXPECT_NEAR(m.update(-0.1, 0.0, false, cfg).v_x_mps, -0.5 * 0.1 / 0.35, 1e-15);
}

TEST(NavMapping, SpeedIsCappedAtHalfAMetrePerSecond) {
  NavMapping m;
  NavMappingConfig cfg;
  EXPECT_EQ(m.update(0.39, 0.0, false, cfg).v_x_mps, 0.5);
}

// eq. 8 with K_r = -1: γ_lra is about the flange's own z (down at home), so a left twist seen
// from above is a negative γ and turns the base left (positive v_γ).
TEST(NavMapping, Eq8LeftTwistTurnsTheBaseLeft) {
  NavMapping m;
  NavMappingConfig cfg;
  EXPECT_DOUBLE_EQ(m.update(0.2, -0.1, false, cfg).v_gamma_radps, 0.1);
  EXPECT_DOUBLE_EQ(m.update(0.2, 0.2, false, cfg).v_gamma_radps, -0.2);
  EXPECT_DOUBLE_EQ(m.update(-0.2, -0.1, false, cfg).v_gamma_radps, 0.1);  // reversing too
}

// eq. 7/8: inside VB_i neither v_x nor v_γ is commanded, whatever the twist.
TEST(NavMapping, DeadBandGivesNoTurnEither) {
  NavMapping m;
  NavMappingConfig cfg;
  NavCommand c = m.update(0.0, 0.3, false, cfg);
  EXPECT_EQ(c.v_x_mps, 0.0);
  EXPECT_EQ(c.v_gamma_radps, 0.0);
  c = m.update(-0.049, -0.3, false, cfg);
  EXPECT_EQ(c.v_gamma_radps, 0.0);
  c = m.update(0.05, -0.3, false, cfg);  // at the boundary it commands
  EXPECT_DOUBLE_EQ(c.v_gamma_radps, 0.3);
}

TEST(NavMapping, BeyondOuterBandNoForwardCommandUntilBackInsideInnerBand) {
  NavMapping m;
  NavMappingConfig cfg;
  NavCommand c = m.update(0.41, 0.1, false, cfg);
  EXPECT_TRUE(c.returning);
  EXPECT_EQ(c.v_x_mps, 0.0);
  EXPECT_EQ(c.v_gamma_radps, 0.0);
  c = m.update(0.2, 0.3, false, cfg);  // on the way home: still nothing, not even a turn
  EXPECT_TRUE(c.returning);
  EXPECT_EQ(c.v_x_mps, 0.0);
  EXPECT_EQ(c.v_gamma_radps, 0.0);
  c = m.update(0.03, 0.0, false, cfg);  // home
  EXPECT_FALSE(c.returning);
  c = m.update(0.2, 0.0, false, cfg);
  EXPECT_GT(c.v_x_mps, 0.0);
}

TEST(NavMapping, NonFiniteLeaderReadingStopsTheBase) {
  NavMapping m;
  NavMappingConfig cfg;
  const NavCommand c = m.update(std::numeric_limits<double>::quiet_NaN(), 0.0, false, cfg);
  EXPECT_EQ(c.v_x_mps, 0.0);
  EXPECT_EQ(c.v_gamma_radps, 0.0);
  EXPECT_TRUE(c.returning);
}

}  // namespace
}  // namespace harmoni::modes
