// franka::Robot of the stand-in: the torque-only control loop with libfranka 0.9.2's semantics
// (libfranka-0.9.md §7) against the installed bench's ArmPhysics.
#include "franka/robot.h"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "control_loop.h"
#include "franka/exception.h"

namespace franka {

namespace {
constexpr uint16_t kServerVersion = 5;  // research_interface::robot::kVersion of 0.9.2

// RealtimeConfig::kEnforce: a PREEMPT_RT kernel and the highest SCHED_FIFO priority.
void enforce_realtime() {
  std::ifstream realtime("/sys/kernel/realtime");
  int flag = 0;
  if (!(realtime >> flag) || flag != 1) {
    throw RealtimeException("libfranka: Running kernel does not have realtime capabilities.");
  }
  sched_param param{};
  param.sched_priority = sched_get_priority_max(SCHED_FIFO);
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc != 0) {
    throw RealtimeException(std::string("libfranka: unable to set realtime scheduling: ") +
                            std::strerror(rc));
  }
}
}  // namespace

Robot::Robot(const std::string& franka_address, RealtimeConfig realtime_config, size_t log_size) {
  auto bench = franka_standin::installed_bench();
  franka_standin::ArmPhysics* arm = bench ? bench->arm(franka_address) : nullptr;
  if (arm == nullptr) {
    throw NetworkException("libfranka: Connection to FCI at '" + franka_address +
                           "' failed: no robot answers there (the stand-in's bench has no arm "
                           "at this address).");
  }
  impl_ = std::make_shared<Impl>(franka_address, std::move(bench), arm, realtime_config, log_size);
}

Robot::Robot(Robot&& other) noexcept {
  std::lock_guard<std::mutex> lock(other.control_mutex_);
  impl_ = std::move(other.impl_);
}

Robot& Robot::operator=(Robot&& other) noexcept {
  if (&other != this) {
    std::unique_lock<std::mutex> mine(control_mutex_, std::defer_lock);
    std::unique_lock<std::mutex> theirs(other.control_mutex_, std::defer_lock);
    std::lock(mine, theirs);
    impl_ = std::move(other.impl_);
  }
  return *this;
}

Robot::~Robot() noexcept = default;

namespace {
void assert_owning(const std::unique_lock<std::mutex>& lock) {
  if (!lock.owns_lock()) {
    throw InvalidOperationException(
        "libfranka robot: Cannot perform this operation while another control or read operation "
        "is running.");
  }
}
}  // namespace

// The callback by value, as libfranka 0.9.2 declares it.
// NOLINTNEXTLINE(performance-unnecessary-value-param)
void Robot::control(std::function<Torques(const RobotState&, franka::Duration)> control_callback,
                    bool limit_rate, double cutoff_frequency) {
  std::unique_lock<std::mutex> lock(control_mutex_, std::try_to_lock);
  assert_owning(lock);
  if (!control_callback) throw std::invalid_argument("libfranka: Invalid control callback given.");
  if (impl_->realtime_config() == RealtimeConfig::kEnforce) enforce_realtime();
  impl_->control(control_callback, limit_rate, cutoff_frequency);
}

// By value, as libfranka 0.9.2 declares it.
// NOLINTNEXTLINE(performance-unnecessary-value-param)
void Robot::read(std::function<bool(const RobotState&)> read_callback) {
  std::unique_lock<std::mutex> lock(control_mutex_, std::try_to_lock);
  assert_owning(lock);
  while (read_callback(impl_->read_once())) {
  }
}

RobotState Robot::readOnce() {
  std::unique_lock<std::mutex> lock(control_mutex_, std::try_to_lock);
  assert_owning(lock);
  return impl_->read_once();
}

void Robot::setCollisionBehavior(const std::array<double, 7>& lower_torque_thresholds,
                                 const std::array<double, 7>& upper_torque_thresholds,
                                 const std::array<double, 6>& lower_force_thresholds,
                                 const std::array<double, 6>& upper_force_thresholds) {
  impl_->set_collision_behavior(lower_torque_thresholds, upper_torque_thresholds,
                                lower_force_thresholds, upper_force_thresholds);
}

void Robot::automaticErrorRecovery() { impl_->automatic_error_recovery(); }

void Robot::stop() { impl_->stop(); }

Robot::ServerVersion Robot::serverVersion() const noexcept { return kServerVersion; }

}  // namespace franka
