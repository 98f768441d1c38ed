// The stand-in's torque-only control loop (libfranka-0.9.md §7): the first state before any
// callback, Duration 0 on the first call, then per cycle the callback, the low-pass filter, the
// rate limiter and the finite check, the command to the bench, the next state on the next 1 ms
// tick of CLOCK_MONOTONIC (absolute deadlines; a late cycle shows up as a 2, 3, ... ms Duration).
#include "control_loop.h"

#include <time.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "franka/exception.h"
#include "franka/lowpass_filter.h"
#include "franka/rate_limiting.h"

namespace franka {

Robot::Impl::Impl(std::string address, std::shared_ptr<franka_standin::Bench> bench,
                  franka_standin::ArmPhysics* arm, RealtimeConfig realtime_config, size_t log_size)
    : address_(std::move(address)),
      bench_(std::move(bench)),
      arm_(arm),
      realtime_config_(realtime_config),
      faults_(standin_detail::fault_slot(address_)),
      start_(Clock::now()),
      log_(log_size, Record{}) {}

uint64_t Robot::Impl::now_ms() const {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start_).count());
}

void Robot::Impl::sleep_until_tick(uint64_t tick_ms) const {
  const auto deadline = start_ + std::chrono::milliseconds(tick_ms);
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.time_since_epoch());
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns.count() / 1000000000);
  ts.tv_nsec = static_cast<long>(ns.count() % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void Robot::Impl::throw_if_disconnected() const {
  if (disconnected_.load(std::memory_order_acquire)) {
    throw NetworkException("libfranka: the connection to '" + address_ +
                           "' was lost; construct a new franka::Robot to reconnect.");
  }
}

RobotState Robot::Impl::receive(uint64_t tick_ms, bool moving) {
  RobotState s;
  arm_->read(s);
  std::lock_guard<std::mutex> lock(mutex_);
  // Bench-raised flags are as sticky as injected ones.
  const std::array<bool, 41> bench_flags = [&s] {
    std::array<bool, 41> flags{};
    const Errors& e = s.current_errors;
    std::size_t i = 0;
#define FRANKA_STANDIN_COPY_FLAG(name) flags[i++] = e.name;
    FRANKA_STANDIN_ERROR_FLAGS(FRANKA_STANDIN_COPY_FLAG)
#undef FRANKA_STANDIN_COPY_FLAG
    return flags;
  }();
  for (std::size_t i = 0; i < current_errors_.size(); ++i) current_errors_[i] |= bench_flags[i];
  if (tick_ms <= last_time_ms_) tick_ms = last_time_ms_ + 1;  // strictly monotonic
  last_time_ms_ = tick_ms;
  s.time = Duration(tick_ms);
  s.tau_J_d = last_command_;
  s.current_errors = Errors(current_errors_);
  s.last_motion_errors = Errors(last_motion_errors_);
  if (in_reflex_.load()) {
    s.robot_mode = RobotMode::kReflex;
  } else {
    s.robot_mode = moving ? RobotMode::kMove : RobotMode::kIdle;
  }
  s.control_command_success_rate = moving ? 1.0 : 0.0;
  return s;
}

std::array<double, 7> Robot::Impl::shape(const Torques& command, const RobotState& state,
                                         bool limit_rate, double cutoff_frequency) const {
  std::array<double, 7> tau = command.tau_J;
  if (cutoff_frequency < kMaxCutoffFrequency) {
    for (std::size_t i = 0; i < tau.size(); ++i) {
      tau[i] = lowpassFilter(kDeltaT, tau[i], state.tau_J_d[i], cutoff_frequency);
    }
  }
  if (limit_rate) tau = limitRate(kMaxTorqueRate, tau, state.tau_J_d);
  for (double t : tau) {
    if (!std::isfinite(t)) {
      throw std::invalid_argument("libfranka: Commanding value is infinite or NaN.");
    }
  }
  return tau;
}

void Robot::Impl::log(const RobotState& state, const std::array<double, 7>& tau) {
  if (log_.empty()) return;
  Record& r = log_[log_next_];
  r.state = state;
  r.command.torques.tau_J = tau;
  log_next_ = (log_next_ + 1) % log_.size();
  if (log_count_ < log_.size()) ++log_count_;
}

std::vector<Record> Robot::Impl::flush_log() {
  std::vector<Record> out;
  out.reserve(log_count_);
  const size_t first = (log_next_ + log_.size() - log_count_) % (log_.empty() ? 1 : log_.size());
  for (size_t k = 0; k < log_count_; ++k) out.push_back(log_[(first + k) % log_.size()]);
  log_count_ = 0;
  log_next_ = 0;
  return out;
}

std::array<bool, 41> Robot::Impl::raise_flag(int index) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (index >= 0) current_errors_[static_cast<std::size_t>(index)] = true;
  last_motion_errors_ = current_errors_;
  in_reflex_.store(true);
  return current_errors_;
}

