#pragma once
// A simulated experiment (DESIGN §6): the room, its obstacles of three kinds, the start pose,
// the object with its marker, and what the simulated operator intends. Scenarios are TOML files;
// `paper` is built in and reproduces the paper's layout.
#include <string>
#include <vector>

#include "firmware/nav/nav_types.hpp"

namespace harmoni::hal {

enum class ObstacleKind {
  Known,      // in the map and seen by the lidar
  SemiKnown,  // not in the map, seen by the lidar when in range
  Unknown,    // neither: below the lidar plane, only the operator sees it
};
const char* obstacle_kind_name(ObstacleKind k);

// An axis-aligned box standing on the floor.
struct Obstacle {
  std::string name;
  ObstacleKind kind = ObstacleKind::Known;
  double x_m = 0.0, y_m = 0.0;  // centre
  double size_x_m = 0.5, size_y_m = 0.5;
  double height_m = 0.5;
};

struct Waypoint {
  double x_m = 0.0, y_m = 0.0;
};

struct Scenario {
  std::string name;
  double room_x_m = 8.0;  // walls enclose [0, room_x] x [0, room_y]
  double room_y_m = 5.0;
  double map_resolution_m = 0.05;
  std::string map_yaml;  // optional ROS map_server YAML; empty: rasterise walls + known boxes
  double start_x_m = 1.0, start_y_m = 2.5, start_yaw_rad = 0.0;
  double object_x_m = 7.0, object_y_m = 2.5, object_z_m = 0.4;  // top of its stand
  unsigned marker_id = 7;
  std::vector<Obstacle> obstacles;
  std::vector<Waypoint> operator_path;  // the operator's own preferred route to the object
  double operator_delay_s = 0.3;
  double operator_noise = 0.05;  // relative noise on the operator's commands
  double time_limit_s = 240.0;
};

// Parses a scenario file's text; relative paths resolve against `base_dir`. Returns "" or a
// sentence naming the line and field that is wrong.
std::string parse_scenario(const std::string& text, const std::string& base_dir, Scenario& out);
std::string load_scenario(const std::string& path, Scenario& out);
Scenario paper_scenario();

// The layout's sanity on its own (parse_scenario runs it): the start and the object inside the
// room, the start not inside an obstacle. Returns "" or a sentence naming the field.
std::string check_scenario_layout(const Scenario& s);
// The layout against the map the planner will get: the map covers the room, the start is on it
// and in a cell that is not occupied, and the goal (the pre-grasp base pose, goal_x/y_m) can be
// reached from the start through cells that are not occupied (a 4-connected flood fill; the
// footprint is the planner's business). Returns "" or a sentence naming the field.
std::string check_scenario_map(const Scenario& s, const nav::OccupancyGrid& map, double goal_x_m,
                               double goal_y_m);

}  // namespace harmoni::hal
