#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "firmware/nav/ackermann_dwa.hpp"
#include "nav_sim.hpp"

namespace harmoni::nav {
namespace {

// An empty 10 x 6 m hall, goal far ahead, with a planner set up directly.
struct DwaFixture {
  NavConfig cfg;
  std::unique_ptr<OccupancyGrid> grid = std::make_unique<OccupancyGrid>();
  std::unique_ptr<Costmap> cm = std::make_unique<Costmap>();
  std::unique_ptr<GridDijkstra> dj = std::make_unique<GridDijkstra>();
  FootprintChecker chk;
  AckermannDwa dwa;
  LocalPath path;

  DwaFixture() {
    grid->geometry = {200, 120, 0.05, 0.0, 0.0};
    const Footprint fp = Footprint::rectangle(0.98, 0.75, 0.325);
    chk.configure(fp, 0.05);
    cm->configure(cfg, fp.inscribed_m);
    dj->configure(cfg.neutral_cost, cfg.cost_factor);
    dwa.configure(cfg, &chk);
  }
  void build(int goal_x, int goal_y) {
    cm->set_static_map(*grid);
    WorkBudget b{1'000'000'000};
    cm->step(b);
    dj->start(*cm, grid->geometry.index(goal_x, goal_y), -1, 0.0f);
    WorkBudget b2{1'000'000'000};
    dj->step(b2);
  }
  const Trajectory& run(const DwaState& s) {
    dwa.start(s, *cm, *dj, path);
    WorkBudget b{1'000'000'000};
    EXPECT_TRUE(dwa.step(b));
    return dwa.result();
  }
};

TEST(AckermannDwa, NoSampleTurnsTighterThanTheMinimumRadius) {
  DwaFixture f;
  f.build(180, 60);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> steer(-0.6, 0.6), v(-0.2, 0.7);
  // The Hunter's tightest turn, derived from its wheelbase and steering limit (1.309 m).
  const double r_min = 0.65 / std::tan(0.461);
  const double kappa_max = 1.0 / r_min;
  for (int trial = 0; trial < 40; ++trial) {
    const DwaState s{{3.0, 3.0, 0.3 * trial}, v(rng), steer(rng)};
    const Trajectory& t = f.run(s);
    for (int k = 0; k < f.dwa.sample_count(); ++k) {
      const DwaSample smp = f.dwa.sample(k);
      ASSERT_LE(std::fabs(smp.curvature_1pm), kappa_max + 1e-12);
      ASSERT_LE(std::fabs(smp.steer_rad), 0.461 + 1e-12);
    }
    if (!t.valid) continue;
    // The output poses themselves: heading change over distance never exceeds 1 / r_min.
    for (int i = 1; i < t.count; ++i) {
      const double ds =
          std::hypot(t.poses[i].x_m - t.poses[i - 1].x_m, t.poses[i].y_m - t.poses[i - 1].y_m);
      const double dth = std::fabs(t.poses[i].yaw_rad - t.poses[i - 1].yaw_rad);
      if (ds > 1e-6) {
        ASSERT_LE(dth / ds, kappa_max * (1 + 1e-6));
      }
    }
  }
}

TEST(AckermannDwa, SamplesStayInsideTheDynamicWindow) {
  DwaFixture f;
  f.cfg.window_s = 0.25;
  f.dwa.configure(f.cfg, &f.chk);
  f.build(180, 60);
  const DwaState s{{3.0, 3.0, 0.0}, 0.2, 0.1};
  f.run(s);
  EXPECT_EQ(f.dwa.sample_count(), 400);
  for (int k = 0; k < f.dwa.sample_count(); ++k) {
    const DwaSample smp = f.dwa.sample(k);
    EXPECT_LE(std::fabs(smp.v_mps - 0.2), 1.0 * 0.25 + 1e-12);
    EXPECT_LE(std::fabs(smp.steer_rad - 0.1), 1.0 * 0.25 + 1e-12);
    EXPECT_GE(smp.v_mps, 0.0);
    EXPECT_LE(smp.v_mps, 0.5);
  }
}

TEST(AckermannDwa, HeadsForTheGoalAndOutputsPosesAtTheFixedDt) {
  DwaFixture f;
  f.build(180, 60);
  const Trajectory& t = f.run({{2.0, 3.0, 0.0}, 0.3, 0.0});
  ASSERT_TRUE(t.valid);
  EXPECT_DOUBLE_EQ(t.dt_s, 0.01);
  EXPECT_EQ(t.count, 171);
  EXPECT_NEAR(t.v_mps, 0.5, 1e-9);  // fastest straight sample wins in free space
  EXPECT_NEAR(t.steer_rad, 0.0, 0.03);
  EXPECT_NEAR(t.at(40).x_m, 2.0 + 0.5 * 0.40, 1e-3);  // pose t+40 = 0.4 s ahead
  EXPECT_EQ(t.at(5000).x_m, t.poses[170].x_m);        // beyond the horizon: the last pose
}

TEST(AckermannDwa, RejectsRolloutsIntoAWallAndStopsWhenAllCollide) {
  DwaFixture f;
  for (int y = 0; y < 120; ++y)
    for (int x = 80; x < 84; ++x) f.grid->set(x, y, kOccOccupied);  // wall at x = 4.0 m
  f.build(40, 20);
  // Facing the wall 0.55 m from the front bumper, moving: every moving sample hits it within
  // 1.7 s at >= 0.35 m/s; only slow ones and the stop sample survive.
  const Trajectory& t = f.run({{4.0 - 0.55 - 0.815, 3.0, 0.0}, 0.5, 0.0});
  EXPECT_GT(f.dwa.stats().collided, 0);
  ASSERT_TRUE(t.valid);
  for (int i = 0; i < t.count; ++i) EXPECT_FALSE(f.chk.collides(*f.cm, t.poses[i]));
}

}  // namespace
}  // namespace harmoni::nav