void Robot::Impl::control(
    const std::function<Torques(const RobotState&, franka::Duration)>& callback, bool limit_rate,
    double cutoff_frequency) {
  throw_if_disconnected();
  if (!(cutoff_frequency > 0.0) || cutoff_frequency > kMaxCutoffFrequency) {
    throw std::invalid_argument("libfranka: cutoff_frequency must lie in (0, 1000] Hz.");
  }
  if (in_reflex_.load()) {
    throw ControlException(
        "libfranka: Move command rejected: the robot is in reflex mode; call "
        "automaticErrorRecovery() first.");
  }
  stop_requested_.store(false);
  log_count_ = 0;
  log_next_ = 0;

  // The motion ends (robot_mode kIdle) on every way out, exceptions included.
  struct MovingGuard {
    franka_standin::ArmPhysics* arm;
    explicit MovingGuard(franka_standin::ArmPhysics* a) : arm(a) { arm->set_moving(true); }
    ~MovingGuard() { arm->set_moving(false); }
  } moving(arm_);

  uint64_t tick = now_ms() + 1;
  sleep_until_tick(tick);
  RobotState state = receive(tick, true);
  Duration previous_time = state.time;
  bool first = true;
  for (;;) {
    // The state's motion-error flags end the motion (§7.6); so do injected faults and stop().
    std::string text;
    int flag = -1;
    const standin_detail::FaultKind fault = standin_detail::take_fault(*faults_, text, flag);
    if (fault == standin_detail::FaultKind::kNetwork) {
      disconnected_.store(true, std::memory_order_release);
      throw NetworkException(text);
    }
    if (fault == standin_detail::FaultKind::kControl) {
      state.current_errors = Errors(raise_flag(flag));
      state.robot_mode = RobotMode::kReflex;
      log(state, last_command_);
      throw ControlException(text, flush_log());
    }
    if (static_cast<bool>(state.current_errors)) {
      raise_flag(-1);
      log(state, last_command_);
      throw ControlException(
          "libfranka: Motion aborted by reflex! " + static_cast<std::string>(state.current_errors),
          flush_log());
    }
    if (stop_requested_.load()) {
      throw ControlException("libfranka: Motion aborted: Robot::stop() was called.", flush_log());
    }

    const Duration period = first ? Duration(0) : state.time - previous_time;
    first = false;
    previous_time = state.time;
    const Torques command = callback(state, period);
    const std::array<double, 7> tau = shape(command, state, limit_rate, cutoff_frequency);
    arm_->command(tau);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_command_ = tau;
    }
    log(state, tau);
    if (command.motion_finished) return;  // the robot ends the motion on this last command

    // The next tick; ticks the loop was too late for are lost packets (Duration 2, 3, ... ms).
    ++tick;
    const uint64_t now = now_ms();
    if (now >= tick) tick = now + 1;
    sleep_until_tick(tick);
    state = receive(tick, true);
  }
}

RobotState Robot::Impl::read_once() {
  throw_if_disconnected();
  const uint64_t now = now_ms();
  return receive(now, false);
}

void Robot::Impl::set_collision_behavior(const std::array<double, 7>& lower_torque,
                                         const std::array<double, 7>& upper_torque,
                                         const std::array<double, 6>& lower_force,
                                         const std::array<double, 6>& upper_force) {
  throw_if_disconnected();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lower_torque_ = lower_torque;
    upper_torque_ = upper_torque;
    lower_force_ = lower_force;
    upper_force_ = upper_force;
  }
  arm_->set_collision_behavior(lower_torque, upper_torque, lower_force, upper_force);
}

void Robot::Impl::automatic_error_recovery() {
  throw_if_disconnected();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_errors_ = {};
    last_command_ = {};
  }
  in_reflex_.store(false);
  arm_->recover();
}

void Robot::Impl::stop() {
  throw_if_disconnected();
  stop_requested_.store(true);
}

}  // namespace franka
