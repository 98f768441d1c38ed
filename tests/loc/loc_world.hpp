#pragma once
// A small 2-D world for the particle filter's tests: a walled room on a 5 cm grid with a known
// box, scans ray-cast against the map plus boxes the map does not know, and a base driving a
// fixed route with erroneous odometry.
#include <cmath>
#include <memory>
#include <vector>

#include "firmware/loc/particle_filter.hpp"
#include "firmware/nav/nav_types.hpp"

namespace harmoni::loc::test {

struct Box {
  double x0, y0, x1, y1;
};

inline std::unique_ptr<nav::OccupancyGrid> room_map() {
  auto g = std::make_unique<nav::OccupancyGrid>();
  g->geometry = nav::GridGeometry{160, 100, 0.05, 0.0, 0.0};  // 8 m x 5 m
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 160; ++x) {
      const bool wall = x == 0 || y == 0 || x == 159 || y == 99;
      const bool box = x >= 60 && x < 80 && y >= 40 && y < 52;  // 3.0-4.0 x 2.0-2.6
      g->set(x, y, wall || box ? nav::kOccOccupied : nav::kOccFree);
    }
  }
  return g;
}

// Range from (x, y) along angle a to the first occupied map cell or box, 1 cm steps; 0 if none
// within 10 m.
inline float cast(const nav::OccupancyGrid& g, const std::vector<Box>& extra, double x, double y,
                  double a) {
  const double c = std::cos(a), s = std::sin(a);
  for (double r = 0.0; r < 10.0; r += 0.01) {
    const double px = x + r * c, py = y + r * s;
    int cx = 0, cy = 0;
    g.geometry.world_to_cell(px, py, cx, cy);
    if (!g.geometry.contains(cx, cy) || g.at(cx, cy) == nav::kOccOccupied) {
      return static_cast<float>(r);
    }
    for (const Box& b : extra) {
      if (px >= b.x0 && px <= b.x1 && py >= b.y0 && py <= b.y1) return static_cast<float>(r);
    }
  }
  return 0.0f;
}

inline nav::LidarRanges scan_at(const nav::OccupancyGrid& g, const std::vector<Box>& extra,
                                const nav::Pose2& p, double lidar_x_m = 0.25) {
  nav::LidarRanges out{};
  const double lx = p.x_m + lidar_x_m * std::cos(p.yaw_rad);
  const double ly = p.y_m + lidar_x_m * std::sin(p.yaw_rad);
  for (std::size_t i = 0; i < nav::kLidarBeams; ++i) {
    const double a = p.yaw_rad + static_cast<double>(i) * 3.14159265358979323846 / 180.0;
    const float r = cast(g, extra, lx, ly, a);
    out[i] = r >= 0.12f ? r : 0.0f;
  }
  return out;
}

// The route: 0.5 m/s along a gentle S from (1.0, 1.0, 0), 1 ms steps; the true twist.
inline void route_twist(std::uint64_t frame, double& v_mps, double& w_radps) {
  const double t = static_cast<double>(frame) / 1000.0;
  v_mps = t < 1.0 ? 0.5 * t : 0.5;
  w_radps = 0.15 * std::sin(0.6 * t);
}

inline double err_m(const nav::Pose2& a, const nav::Pose2& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

}  // namespace harmoni::loc::test
