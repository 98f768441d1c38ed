#pragma once
// The robot description (DESIGN §4a): the one source of every mounting and geometry fact of the
// HARMONI robot, read from a TOML robot file (hal/robot/hunter-panda.toml is the built-in one
// written out). The firmware's geometry parameters (robot_params.hpp) and the simulator's world
// (robot_world.hpp, the MJCF scene) are both derived from it, so they cannot disagree. Each fact
// is stored once; derived values (minimum turn radius, footprint centre, fields of view) are
// functions.
//
// Frames: the base frame has its origin at the rear-axle midpoint on the floor, x forward, y
// left, z up (as firmware/nav's footprint). The FRA flange frame is Franka's panda_link8.
#include <array>
#include <string>
#include <vector>

namespace harmoni::hal {

struct RobotDescription {
  struct Base {
    double wheelbase_m = 0.0;
    double track_m = 0.0;                // front track, for the inner-wheel angle
    double max_central_steer_rad = 0.0;  // bicycle-model steering limit
    double max_inner_steer_rad = 0.0;    // inner front-wheel limit (the value sent in 0x111)
    double footprint_length_m = 0.0;     // the rectangle around the whole base
    double footprint_width_m = 0.0;
    double footprint_rear_m = 0.0;  // the footprint's rear edge this far behind the rear axle
  } base;
  struct Lidar {  // on the base; z is the scan plane's height above the floor
    double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
  } lidar;
  struct Fra {  // the FRA's link0 on the base deck; it faces the base's forward direction
    double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  } fra;
  struct Camera {  // eye-in-hand, on the FRA flange; its axes are the flange's (z looks out)
    double x_m = 0.0, y_m = 0.0, z_m = 0.0;
    double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
    int width_px = 0, height_px = 0;
    // OpenCV calibration YAML (hal/vision/camera_calibration.hpp) for the real camera; relative
    // to the working directory. "" = the intrinsics above with no distortion (the simulated
    // camera, and a real one not yet calibrated).
    std::string calibration_file;
  } camera;
  struct Bin {  // the bin's centre on the base deck
    double x_m = 0.0, y_m = 0.0;
  } bin;
  struct Marker {  // the ArUco marker the robot looks for
    int id = 0;
    double size_m = 0.0;           // the black square's side
    std::string dictionary;        // an OpenCV predefined dictionary's name, "DICT_4X4_50"
    int dictionary_index() const;  // its PREDEFINED_DICTIONARY_NAME value; -1 if unknown
  } marker;
  struct Franka {            // what the FCI adapter (hal/franka) sets on both arms
    double cutoff_hz = 0.0;  // libfranka's low-pass filter on the commanded torques
    // setCollisionBehavior: between lower and upper the contact flag, above upper the reflex.
    std::array<double, 7> lower_torque_Nm{}, upper_torque_Nm{};  // per joint
    std::array<double, 6> lower_force_N{}, upper_force_N{};      // x y z (N), R P Y (Nm)
    int rt_priority = 0;         // the FCI threads' SCHED_FIFO priority
    int command_timeout_ms = 0;  // an older torque command is not applied
  } franka;
  struct Hand {  // the Franka Hand on the follower
    double speed_mps = 0.0, force_N = 0.0;
    double epsilon_inner_m = 0.0, epsilon_outer_m = 0.0;  // grasp tolerance
  } hand;
  struct Devices {                         // harmoni-fw --check and the robot backend read them
    std::string leader_fci, follower_fci;  // IPv4 addresses of the two Panda controllers
    std::string can;                       // SocketCAN interface of the Hunter
    int can_bitrate = 0;                   // its bit rate (the Hunter's is 500 kbit/s)
    std::string lidar_serial;              // the lidar's serial port
    std::vector<std::string> cameras;      // camera devices, the eye-in-hand camera first
  } devices;

  // Derived, never stored.
  double min_turn_radius_m() const;          // at the rear axle: L / tan(max central steer)
  double footprint_center_offset_m() const;  // footprint centre ahead of the rear axle
  double camera_hfov_rad() const;            // 2 atan(width / 2 fx)
  double camera_vfov_rad() const;            // 2 atan(height / 2 fy)
};

// The built-in description: hal/robot/hunter-panda.toml (a test compares the two field by field).
const RobotDescription& builtin_robot();

struct RobotLoad {
  bool ok = false;
  std::string error;  // "FILE:LINE: section.key: what was wrong", or why the file is unreadable
  RobotDescription robot;
};

// Every field is required and checked (type, range; addresses, interface and device names);
// unknown sections and keys are refused with the nearest known name. `source` names the text
// in errors (the file's name).
RobotLoad parse_robot(const std::string& text, const std::string& source);
RobotLoad load_robot_file(const std::string& path);

// Dotted names ("lidar.x_m") of the fields where a and b differ; empty when they are equal.
std::vector<std::string> robot_differences(const RobotDescription& a, const RobotDescription& b);

}  // namespace harmoni::hal
