#include "hal/sim/hunter_emulator.hpp"

#include <cmath>

namespace harmoni::sim {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kPi = 3.14159265358979323846;

double toward(double x, double goal, double max_step) {
  const double d = goal - x;
  if (d > max_step) return x + max_step;
  if (d < -max_step) return x - max_step;
  return goal;
}

double clampd(double x, double lim) { return x > lim ? lim : (x < -lim ? -lim : x); }

}  // namespace

void HunterEmulator::inject_fault(std::uint16_t bits, bool clearable) {
  if (clearable) {
    injected_ |= bits;
  } else {
    persistent_ |= bits;
  }
}

void HunterEmulator::set_rc_mode(bool on) {
  rc_ = on;
  mode_ = on ? base::kModeRc : base::kModeStandby;
}

std::uint16_t HunterEmulator::fault_word() const {
  std::uint16_t w = injected_ | persistent_;
  if (host_comm_lost_) w |= base::fault_bit(base::kFaultHostCommLost, cfg_.fault_layout);
  return w;
}

std::uint8_t HunterEmulator::vehicle_state() const {
  return estop_ ? base::kVehicleEstop : base::kVehicleNormal;
}

bool HunterEmulator::motion_enabled() const {
  return mode_ == base::kModeCan && !brake_locked_ && !estop_ && fault_word() == 0;
}

double HunterEmulator::yaw_rate_radps() const {
  return base::hunter_to_twist(v_mps_, steer_rad_, cfg_.geometry).v_yaw_radps;
}

void HunterEmulator::emit(const core::CanFrame& f) {
  if (!out_.try_push_back(f)) ++tx_dropped_;
}

void HunterEmulator::handle(const base::HunterMessage& m) {
  using base::FrameKind;
  const bool can_mode = mode_ == base::kModeCan;
  switch (m.kind) {
    case FrameKind::kControlModeCommand:
      // The RC transmitter has priority; otherwise 0x421 works in any mode.
      if (rc_) break;
      if (m.byte0 == base::kModeCan || m.byte0 == base::kModeStandby) {
        if (m.byte0 == base::kModeCan && !can_mode) frames_since_cmd_ = 0;
        mode_ = m.byte0;
      }
      break;
    case FrameKind::kMotionCommand:
      if (!can_mode) {
        ++ignored_;
        break;
      }
      frames_since_cmd_ = 0;
      host_comm_lost_ = false;
      cmd_v_mps_ = clampd(m.motion_command.v_mps, cfg_.max_speed_mps);
      cmd_steer_rad_ = clampd(m.motion_command.steer_inner_rad, cfg_.geometry.max_inner_rad);
      break;
    case FrameKind::kBrakeCommand:
      if (!can_mode) {
        ++ignored_;
        break;
      }
      if (m.byte0 == base::kBrakeReleased) brake_locked_ = false;
      if (m.byte0 == base::kBrakeLocked) brake_locked_ = true;
      break;
    case FrameKind::kFaultClearCommand:
      if (!can_mode) break;
      ++clears_;
      if (m.byte0 == cfg_.clear_code_all || m.byte0 == cfg_.clear_code_all_alt) injected_ = 0;
      break;
    case FrameKind::kSteerZeroCommand:
      if (!can_mode) break;
      emit(base::encode_steer_zero_reply(
          m.byte0 == base::kSteerZeroRequest ? base::kSteerZeroSuccess : 0xFF));
      break;
    default:  // feedback frames of another base, accepted-only ids: nothing to do
      break;
  }
}

