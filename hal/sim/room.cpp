#include "hal/sim/room.hpp"

#include <cmath>
#include <cstdio>

#include "hal/common/atomic_file.hpp"
#include "hal/sim/map_loader.hpp"

namespace harmoni::hal {
namespace {

constexpr double kPregraspAhead_m = 0.32;

}  // namespace

void pregrasp_pose(const Scenario& sc, double& x_m, double& y_m, double& yaw_rad,
                   const RobotDescription& robot) {
  // Facing +x at the object (the paper's room: the object faces the start).
  yaw_rad = 0.0;
  x_m = sc.object_x_m - kPregraspAhead_m - robot.fra.x_m;
  y_m = sc.object_y_m - robot.fra.y_m;
}

std::string scenario_map(const Scenario& sc, nav::OccupancyGrid& grid) {
  if (!sc.map_yaml.empty()) {
    const MapLoadResult r = load_ros_map(sc.map_yaml, grid);
    return r.ok ? std::string() : r.error;
  }
  nav::GridGeometry& g = grid.geometry;
  g.resolution_m = sc.map_resolution_m;
  g.width = static_cast<int>(std::ceil(sc.room_x_m / g.resolution_m)) + 2;
  g.height = static_cast<int>(std::ceil(sc.room_y_m / g.resolution_m)) + 2;
  g.origin_x_m = -g.resolution_m;
  g.origin_y_m = -g.resolution_m;
  if (g.width > nav::kMaxGridWidth || g.height > nav::kMaxGridHeight) {
    return "the room does not fit the planner's 400 x 400 cells at this resolution";
  }
  for (int cy = 0; cy < g.height; ++cy) {
    for (int cx = 0; cx < g.width; ++cx) {
      const nav::Point2 c = g.cell_center(cx, cy);
      bool occ = c.x_m < 0.0 || c.y_m < 0.0 || c.x_m > sc.room_x_m || c.y_m > sc.room_y_m;
      for (const Obstacle& o : sc.obstacles) {
        if (o.kind != ObstacleKind::Known) continue;
        occ = occ || (std::fabs(c.x_m - o.x_m) <= o.size_x_m / 2 &&
                      std::fabs(c.y_m - o.y_m) <= o.size_y_m / 2);
      }
      grid.set(cx, cy, occ ? nav::kOccOccupied : nav::kOccFree);
    }
  }
  return {};
}

std::string write_ros_map(const nav::OccupancyGrid& grid, const std::string& yaml_path) {
  const auto slash = yaml_path.find_last_of('/');
  const std::string stem = yaml_path.substr(slash == std::string::npos ? 0 : slash + 1);
  const std::string base = stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".yaml") == 0
                               ? stem.substr(0, stem.size() - 5)
                               : stem;
  const std::string dir = slash == std::string::npos ? "" : yaml_path.substr(0, slash + 1);
  const std::string pgm_name = base + ".pgm";
  const nav::GridGeometry& g = grid.geometry;
  // Both files through AtomicFile: a failed write leaves neither half-written.
  AtomicFile p;
  if (std::string e = p.open(dir + pgm_name); !e.empty()) return e;
  std::fprintf(p.file(), "P5\n%d %d\n255\n", g.width, g.height);
  for (int row = 0; row < g.height; ++row) {  // the image's first row is the map's top
    const int cy = g.height - 1 - row;
    for (int cx = 0; cx < g.width; ++cx) {
      const std::uint8_t v = grid.at(cx, cy);
      std::fputc(v == nav::kOccOccupied ? 0 : (v == nav::kOccFree ? 254 : 205), p.file());
    }
  }
  if (std::string e = p.commit(); !e.empty()) return e;
  AtomicFile y;
  if (std::string e = y.open(yaml_path); !e.empty()) return e;
  std::fprintf(y.file(),
               "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\nnegate: 0\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
               pgm_name.c_str(), g.resolution_m, g.origin_x_m, g.origin_y_m);
  return y.commit();
}

}  // namespace harmoni::hal
