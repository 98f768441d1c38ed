#pragma once
// The MuJoCo bench behind the libfranka stand-in (issue 13): what a franka::Robot or
// franka::Gripper built with the robot file's FCI addresses talks to in the hardware-in-the-loop
// run. Both arms live in one sim::ArmPlant with the scenario's scene (scene_for); the simulated
// operator's hand (hal/sim/operator_model.hpp) holds the leader. A physics thread steps the plant
// at 1 kHz on absolute CLOCK_MONOTONIC deadlines with each arm's newest commanded torque (held
// while no new one comes, as the robot holds its last command), the plant adding gravity as the
// FCI does, and the operator's wrench on the leader's flange. While an arm has no control loop
// (robot_mode kIdle) the bench holds its joints where the loop left them, as the robot's own
// controller does. The base is placed where the core's odometry says (SimSensorSource::observe),
// as `harmoni sim --base-can` does.
//
// Threads: the stand-in's control and gripper threads call ArmPhysics / HandPhysics, which take
// the bench's mutex (they are not the executive). The executive's side (the sensor source, the
// operator station, task()) never takes it: values cross in wait-free mailboxes.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "franka_standin/bench.h"
#include "hal/franka/mailbox.hpp"
#include "hal/robot/robot_description.hpp"
#include "hal/sim/hunter_emulator.hpp"
#include "hal/sim/mujoco/arm_plant.hpp"
#include "hal/sim/operator_model.hpp"
#include "hal/sim/runner/operator_view.hpp"
#include "hal/sim/runner/sim_runner.hpp"
#include "hal/sim/scenario.hpp"
#include "hal/sim/world_sensors.hpp"

namespace harmoni::hal {

// How the task stands, for the HIL run's report (published every physics step).
struct BenchTask {
  bool completed = false;  // the object in the bin and the leader back in navigation
  bool dropped = false;    // the core has been in DROP at least once
  bool object_in_bin = false;
  bool object_held = false;
  bool unstable = false;              // MuJoCo raised an instability warning
  std::uint8_t mode = 0;              // the mode the operator last saw (modes::Mode)
  std::uint64_t arm_collisions = 0;   // the plant's collision events (arm links)
  std::uint64_t base_collisions = 0;  // the base footprint starting to touch a box or wall
  double clearance_m = 0.0;           // base footprint to the nearest obstacle, now
  double min_clearance_m = 1e9;       // ... smallest so far
  std::uint64_t steps = 0;            // physics steps (ms of simulated time)
  std::uint64_t late_steps = 0;       // steps that started more than 1 ms after their deadline
  std::uint64_t resyncs = 0;          // deadlines moved to now after falling 20 ms behind
  bool physics_realtime = false;      // the physics thread got SCHED_FIFO (kPhysicsPriority)
};

class SimBench : public franka_standin::Bench {
 public:
  // The physics thread's SCHED_FIFO priority where permitted (else it runs as a normal thread):
  // above the FCI loops' default 80, as the real arms are hardware of their own.
  static constexpr int kPhysicsPriority = 70;

  SimBench(const Scenario& sc, const RobotDescription& robot, const OperatorConfig& op,
           std::uint64_t seed);
  ~SimBench() override;  // stops the physics thread
  SimBench(const SimBench&) = delete;
  SimBench& operator=(const SimBench&) = delete;

  // Loads the scene, puts the base at the scenario's start pose and the object on its stand.
  // Returns "" or what was wrong. Before start().
  std::string load();
  // The physics thread: started once, stopped and joined by stop() (idempotent). It asks for
  // SCHED_FIFO at kPhysicsPriority and carries on without it where that is not permitted.
  void start();
  void stop();
  bool running() const { return thread_.joinable(); }
  // Instead of start(): no physics thread; the arms' FCI loops advance the physics to the wall
  // clock each time they read a state (at most two 1 ms steps per read). One thread fewer to
  // wake every millisecond, for a host that cannot afford it (the one-CPU user-mode-linux guest
  // of the hardware-in-the-loop tests). The physics stands still while no arm loop runs.
  void drive_from_arm_loops() { driven_ = true; }

