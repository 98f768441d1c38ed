#include "hal/robot/robot_world.hpp"

namespace harmoni::hal {

LidarModel lidar_model(const RobotDescription& r) {
  LidarModel m;
  m.mount_x_m = r.lidar.x_m;
  m.mount_y_m = r.lidar.y_m;
  m.mount_yaw_rad = r.lidar.yaw_rad;
  m.height_m = r.lidar.z_m;
  return m;
}

CameraModel camera_model(const RobotDescription& r) {
  CameraModel m;
  m.hfov_rad = r.camera_hfov_rad();
  m.vfov_rad = r.camera_vfov_rad();
  return m;
}

BaseFootprint base_footprint(const RobotDescription& r) {
  return BaseFootprint{r.base.footprint_length_m, r.base.footprint_width_m,
                       r.base.footprint_rear_m};
}

base::AckermannLimits hunter_geometry(const RobotDescription& r) {
  base::AckermannLimits g;
  g.wheelbase_m = r.base.wheelbase_m;
  g.track_m = r.base.track_m;
  g.max_central_rad = r.base.max_central_steer_rad;
  g.max_inner_rad = r.base.max_inner_steer_rad;
  return g;
}

}  // namespace harmoni::hal
