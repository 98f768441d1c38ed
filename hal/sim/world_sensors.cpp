#include "hal/sim/world_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace harmoni::hal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Slab test of a ray against an axis-aligned rectangle; returns the entry distance or +inf.
double ray_box(double x, double y, double dx, double dy, double x0, double y0, double x1,
               double y1) {
  double t0 = 0.0;
  double t1 = kInf;
  const double o[2] = {x, y};
  const double d[2] = {dx, dy};
  const double lo[2] = {x0, y0};
  const double hi[2] = {x1, y1};
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return kInf;
      continue;
    }
    double ta = (lo[k] - o[k]) / d[k];
    double tb = (hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0;
}

// Distance from point to an axis-aligned rectangle (0 inside).
double point_box(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = std::max({x0 - px, 0.0, px - x1});
  const double dy = std::max({y0 - py, 0.0, py - y1});
  return std::hypot(dx, dy);
}

}  // namespace

double cast_ray(const Scenario& sc, double x, double y, double a, double max_range,
                double plane_height_m) {
  const double dx = std::cos(a);
  const double dy = std::sin(a);
  double best = kInf;
  // Walls: the room's inside faces.
  if (dx > 1e-12) best = std::min(best, (sc.room_x_m - x) / dx);
  if (dx < -1e-12) best = std::min(best, (0.0 - x) / dx);
  if (dy > 1e-12) best = std::min(best, (sc.room_y_m - y) / dy);
  if (dy < -1e-12) best = std::min(best, (0.0 - y) / dy);
  for (const Obstacle& o : sc.obstacles) {
    if (o.height_m < plane_height_m) continue;  // under the scan plane
    const double t = ray_box(x, y, dx, dy, o.x_m - o.size_x_m / 2, o.y_m - o.size_y_m / 2,
                             o.x_m + o.size_x_m / 2, o.y_m + o.size_y_m / 2);
    best = std::min(best, t);
  }
  return best <= max_range ? best : kInf;
}

void simulate_scan(const Scenario& sc, const LidarModel& m, double base_x, double base_y,
                   double base_yaw, std::mt19937_64& rng, app::LidarScan& out) {
  std::normal_distribution<double> noise(0.0, m.noise_m);
  const double c = std::cos(base_yaw);
  const double s = std::sin(base_yaw);
  const double sx = base_x + c * m.mount_x_m - s * m.mount_y_m;
  const double sy = base_y + s * m.mount_x_m + c * m.mount_y_m;
  for (std::size_t i = 0; i < app::kLidarBeams; ++i) {
    const double a = base_yaw + m.mount_yaw_rad + static_cast<double>(i) * kPi / 180.0;
    const double r = cast_ray(sc, sx, sy, a, m.range_max_m, m.height_m);
    const double n = noise(rng);
    out.range_m[i] = (std::isfinite(r) && r >= m.range_min_m) ? static_cast<float>(r + n) : 0.0f;
  }
}

bool simulate_marker(const Scenario& sc, const CameraModel& m, const double cam_p[3],
                     const double cam_R[9], std::mt19937_64& rng, app::MarkerDetection& out) {
  // Marker on the object's face: the object centre a little above its stand.
  const double w[3] = {sc.object_x_m - cam_p[0], sc.object_y_m - cam_p[1],
                       sc.object_z_m + 0.02 - cam_p[2]};
  // Camera frame = Rᵀ·w (R row-major, columns are camera axes).
  double c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = cam_R[0 + k] * w[0] + cam_R[3 + k] * w[1] + cam_R[6 + k] * w[2];
  if (c[2] < m.range_min_m || c[2] > m.range_max_m) return false;
  if (std::fabs(std::atan2(c[0], c[2])) > m.hfov_rad / 2) return false;
  if (std::fabs(std::atan2(c[1], c[2])) > m.vfov_rad / 2) return false;
  // Occlusion by a box taller than the line of sight's lowest point (2D test on the floor plan).
  const double dist = std::hypot(w[0], w[1]);
  const double a = std::atan2(w[1], w[0]);
  for (const Obstacle& o : sc.obstacles) {
    const double t =
        ray_box(cam_p[0], cam_p[1], std::cos(a), std::sin(a), o.x_m - o.size_x_m / 2,
                o.y_m - o.size_y_m / 2, o.x_m + o.size_x_m / 2, o.y_m + o.size_y_m / 2);
    if (t < dist - 0.05) {
      const double z_at = cam_p[2] + (w[2]) * (t / std::max(dist, 1e-9));
      if (z_at < o.height_m) return false;
    }
  }
  std::normal_distribution<double> noise(0.0, m.noise_m);
  out.marker_id = sc.marker_id;
  out.x_m = c[0] + noise(rng);
  out.y_m = c[1] + noise(rng);
  out.z_m = c[2] + noise(rng);
  // The geometric model has no image: no corners to fit, and the detection is of this frame.
  out.reproj_err_px = 0.0;
  out.age_frames = 0;
  return true;
}

double footprint_clearance(const Scenario& sc, const BaseFootprint& fp, double x, double y,
                           double yaw) {
  // Sample the footprint outline and take the smallest distance to any box or wall.
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const double front = fp.length_m - fp.rear_m;
  const double half_w = fp.width_m / 2;
  double best = kInf;
  constexpr int kSteps = 12;
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k <= kSteps; ++k) {
      const double u = static_cast<double>(k) / kSteps;
      double lx = 0.0;
      double ly = 0.0;
      switch (side) {
        case 0:
          lx = -fp.rear_m + u * fp.length_m;
          ly = half_w;
          break;
        case 1:
          lx = -fp.rear_m + u * fp.length_m;
          ly = -half_w;
          break;
        case 2:
          lx = front;
          ly = -half_w + u * fp.width_m;
          break;
        default:
          lx = -fp.rear_m;
          ly = -half_w + u * fp.width_m;
          break;
      }
      const double px = x + c * lx - s * ly;
      const double py = y + s * lx + c * ly;
      best = std::min({best, px, py, sc.room_x_m - px, sc.room_y_m - py});
      for (const Obstacle& o : sc.obstacles) {
        best = std::min(best, point_box(px, py, o.x_m - o.size_x_m / 2, o.y_m - o.size_y_m / 2,
                                        o.x_m + o.size_x_m / 2, o.y_m + o.size_y_m / 2));
      }
    }
  }
  // A box small enough to sit wholly under the footprint touches no outline sample.
  for (const Obstacle& o : sc.obstacles) {
    const double rx = c * (o.x_m - x) + s * (o.y_m - y);
    const double ry = -s * (o.x_m - x) + c * (o.y_m - y);
    if (rx >= -fp.rear_m && rx <= front && std::fabs(ry) <= half_w) return 0.0;
  }
  return std::max(best, 0.0);
}

bool footprint_collides(const Scenario& sc, const BaseFootprint& fp, double x, double y,
                        double yaw) {
  return footprint_clearance(sc, fp, x, y, yaw) <= 1e-6;
}

}  // namespace harmoni::hal
