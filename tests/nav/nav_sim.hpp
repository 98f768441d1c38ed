#pragma once
// Test harness for the navigation stack: a ground-truth world (an occupancy grid that may hold
// obstacles the planner's map does not), a lidar by ray marching, and a base that follows the
// DWA's winning sample with the bicycle model. The loop calls the planner the way the
// executive will: set_pose at 50 Hz, a scan every 143 frames (7 Hz), step_slice every frame.
#include <cmath>
#include <memory>
#include <string>

#include "firmware/nav/nav_planner.hpp"
#include "hal/sim/map_loader.hpp"

namespace harmoni::nav::test {

inline std::string data_path(const std::string& name) {
  return std::string(HARMONI_SOURCE_DIR) + "/tests/nav/data/" + name;
}

inline std::unique_ptr<OccupancyGrid> load_map(const std::string& name) {
  auto g = std::make_unique<OccupancyGrid>();
  const hal::MapLoadResult r = hal::load_ros_map(data_path(name), *g);
  if (!r.ok) return nullptr;
  return g;
}

// Marks a world-frame axis-aligned box as occupied.
inline void add_box(OccupancyGrid& g, double cx, double cy, double w, double h) {
  for (int y = 0; y < g.geometry.height; ++y)
    for (int x = 0; x < g.geometry.width; ++x) {
      const Point2 c = g.geometry.cell_center(x, y);
      if (std::fabs(c.x_m - cx) <= w / 2 && std::fabs(c.y_m - cy) <= h / 2)
        g.set(x, y, kOccOccupied);
    }
}

inline LidarRanges raycast(const OccupancyGrid& world, const NavConfig& cfg, const Pose2& base) {
  LidarRanges r{};
  const double c = std::cos(base.yaw_rad), s = std::sin(base.yaw_rad);
  const double sx = base.x_m + c * cfg.lidar_x_m - s * cfg.lidar_y_m;
  const double sy = base.y_m + s * cfg.lidar_x_m + c * cfg.lidar_y_m;
  const double step = world.geometry.resolution_m * 0.5;
  for (std::size_t i = 0; i < kLidarBeams; ++i) {
    const double a = base.yaw_rad + cfg.lidar_yaw_rad + static_cast<double>(i) * M_PI / 180.0;
    const double dx = std::cos(a), dy = std::sin(a);
    for (double d = cfg.lidar_min_range_m; d < 10.0; d += step) {
      int cx, cy;
      world.geometry.world_to_cell(sx + dx * d, sy + dy * d, cx, cy);
      if (!world.geometry.contains(cx, cy)) break;
      if (world.at(cx, cy) == kOccOccupied) {
        r[i] = static_cast<float>(d);
        break;
      }
    }
  }
  return r;
}

// Does the footprint at pose cover an occupied cell centre of the world?
inline bool footprint_hits(const OccupancyGrid& world, const NavConfig& cfg, const Pose2& p) {
  const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  const double x0 = cfg.footprint_center_offset_m() - cfg.footprint_length_m / 2;
  const double x1 = cfg.footprint_center_offset_m() + cfg.footprint_length_m / 2;
  const double hw = cfg.footprint_width_m / 2;
  for (int y = 0; y < world.geometry.height; ++y)
    for (int x = 0; x < world.geometry.width; ++x) {
      if (world.at(x, y) != kOccOccupied) continue;
      const Point2 o = world.geometry.cell_center(x, y);
      const double bx = c * (o.x_m - p.x_m) + s * (o.y_m - p.y_m);
      const double by = -s * (o.x_m - p.x_m) + c * (o.y_m - p.y_m);
      if (bx >= x0 && bx <= x1 && std::fabs(by) <= hw) return true;
    }
  return false;
}

struct DriveResult {
  bool reached = false;
  bool collided = false;
  int frames = 0;
  double min_radius_m = 1e9;  // tightest turn actually driven
  std::uint32_t plans = 0;
};

class Drive {
 public:
  Drive(NavPlanner& nav, const OccupancyGrid& world, Pose2 start)
      : nav_(nav), world_(&world), pose_(start) {}

  void set_world(const OccupancyGrid& w) { world_ = &w; }
  const Pose2& pose() const { return pose_; }

  // Runs up to max_frames 1 ms frames; stops early when the goal is reached.
  DriveResult run(int max_frames) {
    const NavConfig& cfg = nav_.config();
    DriveResult out;
    for (int f = 0; f < max_frames; ++f, ++frame_) {
      if (frame_ % 20 == 0) {
        advance(0.02, out);
        nav_.set_pose(pose_, v_, steer_);
      }
      if (frame_ % 143 == 0) nav_.on_scan(raycast(*world_, cfg, pose_), pose_);
      if (!nav_.idle()) nav_.step_slice(cfg.slice_units);
      const Trajectory& t = nav_.trajectory();
      if (t.cycle != last_cycle_) {
        last_cycle_ = t.cycle;
        v_ = t.valid ? t.v_mps : 0.0;
        steer_ = t.valid ? t.steer_rad : steer_;
        kappa_ = t.valid ? t.curvature_1pm : 0.0;
      }
      if (!nav_.trajectory().valid && nav_.status() != NavStatus::kFollowing) v_ = 0.0;
      if (nav_.status() == NavStatus::kGoalReached) {
        out.reached = true;
        out.frames = f;
        break;
      }
      out.frames = f;
    }
    out.plans = nav_.plans_completed();
    return out;
  }

 private:
  void advance(double dt, DriveResult& out) {
    if (v_ == 0.0) return;
    pose_.x_m += v_ * std::cos(pose_.yaw_rad) * dt;
    pose_.y_m += v_ * std::sin(pose_.yaw_rad) * dt;
    pose_.yaw_rad += v_ * kappa_ * dt;
    if (std::fabs(kappa_) > 1e-9)
      out.min_radius_m = std::min(out.min_radius_m, 1.0 / std::fabs(kappa_));
    if (footprint_hits(*world_, nav_.config(), pose_)) out.collided = true;
  }

  NavPlanner& nav_;
  const OccupancyGrid* world_;
  Pose2 pose_;
  double v_ = 0.0, steer_ = 0.0, kappa_ = 0.0;
  std::uint32_t last_cycle_ = 0;
  long frame_ = 0;
};

}  // namespace harmoni::nav::test
