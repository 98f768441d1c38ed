#pragma once
// Every tunable of the navigation stack in one struct, filled from the parameter table (the
// "--- nav ---" section of param_list.inc). Defaults are the table's defaults.
#include <cstdint>

#include "firmware/core/params.hpp"

namespace harmoni::nav {

inline constexpr int kMaxSpeedSamples = 32;
inline constexpr int kMaxSteerSamples = 32;
inline constexpr int kMaxRolloutSteps = 400;     // sim_time / sim_dt
inline constexpr int kMaxTrajectoryPoses = 801;  // sim_time / output_dt + 1

struct NavConfig {
  // Footprint (rectangle in the base frame, origin at the rear-axle midpoint, x forward) and the
  // bicycle model. Each fact once: the wheelbase and the steering limit are the base's
  // (base.wheelbase, base.max_central_steer); the turn radius and the footprint centre derive.
  double footprint_length_m = 0.98;
  double footprint_width_m = 0.75;
  double footprint_rear_m = 0.21;  // the rear edge behind the rear axle
  double wheelbase_m = 0.65;
  double max_central_steer_rad = 0.461;
  // Costmap and plan.
  double inflation_radius_m = 1.0;
  double inflation_cost_scaling = 10.0;
  double neutral_cost = 50.0;
  double cost_factor = 0.8;
  // Lidar mounting and ranges.
  double lidar_x_m = 0.40;
  double lidar_y_m = 0.0;
  double lidar_yaw_rad = 0.0;
  double lidar_min_range_m = 0.12;
  double lidar_max_range_m = 10.0;
  double lidar_mark_range_m = 5.0;
  double lidar_clear_range_m = 6.0;
  bool lidar_clear_on_no_return = false;
  // DWA.
  double sim_time_s = 1.7;
  double sim_dt_s = 0.05;
  int speed_samples = 20;
  int steer_samples = 20;
  double max_speed_mps = 0.5;
  double min_speed_mps = 0.0;
  double accel_mps2 = 1.0;
  double steer_rate_radps = 1.0;
  double window_s = 1.0;
  double path_distance_bias = 0.6;
  double goal_distance_bias = 0.8;
  double occdist_scale = 0.01;
  double speed_bias = 0.5;  // Fox 1997's velocity term: a car cannot turn on the spot
  double output_dt_s = 0.01;
  double goal_tolerance_m = 0.2;
  double near_obstacle_m = 0.5;
  std::int32_t slice_units = 3000;

  int rollout_steps() const;
  int output_poses() const;
  // Largest central steering angle: the base's limit.
  double max_steer_rad() const { return max_central_steer_rad; }
  // Tightest turn at the rear axle, L / tan(max central steer) (1.309 m for the Hunter 2.0).
  double min_turn_radius_m() const;
  // Footprint centre ahead of the rear axle: length / 2 - rear.
  double footprint_center_offset_m() const { return footprint_length_m / 2 - footprint_rear_m; }
};

NavConfig nav_config_from_params(const core::ParamStore& p);

// nullptr if the configuration fits the fixed arrays, else a sentence saying what does not.
const char* check_config(const NavConfig& c);

}  // namespace harmoni::nav
