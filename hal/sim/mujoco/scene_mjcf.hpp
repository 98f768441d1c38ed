#pragma once
// The MJCF of the HARMONI plant, written by the project (DESIGN §4, issue 7): two prefixed copies
// of the Panda with the Franka Hand ("lra_", "fra_"), the LRA on a bench, the FRA on the Hunter
// (a mocap body the simulator moves every step), a bin on the Hunter, a stand and the object, the
// floor. Joint origins, axes, limits and inertials are the numbers of host/codegen/panda.urdf
// (tests/sim checks both the kinematics and the inertials against it); joint friction and
// damping are Gaz et al.'s classical model (../shared/reference/panda.md §5.3).
//
// scene.xml beside this file is this generator's output for the default SceneConfig
// (regenerate with the harmoni-sim-mjcf tool; tests/sim checks it is up to date).
#include <string>

namespace harmoni::sim {

struct SceneConfig {
  // The leader's bench, in the world; the LRA base sits on its top, rotated by the yaw.
  double lra_bench_x_m = -1.5;
  double lra_bench_y_m = 2.5;
  double lra_bench_yaw_rad = 0.0;
  double lra_bench_height_m = 0.75;
  // The Hunter: base frame at the rear-axle midpoint on the floor, x forward (as firmware/nav's
  // footprint); the deck is the box's top.
  double base_length_m = 0.98;
  double base_width_m = 0.75;
  double base_center_offset_m = 0.325;  // footprint centre ahead of the rear axle
  double base_clearance_m = 0.05;
  double base_deck_height_m = 0.35;
  // FRA link0 on the deck, in the base frame, ahead of the rear axle.
  double fra_mount_x_m = 0.30;
  double fra_mount_y_m = -0.25;
  // The bin on the deck, in the base frame (inner size, walls 1 cm). Its centre is under the
  // TCP at firmware/modes/poses.hpp kFraBin_rad: mount + (-0.198, 0.580).
  double bin_x_m = 0.10;
  double bin_y_m = 0.33;
  double bin_inner_m = 0.20;
  // The eye-in-hand camera on the flange (panda_link8) of both arms, axes the flange's, and its
  // vertical field of view (for rendering only: the camera model yields the detections).
  double camera_x_m = 0.05;
  double camera_y_m = 0.0;
  double camera_z_m = 0.0;
  double camera_fovy_deg = 58.0;
  double bin_wall_height_m = 0.12;
  // The stand (a mocap body, 0.4 m tall) and the object on it (DESIGN §6 layout).
  double stand_x_m = 7.0;
  double stand_y_m = 2.5;
  double stand_height_m = 0.4;
  double object_size_m = 0.04;
  double object_mass_kg = 0.05;
  // Initial base pose (DESIGN §6 start pose).
  double base_x_m = 1.0;
  double base_y_m = 2.5;
  double base_yaw_rad = 0.0;
};

// The whole scene as MJCF text.
std::string scene_mjcf(const SceneConfig& config = SceneConfig{});

// Gripper model constants, shared by the MJCF and the plant.
inline constexpr double kFingerOpen_m = 0.04;  // per finger (URDF limit)
// The open servo target, 0.5 mm short of the limit: resting on the limit would keep four limit
// constraints active every step for nothing.
inline constexpr double kFingerOpenTarget_m = 0.0395;
inline constexpr double kFingerForce_N = 20.0;   // per finger, the position servo's force limit
inline constexpr double kFingerSpeed_mps = 0.1;  // free closing speed per finger (0.2 m/s width)

}  // namespace harmoni::sim
