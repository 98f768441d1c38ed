#pragma once
// Stand-in for libfranka 0.9.2 include/franka/robot.h: the torque-only control loop and the
// members the adapter uses. Left out: the motion-generator control overloads, loadModel/Model,
// the 8-array setCollisionBehavior, setJointImpedance, setCartesianImpedance, setGuidingMode,
// setK, setEE, setLoad, setFilters, the realtime-priority helpers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "franka/control_types.h"
#include "franka/duration.h"
#include "franka/lowpass_filter.h"
#include "franka/robot_state.h"

namespace franka {

class Robot {
 public:
  using ServerVersion = uint16_t;

  // Throws NetworkException when nothing answers at the address.
  explicit Robot(const std::string& franka_address,
                 RealtimeConfig realtime_config = RealtimeConfig::kEnforce, size_t log_size = 50);
  Robot(Robot&& other) noexcept;
  Robot& operator=(Robot&& other) noexcept;
  virtual ~Robot() noexcept;
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  // Runs the torque callback at 1 kHz until it returns MotionFinished. Throws ControlException,
  // InvalidOperationException, NetworkException, RealtimeException, std::invalid_argument.
  void control(std::function<Torques(const RobotState&, franka::Duration)> control_callback,
               bool limit_rate = true, double cutoff_frequency = kDefaultCutoffFrequency);

  void read(std::function<bool(const RobotState&)> read_callback);
  RobotState readOnce();

  void setCollisionBehavior(const std::array<double, 7>& lower_torque_thresholds,
                            const std::array<double, 7>& upper_torque_thresholds,
                            const std::array<double, 6>& lower_force_thresholds,
                            const std::array<double, 6>& upper_force_thresholds);

  void automaticErrorRecovery();
  void stop();

  ServerVersion serverVersion() const noexcept;

 private:
  class Impl;
  std::shared_ptr<Impl> impl_;
  std::mutex control_mutex_;
};

}  // namespace franka
