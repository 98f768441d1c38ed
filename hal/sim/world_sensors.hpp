#pragma once
// The simulated exteroceptive sensors: a 2D lidar by ray casting in a horizontal plane (a
// YDLidar X4-like sensor: 360 beams, 0.12-10 m), and an eye-in-hand camera model that yields
// marker detections (frustum, range, noise, marker id). Both see only what the scenario says
// they can: the lidar misses boxes below its plane; the camera sees the object's marker.
#include <cstdint>
#include <random>

#include "firmware/app/cycle_io.hpp"
#include "hal/sim/scenario.hpp"

namespace harmoni::hal {

// Mounting and field of view come from the robot description (hal/robot/robot_world.hpp);
// the defaults here are the built-in robot's.
struct LidarModel {
  double range_min_m = 0.12;
  double range_max_m = 10.0;
  double noise_m = 0.01;
  double mount_x_m = 0.25;     // ahead of the base origin (rear axle)
  double mount_y_m = 0.0;      // left of it
  double mount_yaw_rad = 0.0;  // beam 0 relative to the base heading
  double height_m = 0.30;      // the scan plane above the floor: lower boxes go unseen
};

// Distance along a ray from (x, y) at angle `a` to the nearest wall or box taller than the scan
// plane (plane_height_m above the floor); +inf if nothing within max_range.
double cast_ray(const Scenario& sc, double x, double y, double a, double max_range,
                double plane_height_m);

// One scan from the base pose; beam i at i degrees from the lidar's beam 0, 0 = no return.
void simulate_scan(const Scenario& sc, const LidarModel& m, double base_x, double base_y,
                   double base_yaw, std::mt19937_64& rng, app::LidarScan& out);

struct CameraModel {
  double hfov_rad = 1.2166;  // 2 atan(640 / 920): a RealSense-like colour camera at 1280 x 720
  double vfov_rad = 0.7475;  // 2 atan(360 / 920)
  double range_min_m = 0.1;
  double range_max_m = 2.5;
  double noise_m = 0.003;
};

// A detection when the marker lies in the frustum of a camera at world pose (p, R: columns are
// the camera axes, z looking out) and is not hidden by a box; position in the camera frame.
bool simulate_marker(const Scenario& sc, const CameraModel& m, const double cam_p[3],
                     const double cam_R[9], std::mt19937_64& rng, app::MarkerDetection& out);

// Hunter footprint about the rear-axle origin: length, width, overhang behind the axle (from
// the robot description; the defaults are the built-in robot's).
struct BaseFootprint {
  double length_m = 0.98;
  double width_m = 0.75;
  double rear_m = 0.21;
};

// Smallest distance from the base footprint (a rectangle) to any obstacle the lidar or the
// operator could hit (every box and wall), for the summary's minimum obstacle distance.
double footprint_clearance(const Scenario& sc, const BaseFootprint& fp, double x, double y,
                           double yaw);
bool footprint_collides(const Scenario& sc, const BaseFootprint& fp, double x, double y,
                        double yaw);

}  // namespace harmoni::hal
