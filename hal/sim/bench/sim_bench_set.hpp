#pragma once
// The simulated world of the hardware-in-the-loop run (issue 13) as harmoni-fw's robot backend
// sees it: the MuJoCo bench behind the libfranka stand-in (both arms, the Hand), and the inputs
// the drivers will provide once the sensors issue lands (lidar, camera marker detections, the
// base pose fix) and the simulated operator's station, through the interfaces in
// hal/target/sensors.hpp. Host build only (MuJoCo).
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "hal/sim/bench/sim_bench.hpp"
#include "hal/target/sensors.hpp"

namespace harmoni::hal {

// Lidar every 143 frames (~7 Hz) by ray casting from where the core's odometry puts the base; a
// marker detection every 33 frames (~30 Hz) from the plant's eye-in-hand camera pose (the
// physics thread publishes it; read() never waits for it); the base pose fix once, at the start
// pose, on the first frame read (the core dead-reckons from the Hunter's 0x221 after that).
class SimSensorSource : public SensorSource {
 public:
  SimSensorSource(std::shared_ptr<SimBench> bench, std::uint64_t seed);
  std::string open() override;
  void read(std::uint64_t frame, app::CycleInput& in) override;
  void observe(const app::CycleOutput& out) override;
  std::string describe() const override;

 private:
  std::shared_ptr<SimBench> bench_;
  const LidarModel lidar_;
  const CameraModel camera_;
  std::mt19937_64 rng_;
  sim::Pose2D base_{};
  bool pose_sent_ = false;
};

// The simulated operator's keys (pressed by the operator model on the bench's physics thread)
// and what they see: show() hands the mode the notifications announce to the operator.
class SimOperatorStation : public OperatorStation {
 public:
  explicit SimOperatorStation(std::shared_ptr<SimBench> bench) : bench_(std::move(bench)) {}
  std::uint8_t keys(std::uint64_t frame) override;
  void show(const app::CycleOutput& out) override;

 private:
  std::shared_ptr<SimBench> bench_;
};

struct SimBenchSet {
  // Install it with franka_standin::install_bench(bench) before the FrankaArms start; its
  // physics thread runs from make_sim_bench on. bench->stop() ends it (the destructor does too,
  // once the installed copy is gone: install_bench(nullptr)).
  std::shared_ptr<SimBench> bench;
  std::unique_ptr<SimSensorSource> sensors;
  std::unique_ptr<SimOperatorStation> station;
};

// Builds the bench for a scenario and a robot (its devices.leader_fci / follower_fci are the
// addresses the arms answer on, the follower's also the Hand's), loads the scene and starts the
// physics thread (own_physics_thread false: the arms' FCI loops drive it,
// SimBench::drive_from_arm_loops). The operator's condition: haptic or distraction (no-haptic is a
// parameter of the core, haptic.enabled = false, set through harmoni-fw's parameters; refused
// here). nullptr and `error` set to a sentence when something was wrong.
std::unique_ptr<SimBenchSet> make_sim_bench(const Scenario& sc, const RobotDescription& robot,
                                            SimCondition condition, std::uint64_t seed,
                                            std::string& error, bool own_physics_thread = true);

}  // namespace harmoni::hal
