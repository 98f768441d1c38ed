#pragma once
// The simulator's side of the robot description: the sensor models, the footprint the collision
// metrics use and the emulated Hunter's geometry, all from one RobotDescription (the MJCF scene
// is built from it in hal/sim/runner's scene_for). The firmware's side is robot_params.hpp.
#include "firmware/base/ackermann.hpp"
#include "hal/robot/robot_description.hpp"
#include "hal/sim/world_sensors.hpp"

namespace harmoni::hal {

LidarModel lidar_model(const RobotDescription& r);
CameraModel camera_model(const RobotDescription& r);
BaseFootprint base_footprint(const RobotDescription& r);
// Wheelbase, track and steering limits of the emulated Hunter (other fields keep their defaults).
base::AckermannLimits hunter_geometry(const RobotDescription& r);

}  // namespace harmoni::hal