void HunterEmulator::integrate() {
  double v_goal = 0.0;
  double steer_goal = steer_rad_;  // without a command the wheels stay where they are
  if (motion_enabled()) {
    v_goal = cmd_v_mps_;
    steer_goal = cmd_steer_rad_;
  }
  const double decel = estop_ ? cfg_.estop_decel_mps2 : cfg_.max_accel_mps2;
  v_mps_ = clampd(toward(v_mps_, v_goal, decel * kDt_s), cfg_.max_speed_mps);
  steer_rad_ = clampd(toward(steer_rad_, steer_goal, cfg_.max_steer_rate_radps * kDt_s),
                      cfg_.geometry.max_inner_rad);

  // Slip: a first-order (Ornstein-Uhlenbeck) process, discretised exactly enough at 1 ms:
  // s += -s dt / tau + sigma sqrt(2 dt / tau) N(0, 1).
  const OdometryError& oe = cfg_.odometry;
  if (oe.slip_sigma > 0.0) {
    const double a = kDt_s / oe.slip_time_constant_s;
    slip_ += -slip_ * a + slip_rng_.gaussian(oe.slip_sigma * std::sqrt(2.0 * a));
  }
  // Bicycle model about the rear-axle midpoint, midpoint rule for the heading; the body moves
  // by the wheel travel less the slip.
  const double keep = 1.0 - slip_;
  const double w = yaw_rate_radps() * keep;
  const double yaw_mid = pose_.yaw_rad + 0.5 * w * kDt_s;
  pose_.x_m += v_mps_ * keep * std::cos(yaw_mid) * kDt_s;
  pose_.y_m += v_mps_ * keep * std::sin(yaw_mid) * kDt_s;
  pose_.yaw_rad = std::remainder(pose_.yaw_rad + w * kDt_s, 2.0 * kPi);

  // Rear wheels: v ∓ ω·W/2 (right is the outer wheel in a left turn); motor = wheel × gear.
  const double half_w = 0.5 * cfg_.geometry.track_m;
  const double rev_per_m = cfg_.gear_ratio / (2.0 * kPi * cfg_.wheel_radius_m);
  const double w_wheels = yaw_rate_radps();  // the wheels turn without the slip
  motor_rev_[1] += (v_mps_ + w_wheels * half_w) * rev_per_m * kDt_s;
  motor_rev_[2] += (v_mps_ - w_wheels * half_w) * rev_per_m * kDt_s;
}

void HunterEmulator::send_feedback() {
  if (muted_) return;
  const std::uint64_t f = frame_;
  if (f % 20 == cfg_.fast_phase_frames % 20) {
    base::MotionState ms;
    ms.v_mps = v_mps_ * cfg_.odometry.speed_scale;
    ms.steer_inner_rad = steer_rad_ + cfg_.odometry.steer_bias_rad;
    emit(base::encode_motion_state(ms));
    const double w = yaw_rate_radps();
    const double half_w = 0.5 * cfg_.geometry.track_m;
    const double rpm_per_mps = 60.0 * cfg_.gear_ratio / (2.0 * kPi * cfg_.wheel_radius_m);
    const double wheel_v[3] = {0.0, v_mps_ + w * half_w, v_mps_ - w * half_w};
    for (std::uint8_t i = 0; i < 3; ++i) {
      base::MotorHighSpeed m;
      m.motor = i;
      m.rpm = static_cast<std::int16_t>(std::lround(wheel_v[i] * rpm_per_mps));
      m.current_A = std::fabs(v_mps_) > 0.0 ? 1.5 : 0.0;
      const double pulses = std::fmod(motor_rev_[i] * cfg_.pulses_per_motor_rev, 4294967296.0);
      m.position_pulses = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(static_cast<std::int64_t>(pulses) & 0xFFFFFFFF));
      emit(base::encode_motor_high(m));
    }
  }
  if (f % 100 == cfg_.slow_phase_frames % 100) {
    base::SystemState s;
    s.vehicle_state = vehicle_state();
    s.control_mode = mode_;
    s.battery_V = cfg_.battery_V;
    s.fault_word = fault_word();
    s.brake_state = brake_locked_ ? base::kBrakeLocked : base::kBrakeReleased;
    s.count = count_++;
    emit(base::encode_system_state(s));
    for (std::uint8_t i = 0; i < 3; ++i) {
      base::MotorLowSpeed m;
      m.motor = i;
      m.driver_V = cfg_.battery_V;
      m.driver_temp_C = 30;
      m.motor_temp_C = 35;
      m.status = 0;  // bit 6 clear = driver enabled
      emit(base::encode_motor_low(m));
    }
  }
}

void HunterEmulator::step_frame(const core::CanFrame* rx, std::size_t n) {
  base::HunterMessage m;
  for (std::size_t i = 0; i < n; ++i)
    if (decoder_.decode(rx[i], m) == base::DecodeStatus::kOk) handle(m);

  if (mode_ == base::kModeCan) {
    if (++frames_since_cmd_ >= cfg_.cmd_timeout_frames) {
      mode_ = base::kModeStandby;
      host_comm_lost_ = true;
      cmd_v_mps_ = 0.0;
    }
  }
  if (!motion_enabled()) cmd_v_mps_ = 0.0;
  integrate();
  send_feedback();
  ++frame_;
}

}  // namespace harmoni::sim
