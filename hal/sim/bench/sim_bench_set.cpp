#include "hal/sim/bench/sim_bench_set.hpp"

#include <cstdio>

#include "hal/robot/robot_world.hpp"

namespace harmoni::hal {
namespace {

constexpr std::uint64_t kScanEveryFrames = 143;   // ~7 Hz, as harmoni sim
constexpr std::uint64_t kMarkerEveryFrames = 33;  // ~30 Hz

}  // namespace

SimSensorSource::SimSensorSource(std::shared_ptr<SimBench> bench, std::uint64_t seed)
    : bench_(std::move(bench)),
      lidar_(lidar_model(bench_->robot())),
      camera_(camera_model(bench_->robot())),
      rng_(seed * 7919U + 17U),
      base_{bench_->scenario().start_x_m, bench_->scenario().start_y_m,
            bench_->scenario().start_yaw_rad} {}

std::string SimSensorSource::open() { return {}; }

void SimSensorSource::read(std::uint64_t frame, app::CycleInput& in) {
  const Scenario& sc = bench_->scenario();
  if (frame % kScanEveryFrames == 0) {
    in.has_scan = true;
    simulate_scan(sc, lidar_, base_.x_m, base_.y_m, base_.yaw_rad, rng_, in.scan);
  }
  if (frame % kMarkerEveryFrames == 0) {
    const sim::FramePose cam = bench_->camera_pose();
    const double p[3] = {cam.p.x(), cam.p.y(), cam.p.z()};
    double R[9];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R[3 * r + c] = cam.R(r, c);
    }
    in.has_marker = simulate_marker(sc, camera_, p, R, rng_, in.marker);
  }
  if (!pose_sent_) {
    pose_sent_ = true;
    in.has_base_pose = true;
    in.base_pose = app::BasePose{sc.start_x_m, sc.start_y_m, sc.start_yaw_rad};
  }
}

void SimSensorSource::observe(const app::CycleOutput& out) {
  const app::BasePose& b = out.telemetry.base;
  base_ = sim::Pose2D{b.x_m, b.y_m, b.yaw_rad};
  // The operator model does not use the speed; the commanded one stands in for it.
  bench_->place_base(base_, out.telemetry.v_x_cmd_mps);
}

std::string SimSensorSource::describe() const {
  const Scenario& sc = bench_->scenario();
  char pose[120];
  std::snprintf(pose, sizeof pose, "(%.2f, %.2f, %.2f rad)", sc.start_x_m, sc.start_y_m,
                sc.start_yaw_rad);
  return "lidar: simulated ray cast (scenario " + sc.name + ")\n" +
         "camera: simulated marker detection from the MuJoCo eye-in-hand camera pose (scenario " +
         sc.name + ")\n" + "base pose: simulated fix at the scenario's start pose " + pose +
         ", then the core's odometry";
}

std::uint8_t SimOperatorStation::keys(std::uint64_t frame) {
  (void)frame;
  return bench_->take_keys();
}

void SimOperatorStation::show(const app::CycleOutput& out) {
  // The mode the notifications announce (the paper's visual flag), as harmoni sim's operator.
  bench_->show_mode(out.telemetry.mode);
}

std::unique_ptr<SimBenchSet> make_sim_bench(const Scenario& sc, const RobotDescription& robot,
                                            SimCondition condition, std::uint64_t seed,
                                            std::string& error, bool own_physics_thread) {
  error.clear();
  const RobotDescription::Devices& d = robot.devices;
  if (d.leader_fci.empty() || d.follower_fci.empty()) {
    error =
        "the simulated bench needs both FCI addresses in the robot file (devices.leader_fci "
        "and devices.follower_fci)";
    return nullptr;
  }
  if (d.leader_fci == d.follower_fci) {
    error = "devices.leader_fci and devices.follower_fci are both '" + d.leader_fci +
            "': the simulated bench needs one address per arm";
    return nullptr;
  }
  if (condition == SimCondition::kNoHaptic) {
    error =
        "the simulated bench's operator is haptic or distraction; for no-haptic set the "
        "core's parameter haptic.enabled = false";
    return nullptr;
  }
  OperatorConfig op;
  op.distraction = condition == SimCondition::kDistraction;
  auto set = std::make_unique<SimBenchSet>();
  set->bench = std::make_shared<SimBench>(sc, robot, op, seed);
  if (std::string e = set->bench->load(); !e.empty()) {
    error = "the simulated bench could not load its scene: " + e;
    return nullptr;
  }
  set->sensors = std::make_unique<SimSensorSource>(set->bench, seed);
  set->station = std::make_unique<SimOperatorStation>(set->bench);
  if (own_physics_thread) {
    set->bench->start();
  } else {
    set->bench->drive_from_arm_loops();
  }
  return set;
}

}  // namespace harmoni::hal
