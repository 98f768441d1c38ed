#pragma once
// `harmoni sim`: the paper's task end to end (DESIGN §4, §6). The same Controller as on the
// target; only the world behind it is simulated: MuJoCo for both arms, the Hunter emulator on the
// CAN frames the core sends, a ray-cast lidar, the eye-in-hand camera and the operator model.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "firmware/nav/nav_types.hpp"
#include "hal/posix/link_setup.hpp"
#include "hal/robot/robot_description.hpp"
#include "hal/sim/mujoco/scene_mjcf.hpp"
#include "hal/sim/room.hpp"
#include "hal/sim/scenario.hpp"

namespace harmoni::hal {

enum class SimCondition { kHaptic, kNoHaptic, kDistraction };
const char* condition_name(SimCondition c);

// Where the core's marker detections come from: the eye-in-hand camera's rendered images through
// the marker detector (hal/vision, issue 14; needs the vision build), or the geometric frustum
// model (world_sensors.hpp) that yields a detection without an image.
enum class MarkerSource { kGeometric, kRendered };
const char* marker_source_name(MarkerSource m);
// kGeometric (see sim_runner.cpp for why the rendered camera is not yet the default).
MarkerSource default_marker_source();

struct SimOptions {
  Scenario scenario;
  // The robot (DESIGN §4a): the MJCF mounts, the sensor models, the footprint of the collision
  // metrics and the emulated Hunter come from it, and so do the firmware's geometry parameters
  // (init frames before the loop, recorded in the trace when they differ from the defaults).
  RobotDescription robot = builtin_robot();
  SimCondition condition = SimCondition::kHaptic;
  MarkerSource marker = default_marker_source();
  std::uint64_t seed = 1;
  std::string log_path;    // empty: no log
  std::string trace_path;  // empty: no input trace (every CycleInput, for harmoni replay)
  // Non-empty: talk to the Hunter over this SocketCAN interface (a real base, or
  // `harmoni hunter-emu --can IFACE` in another process) instead of the in-process emulator.
  // The loop then runs paced at real time, and the base pose comes from the 0x221 odometry.
  std::string base_can;
  // The lidar: false, the ray cast handed to the core as ready beams (deterministic); true, the
  // ray cast through the YDLidar X4 emulator on a pseudo-terminal and the real driver
  // (hal/ydlidar), paced at real time like base_can.
  bool lidar_pty = false;
  std::function<void(const std::string&)> progress;  // a line every few simulated seconds
  // The host link, as on harmoni-fw (--link, --key, --params): people tune the simulated robot
  // with `harmoni ctl` exactly as the real one. Commands enter the recorded trace, so a replay
  // reproduces a tuned run too.
  LinkOptions link;
  LinkSay say;                 // the link's messages (warnings, "host link on ADDR:PORT")
  bool realtime = false;       // pace frames to the wall clock (always with base_can)
  double linger_s = 0.0;       // after the run, keep answering the link this long
  std::function<bool()> stop;  // polled every frame: true ends the run (SIGINT, SIGTERM)
  // The simulator's ground-truth pose fix every 100 ms instead of the core's particle filter
  // (loc.enabled = 0 at frame 0), to compare against.
  bool ground_truth_pose = false;
  // The initial pose the core is given is this far off the true start, to the base's left
  // (a kidnapped start: the filter recovers or says it is lost).
  double initial_pose_error_m = 0.0;
  // The emulated Hunter's odometry error (scale, steering bias, slip) is drawn from the seed;
  // false: exact odometry.
  bool odometry_error = true;
};

struct SimSummary {
  bool completed = false;  // the object is in the bin and the leader back in navigation
  std::string outcome;     // a sentence: what happened, or why the run stopped
  double nav_time_s = 0.0;
  double manip_time_s = 0.0;
  double dev_mae_x_m = 0.0;  // along-track, base vs the reference pose it was pulled to
  double dev_mae_y_m = 0.0;  // cross-track
  // Distance of the base's track from the reference track (nearest segment within 3 s):
  // leaving the reference line, independent of lagging along it.
  double path_dev_mae_m = 0.0;
  double path_dev_max_m = 0.0;
  // Distance of the base's track from the first global plan (the route before any driving).
  double plan_dev_mae_m = 0.0;
  double plan_dev_max_m = 0.0;
  std::uint64_t collisions = 0;
  double min_obstacle_dist_m = 0.0;
  std::uint64_t frames = 0;
  double realtime_factor = 0.0;  // simulated seconds per wall-clock second
  double worst_frame_us = 0.0;   // longest Controller::step
  std::uint32_t mode_changes = 0;
  std::uint32_t distractions = 0;
  std::string error;               // set if the run could not start (bad scenario, map, model)
  int error_status = 2;            // exit status for `error`: 2 bad input, 1 the run itself failed
  std::uint64_t late_wakeups = 0;  // paced runs: frames started more than 2 ms late
  std::uint64_t overruns = 0;      // paced runs: executive task-budget overruns
  std::string link_counters;       // the host link's counters line, if it ran
  std::string lidar_status;        // with lidar_pty: the driver's counters at the end
  // The core's pose estimate against the true base pose, every 10 ms over the run.
  double loc_err_mean_m = 0.0;
  double loc_err_p95_m = 0.0;
  double loc_err_max_m = 0.0;
  double loc_heading_err_mean_deg = 0.0;
  std::uint32_t loc_lost = 0;  // "localisation lost" notifications
};

SimSummary run_sim(const SimOptions& opt);

// The deviation metric's lag, in its 10 ms samples: the cue pulls the base towards the
// trajectory pose `lookahead_steps` poses ahead, each `output_dt_s` apart (haptic.lookahead_steps
// and nav.dwa.output_dt), so the base is compared with the reference that much later.
inline std::size_t deviation_lag_samples(std::int64_t lookahead_steps, double output_dt_s) {
  const double samples = static_cast<double>(lookahead_steps) * output_dt_s / 0.010;
  return samples > 0.0 ? static_cast<std::size_t>(samples + 0.5) : 0;
}

// The MuJoCo scene of a scenario with this robot: FRA mount, deck, bin, chassis, camera.
sim::SceneConfig scene_for(const Scenario& sc, const RobotDescription& robot);

}  // namespace harmoni::hal
