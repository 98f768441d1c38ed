#include "firmware/nav/nav_config.hpp"

#include <cmath>

namespace harmoni::nav {

int NavConfig::rollout_steps() const {
  return static_cast<int>(std::lround(sim_time_s / sim_dt_s));
}

int NavConfig::output_poses() const {
  return static_cast<int>(std::lround(sim_time_s / output_dt_s)) + 1;
}

double NavConfig::min_turn_radius_m() const {
  return wheelbase_m / std::tan(max_central_steer_rad);
}

NavConfig nav_config_from_params(const core::ParamStore& p) {
  using core::ParamId;
  NavConfig c;
  c.footprint_length_m = p.get(ParamId::kNavFootprintLength);
  c.footprint_width_m = p.get(ParamId::kNavFootprintWidth);
  c.footprint_rear_m = p.get(ParamId::kNavFootprintRear);
  c.wheelbase_m = p.get(ParamId::kBaseWheelbase);
  c.max_central_steer_rad = p.get(ParamId::kBaseMaxCentralSteer);
  c.inflation_radius_m = p.get(ParamId::kNavInflationRadius);
  c.inflation_cost_scaling = p.get(ParamId::kNavInflationScaling);
  c.neutral_cost = p.get(ParamId::kNavNeutralCost);
  c.cost_factor = p.get(ParamId::kNavCostFactor);
  c.lidar_x_m = p.get(ParamId::kNavLidarX);
  c.lidar_y_m = p.get(ParamId::kNavLidarY);
  c.lidar_yaw_rad = p.get(ParamId::kNavLidarYaw);
  c.lidar_min_range_m = p.get(ParamId::kNavLidarMinRange);
  c.lidar_max_range_m = p.get(ParamId::kNavLidarMaxRange);
  c.lidar_mark_range_m = p.get(ParamId::kNavLidarMarkRange);
  c.lidar_clear_range_m = p.get(ParamId::kNavLidarClearRange);
  c.lidar_clear_on_no_return = p.get_bool(ParamId::kNavLidarClearNoReturn);
  c.sim_time_s = p.get(ParamId::kNavDwaSimTime);
  c.sim_dt_s = p.get(ParamId::kNavDwaSimDt);
  c.speed_samples = p.get_int(ParamId::kNavDwaSpeedSamples);
  c.steer_samples = p.get_int(ParamId::kNavDwaSteerSamples);
  c.max_speed_mps = p.get(ParamId::kNavDwaMaxSpeed);
  c.min_speed_mps = p.get(ParamId::kNavDwaMinSpeed);
  c.accel_mps2 = p.get(ParamId::kNavDwaAccel);
  c.steer_rate_radps = p.get(ParamId::kNavDwaSteerRate);
  c.window_s = p.get(ParamId::kNavDwaWindow);
  c.path_distance_bias = p.get(ParamId::kNavDwaPathBias);
  c.goal_distance_bias = p.get(ParamId::kNavDwaGoalBias);
  c.occdist_scale = p.get(ParamId::kNavDwaOccdistScale);
  c.speed_bias = p.get(ParamId::kNavDwaSpeedBias);
  c.output_dt_s = p.get(ParamId::kNavDwaOutputDt);
  c.goal_tolerance_m = p.get(ParamId::kNavGoalTolerance);
  c.near_obstacle_m = p.get(ParamId::kNavNearObstacle);
  c.slice_units = p.get_int(ParamId::kNavSliceUnits);
  return c;
}

const char* check_config(const NavConfig& c) {
  if (c.rollout_steps() < 1 || c.rollout_steps() > kMaxRolloutSteps)
    return "nav.dwa.sim_time / nav.dwa.sim_dt must give 1 to 400 rollout steps";
  if (c.output_poses() < 2 || c.output_poses() > kMaxTrajectoryPoses)
    return "nav.dwa.sim_time / nav.dwa.output_dt must give at most 800 output poses";
  if (c.speed_samples < 1 || c.speed_samples > kMaxSpeedSamples || c.steer_samples < 1 ||
      c.steer_samples > kMaxSteerSamples)
    return "nav.dwa.speed_samples and nav.dwa.steer_samples must be 1 to 32";
  if (c.footprint_rear_m >= c.footprint_length_m)
    return "nav.footprint.rear puts the whole footprint behind the rear axle";
  if (c.min_speed_mps > c.max_speed_mps) return "nav.dwa.min_speed is above nav.dwa.max_speed";
  if (c.slice_units < 1) return "nav.slice_units must be positive";
  return nullptr;
}

}  // namespace harmoni::nav