  // franka_standin::Bench: the robot description's devices.leader_fci / follower_fci; the Hand
  // answers on the follower's address.
  franka_standin::ArmPhysics* arm(const std::string& address) override;
  franka_standin::HandPhysics* hand(const std::string& address) override;

  // --- the executive's side: wait-free, each from one thread ---
  // The core's odometry (telemetry.base) and commanded speed: the base is placed there.
  void place_base(const sim::Pose2D& pose, double v_mps);
  // The mode the notifications announce (what the operator sees).
  void show_mode(std::uint8_t mode) { mode_.store(mode, std::memory_order_relaxed); }
  // The operator's key presses (app key bits) since the last call.
  std::uint8_t take_keys() { return keys_.exchange(0, std::memory_order_acq_rel); }
  // The eye-in-hand camera's newest world pose.
  sim::FramePose camera_pose() {
    PlainPose c{};
    sim::FramePose p;
    if (camera_.read(c)) {
      p.R = Eigen::Map<const Eigen::Matrix3d>(c.R.data());
      p.p = Eigen::Map<const Eigen::Vector3d>(c.p.data());
    }
    return p;
  }
  // The task's newest state. Any thread: readers queue only behind each other, never behind the
  // physics thread.
  BenchTask task() {
    std::lock_guard<std::mutex> lock(task_read_mu_);
    BenchTask t{};
    task_.read(t);
    return t;
  }

  const Scenario& scenario() const { return sc_; }
  const RobotDescription& robot() const { return robot_; }
  // Tests: the plant under the bench's lock (never from the executive).
  template <class F>
  auto with_plant(F&& f) {
    std::lock_guard<std::mutex> lock(mu_);
    return f(static_cast<const sim::ArmPlant&>(plant_));
  }
  // Tests: place things in the world (the object, ...) between two physics steps.
  template <class F>
  auto with_plant_mutable(F&& f) {
    std::lock_guard<std::mutex> lock(mu_);
    return f(plant_);
  }

 private:
  class ArmSide;
  class HandSide;
  // A FramePose as plain numbers (Eigen's types are not trivially copyable; a Mailbox's are).
  struct PlainPose {
    std::array<double, 9> R{};  // column-major, as Eigen stores it
    std::array<double, 3> p{};
  };
  struct BaseIn {
    sim::Pose2D pose{};
    double v_mps = 0.0;
  };

  void run();
  void step_locked();     // one physics step, mu_ held
  void advance_locked();  // driven mode: the steps due by now, mu_ held
  void publish_locked();

  const Scenario sc_;
  const RobotDescription robot_;
  const BaseFootprint footprint_;
  const LeaderHome home_;
  sim::ArmPlant plant_;
  OperatorModel op_;
  bool loaded_ = false;

  std::mutex mu_;  // the plant, the arms' commands and modes, the gripper command
  std::unique_ptr<ArmSide> lra_, fra_;
  std::unique_ptr<HandSide> hand_;
  bool gripper_close_ = false;
  std::uint64_t gripper_cmd_seq_ = 0;  // bumped by every Hand command (a newer one preempts)
  bool base_touching_ = false;

  Mailbox<BaseIn> base_in_;    // executive -> physics
  Mailbox<PlainPose> camera_;  // physics -> sensor source
  Mailbox<BenchTask> task_;    // physics -> task()
  std::mutex task_read_mu_;    // task()'s readers among themselves
  BenchTask task_now_;         // the physics thread's copy
  std::atomic<std::uint8_t> mode_{0};
  std::atomic<std::uint8_t> keys_{0};

  std::atomic<bool> stop_{false};
  std::thread thread_;
  bool driven_ = false;
  std::int64_t next_step_ns_ = 0;  // driven mode, mu_ held
};

}  // namespace harmoni::hal
