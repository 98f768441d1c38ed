// The particle filter (firmware/loc): converges on a known map from a known start while dead
// reckoning drifts, reports a kidnapped start as lost, ignores unknown obstacles, gives the
// same bits for the same seed, and cuts its update into slices of fixed work.
#include "firmware/loc/particle_filter.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "firmware/loc/distance_field.hpp"
#include "tests/loc/loc_world.hpp"

namespace harmoni::loc {
namespace {

using test::Box;

struct DriveResult {
  double filter_err_mean_m = 0.0;
  double filter_err_final_m = 0.0;
  double filter_heading_err_final_rad = 0.0;
  double dead_reckoning_err_final_m = 0.0;
  bool ever_lost = false;
  nav::Pose2 final_pose;
};

// Drives the route for `frames` ms: the filter gets odometry with a 3 % scale error and a
// 0.02 rad/s yaw-rate bias, a scan every 143 frames, one slice per frame.
DriveResult drive(ParticleFilter& pf, const std::vector<Box>& unknown, std::uint64_t frames,
                  const nav::Pose2& start, const nav::Pose2& given_start, bool moving = true) {
  const auto map = test::room_map();
  nav::Pose2 truth = start;
  nav::Pose2 dr = given_start;  // dead reckoning from the same odometry
  pf.set_initial_pose(given_start);
  DriveResult r;
  double err_sum = 0.0;
  std::uint64_t n = 0;
  for (std::uint64_t f = 0; f < frames; ++f) {
    double v = 0.0, w = 0.0;
    if (moving) test::route_twist(f, v, w);
    const double dt = 0.001;
    const double ym = truth.yaw_rad + 0.5 * w * dt;
    truth.x_m += v * std::cos(ym) * dt;
    truth.y_m += v * std::sin(ym) * dt;
    truth.yaw_rad += w * dt;
    const double v_odo = v * 1.03;
    const double w_odo = w + (v > 0.0 ? 0.02 : 0.0);
    pf.on_odometry(v_odo, w_odo, dt);
    dr.x_m += v_odo * std::cos(dr.yaw_rad) * dt;
    dr.y_m += v_odo * std::sin(dr.yaw_rad) * dt;
    dr.yaw_rad += w_odo * dt;
    if (f % 143 == 0) pf.on_scan(test::scan_at(*map, unknown, truth));
    (void)pf.step_slice();
    r.ever_lost = r.ever_lost || pf.lost();
    if (f % 10 == 0) {
      err_sum += test::err_m(pf.pose(), truth);
      ++n;
    }
  }
  r.final_pose = pf.pose();
  r.filter_err_mean_m = err_sum / static_cast<double>(n);
  r.filter_err_final_m = test::err_m(pf.pose(), truth);
  r.filter_heading_err_final_rad =
      std::fabs(std::remainder(pf.pose().yaw_rad - truth.yaw_rad, 2.0 * M_PI));
  r.dead_reckoning_err_final_m = test::err_m(dr, truth);
  return r;
}

std::unique_ptr<ParticleFilter> make_filter(std::uint64_t seed = 1) {
  auto pf = std::make_unique<ParticleFilter>();
  LocConfig c;
  c.seed = seed;
  EXPECT_EQ(pf->configure(c), nullptr);
  EXPECT_EQ(pf->set_map(*test::room_map()), nullptr);
  return pf;
}

const nav::Pose2 kStart{1.0, 1.0, 0.0};

TEST(DistanceField, IsTheEuclideanDistanceToTheNearestOccupiedCellClamped) {
  auto g = std::make_unique<nav::OccupancyGrid>();
  g->geometry = nav::GridGeometry{40, 30, 0.05, -1.0, 2.0};
  g->set(10, 10, nav::kOccOccupied);
  g->set(30, 5, nav::kOccUnknown);  // unknown is no obstacle
  auto f = std::make_unique<DistanceField>();
  ASSERT_EQ(f->build(*g, 1.0), nullptr);
  const nav::Point2 c = g->geometry.cell_center(10, 10);
  EXPECT_DOUBLE_EQ(f->at_world(c.x_m, c.y_m), 0.0);
  const nav::Point2 p = g->geometry.cell_center(13, 14);  // 3-4-5
  EXPECT_NEAR(f->at_world(p.x_m, p.y_m), 0.25, 1e-6);
  const nav::Point2 far = g->geometry.cell_center(39, 29);
  EXPECT_DOUBLE_EQ(f->at_world(far.x_m, far.y_m), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(f->at_world(-5.0, 0.0), 1.0);         // outside the map
  EXPECT_EQ(f->occupancy_at(-5.0, 0.0), nav::kOccUnknown);
}

TEST(ParticleFilter, ConvergesOnTheKnownMapWhileDeadReckoningDrifts) {
  auto pf = make_filter();
  const DriveResult r = drive(*pf, {}, 12000, kStart, kStart);
  EXPECT_GT(pf->updates(), 40u);
  EXPECT_LT(r.filter_err_mean_m, 0.05);
  EXPECT_LT(r.filter_err_final_m, 0.05);
  EXPECT_LT(r.filter_heading_err_final_rad, 2.0 * M_PI / 180.0);
  EXPECT_FALSE(r.ever_lost);
  // The same odometry alone ends far off: the filter earns its keep.
  EXPECT_GT(r.dead_reckoning_err_final_m, 0.3);
  EXPECT_GT(r.dead_reckoning_err_final_m, 5.0 * r.filter_err_final_m);
}

TEST(ParticleFilter, UnknownObstaclesDoNotDragTheEstimate) {
  // Three boxes the map does not know, close to the route (the lidar sees them).
  const std::vector<Box> unknown{{2.0, 0.3, 2.4, 0.6}, {4.5, 2.2, 5.0, 2.7}, {1.5, 1.5, 1.9, 1.9}};
  auto clean = make_filter();
  auto cluttered = make_filter();
  const DriveResult a = drive(*clean, {}, 12000, kStart, kStart);
  const DriveResult b = drive(*cluttered, unknown, 12000, kStart, kStart);
  EXPECT_LT(b.filter_err_mean_m, 0.05);
  EXPECT_LT(b.filter_err_final_m, 0.05);
  EXPECT_LT(b.filter_err_mean_m, a.filter_err_mean_m + 0.02);
  EXPECT_FALSE(b.ever_lost);
}

TEST(ParticleFilter, KidnappedStartIsReportedLostAndRecoversStandingStill) {
  // The initial pose is 1 m off; the base stands (as the core stops it once lost).
  auto pf = make_filter();
  const nav::Pose2 wrong{kStart.x_m, kStart.y_m + 1.0, kStart.yaw_rad};
  bool lost_seen = false;
  const auto map = test::room_map();
  pf->set_initial_pose(wrong);
  std::uint64_t lost_at = 0;
  for (std::uint64_t f = 0; f < 120000 && !(lost_seen && !pf->lost()); ++f) {
    if (f % 143 == 0) pf->on_scan(test::scan_at(*map, {}, kStart));
    (void)pf->step_slice();
    if (pf->lost() && !lost_seen) {
      lost_seen = true;
      lost_at = f;
    }
  }
  ASSERT_TRUE(lost_seen) << "a start 1 m off must be reported";
  EXPECT_LT(lost_at, 20u * 143u);  // within about 20 scans
  EXPECT_FALSE(pf->lost()) << "the random particles found the pose again";
  EXPECT_LT(test::err_m(pf->pose(), kStart), 0.1);
}

TEST(ParticleFilter, SameSeedSameBitsOtherSeedOtherParticles) {
  auto a = make_filter(7);
  auto b = make_filter(7);
  auto c = make_filter(8);
  (void)drive(*a, {}, 5000, kStart, kStart);
  (void)drive(*b, {}, 5000, kStart, kStart);
  (void)drive(*c, {}, 5000, kStart, kStart);
  ASSERT_EQ(a->particle_count(), b->particle_count());
  bool differs = false;
  for (std::size_t i = 0; i < a->particle_count(); ++i) {
    EXPECT_EQ(std::memcmp(&a->particle(i), &b->particle(i), sizeof(Particle)), 0) << i;
    differs = differs || std::memcmp(&a->particle(i), &c->particle(i), sizeof(Particle)) != 0;
  }
  const nav::Pose2 pa = a->pose(), pb = b->pose();
  EXPECT_EQ(std::memcmp(&pa, &pb, sizeof pa), 0);
  EXPECT_TRUE(differs);
}

// The same drive gives the same particle bits on every target: this hash was computed natively
// (x86-64) and the aarch64 build (under qemu-user) must reproduce it. A change of the filter's
// arithmetic changes it on purpose; update it then, in the commit that says why.
TEST(ParticleFilter, ParticleBitsMatchThePinnedHashOnEveryTarget) {
  auto pf = make_filter(3);
  (void)drive(*pf, {}, 4000, kStart, kStart);
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (std::size_t i = 0; i < pf->particle_count(); ++i) {
    unsigned char bytes[sizeof(Particle)];
    std::memcpy(bytes, &pf->particle(i), sizeof bytes);
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  }
  EXPECT_EQ(h, 12405576254612121974ull) << h;
}

TEST(ParticleFilter, EveryUpdateIsTheSameFixedSlices) {
  // Two scans with the same number of returns, from very different places: the same sequence
  // of slice work, each within max_slice_work(), the same number of frames per update.
  const auto map = test::room_map();
  for (const nav::Pose2 at : {nav::Pose2{1.0, 1.0, 0.0}, nav::Pose2{6.5, 4.0, 2.5}}) {
    auto pf = make_filter();
    pf->set_initial_pose(at);
    pf->on_scan(test::scan_at(*map, {}, at));
    ASSERT_TRUE(pf->busy());
    std::vector<std::int64_t> work;
    while (pf->busy()) work.push_back(pf->step_slice());
    const std::size_t n = pf->particle_count();
    const auto per = static_cast<std::size_t>(pf->config().particles_per_slice);
    ASSERT_EQ(work.size(), (n + per - 1) / per + 1);  // weigh slices, then the resampling
    for (std::size_t i = 0; i + 1 < work.size(); ++i) {
      EXPECT_EQ(work[i], work[0]) << "slice " << i;
    }
    for (const std::int64_t w : work) EXPECT_LE(w, pf->max_slice_work());
    EXPECT_EQ(work[0], static_cast<std::int64_t>(per) * (1 + 120));  // 120 beams, all returns
  }
}

TEST(ParticleFilter, RefusesABadConfigurationWithASentence) {
  ParticleFilter pf;
  LocConfig c;
  c.particles = 5000;
  const char* e = pf.configure(c);
  ASSERT_NE(e, nullptr);
  EXPECT_NE(std::string(e).find("loc.particles"), std::string::npos);
}

}  // namespace
}  // namespace harmoni::loc
