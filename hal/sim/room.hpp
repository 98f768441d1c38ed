#pragma once
// The room a run happens in, from its scenario (DESIGN §6): the map the planner gets and the goal
// (the pre-grasp base pose). The simulator and harmoni-fw --robot both use it; it needs no MuJoCo.
#include <string>

#include "firmware/nav/nav_types.hpp"
#include "hal/robot/robot_description.hpp"
#include "hal/sim/scenario.hpp"

namespace harmoni::hal {

// The scenario's map as the planner gets it: its map_server map, or the walls and the known
// boxes rasterised. Returns "" or what was wrong.
std::string scenario_map(const Scenario& sc, nav::OccupancyGrid& grid);
// Writes a grid as a ROS map_server map: FILE.yaml and the PGM beside it. Returns "" or why not.
std::string write_ros_map(const nav::OccupancyGrid& grid, const std::string& yaml_path);

// The pre-grasp base pose for a scenario: the object 0.32 m in front of the FRA's base.
void pregrasp_pose(const Scenario& sc, double& x_m, double& y_m, double& yaw_rad,
                   const RobotDescription& robot = builtin_robot());

}  // namespace harmoni::hal
