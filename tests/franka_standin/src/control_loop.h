#pragma once
// Robot::Impl of the stand-in: one connection to one bench arm, its 1 kHz torque loop, its error
// flags and its fault slot.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "franka/log.h"
#include "franka/robot.h"
#include "franka_standin/bench.h"
#include "standin_internal.h"

namespace franka {

class Robot::Impl {
 public:
  Impl(std::string address, std::shared_ptr<franka_standin::Bench> bench,
       franka_standin::ArmPhysics* arm, RealtimeConfig realtime_config, size_t log_size);

  RealtimeConfig realtime_config() const { return realtime_config_; }

  void control(const std::function<Torques(const RobotState&, franka::Duration)>& callback,
               bool limit_rate, double cutoff_frequency);
  RobotState read_once();
  void set_collision_behavior(const std::array<double, 7>& lower_torque,
                              const std::array<double, 7>& upper_torque,
                              const std::array<double, 6>& lower_force,
                              const std::array<double, 6>& upper_force);
  void automatic_error_recovery();
  void stop();

 private:
  using Clock = std::chrono::steady_clock;  // CLOCK_MONOTONIC on Linux

  // The state the robot sends at grid tick `tick_ms` (ms since this connection started).
  RobotState receive(uint64_t tick_ms, bool moving);
  std::array<double, 7> shape(const Torques& command, const RobotState& state, bool limit_rate,
                              double cutoff_frequency) const;
  void log(const RobotState& state, const std::array<double, 7>& tau);
  std::vector<Record> flush_log();
  void throw_if_disconnected() const;
  // Raises one Errors flag (-1: none; sticky until automaticErrorRecovery), puts the robot in
  // reflex mode and returns the flags now set.
  std::array<bool, 41> raise_flag(int index);
  void sleep_until_tick(uint64_t tick_ms) const;
  uint64_t now_ms() const;

  const std::string address_;
  const std::shared_ptr<franka_standin::Bench> bench_;  // keeps the arm alive
  franka_standin::ArmPhysics* const arm_;
  const RealtimeConfig realtime_config_;
  const std::shared_ptr<standin_detail::FaultSlot> faults_;
  const Clock::time_point start_;

  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> disconnected_{false};
  std::atomic<bool> in_reflex_{false};

  mutable std::mutex mutex_;  // guards the members below (uncontended but for recovery)
  std::array<bool, 41> current_errors_{};
  std::array<bool, 41> last_motion_errors_{};
  std::array<double, 7> last_command_{};
  uint64_t last_time_ms_ = 0;
  std::array<double, 7> lower_torque_{}, upper_torque_{};
  std::array<double, 6> lower_force_{}, upper_force_{};

  std::vector<Record> log_;  // a ring of log_size records, written by the loop thread only
  size_t log_next_ = 0;
  size_t log_count_ = 0;
};

}  // namespace franka
