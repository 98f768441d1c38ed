#include "firmware/base/base_supervisor.hpp"

#include <cmath>

#include "firmware/core/executive.hpp"

namespace harmoni::base {
namespace {

using core::ParamId;

std::uint32_t frames(const core::ParamStore& p, ParamId id) {
  return static_cast<std::uint32_t>(p.get_int(id));
}

double limit_step(double delta, double max_step) {
  if (delta > max_step) return max_step;
  if (delta < -max_step) return -max_step;
  return delta;
}

}  // namespace

BaseSupervisorConfig base_config_from_params(const core::ParamStore& p) {
  BaseSupervisorConfig c;
  c.cmd_period_frames = frames(p, ParamId::kBaseCmdPeriod);
  c.feedback_timeout_frames = frames(p, ParamId::kBaseFeedbackTimeout);
  c.state_timeout_frames = frames(p, ParamId::kBaseStateTimeout);
  c.request_retry_frames = frames(p, ParamId::kBaseRequestRetry);
  c.max_accel_mps2 = p.get(ParamId::kBaseMaxAccel);
  c.max_decel_mps2 = p.get(ParamId::kBaseMaxDecel);
  c.max_steer_rate_radps = p.get(ParamId::kBaseMaxSteerRate);
  c.fault_clear_code = static_cast<std::uint8_t>(p.get_int(ParamId::kBaseFaultClearCode));
  c.recoverable_fault_mask = static_cast<std::uint16_t>(p.get_int(ParamId::kBaseRecoverableFaults));
  c.kin.wheelbase_m = p.get(ParamId::kBaseWheelbase);
  c.kin.track_m = p.get(ParamId::kBaseTrack);
  c.kin.max_central_rad = p.get(ParamId::kBaseMaxCentralSteer);
  c.kin.max_inner_rad = p.get(ParamId::kBaseMaxInnerSteer);
  c.kin.max_speed_mps = p.get(ParamId::kBaseMaxSpeed);
  c.kin.speed_floor_mps = p.get(ParamId::kBaseSteerSpeedFloor);
  c.kin.yaw_deadband_radps = p.get(ParamId::kBaseYawDeadband);
  return c;
}

const char* base_state_name(BaseState s) {
  switch (s) {
    case BaseState::kWaitFeedback:
      return "wait-feedback";
    case BaseState::kRequestMode:
      return "request-can-mode";
    case BaseState::kReleaseBrake:
      return "release-brake";
    case BaseState::kRunning:
      return "running";
    case BaseState::kRcOverride:
      return "rc-override";
    case BaseState::kStopped:
      return "stopped";
  }
  return "?";
}

void BaseSupervisor::emit(const CanFrame& f) {
  if (!out_.try_push_back(f)) ++status_.tx_dropped;
}

void BaseSupervisor::raise_stop(std::uint32_t reason) {
  if ((status_.stop_reasons & reason) == reason && status_.state == BaseState::kStopped) return;
  if (status_.state != BaseState::kStopped) status_.stop_cue = true;
  status_.stop_reasons |= reason;
  status_.state = BaseState::kStopped;
}

void BaseSupervisor::on_system_state(const SystemState& s) {
  status_.system = s;
  status_.fault = decode_fault_word(s.fault_word);
  if (s.vehicle_state == kVehicleEstop) raise_stop(kStopEstop);
  if (s.vehicle_state == kVehicleException) raise_stop(kStopBaseException);
  const std::uint16_t latching =
      s.fault_word & static_cast<std::uint16_t>(~cfg_.recoverable_fault_mask);
  if (latching != 0) {
    if (status_.latched_fault_word == 0) status_.latched_fault_word = s.fault_word;
    raise_stop(kStopBaseFault);
  }
  status_.fault_hold = (s.fault_word & cfg_.recoverable_fault_mask) != 0;
}

void BaseSupervisor::step_frame(const CanFrame* rx, std::size_t n, double v_x_mps,
                                double v_yaw_radps) {
  status_.stop_cue = false;
  if (status_.frames_since_motion < UINT32_MAX) ++status_.frames_since_motion;
  if (status_.frames_since_state < UINT32_MAX) ++status_.frames_since_state;

  if (clear_requested_) {
    clear_requested_ = false;
    emit(encode_fault_clear(cfg_.fault_clear_code));
    ++status_.fault_clears;
    status_.stop_reasons = 0;
    status_.latched_fault_word = 0;
    status_.state = BaseState::kWaitFeedback;
    seen_state_ = false;  // decide on a 0x211 sent after the clear, not on the stale one
  }

  HunterMessage m;
  for (std::size_t i = 0; i < n; ++i) {
    if (decoder_.decode(rx[i], m) != DecodeStatus::kOk) continue;
    if (m.kind == FrameKind::kSystemState) {
      seen_state_ = true;
      status_.frames_since_state = 0;
      on_system_state(m.system);
    } else if (m.kind == FrameKind::kMotionState) {
      seen_motion_ = true;
      status_.frames_since_motion = 0;
      status_.motion = m.motion;
      status_.measured = hunter_to_twist(m.motion.v_mps, m.motion.steer_inner_rad, cfg_.kin);
    }
  }

  // Silence: armed once the base has been heard at all.
  if (seen_motion_ && status_.frames_since_motion >= cfg_.feedback_timeout_frames) {
    raise_stop(kStopFeedbackLost);
    // The last 0x221 no longer says how the base moves: odometry must not go on integrating it
    // (the pose would run on at the last speed, into the walls of the map).
    status_.measured = BodyTwist{};
  }
  if (seen_state_ && status_.frames_since_state >= cfg_.state_timeout_frames)
    raise_stop(kStopStateLost);

  advance_sequence();
  send_requests();
  send_command(v_x_mps, v_yaw_radps);
  ++frame_;
}

void BaseSupervisor::advance_sequence() {
  const std::uint8_t mode = status_.system.control_mode;
  const bool fresh = seen_state_ && seen_motion_ &&
                     status_.frames_since_state < cfg_.state_timeout_frames &&
                     status_.frames_since_motion < cfg_.feedback_timeout_frames;
  BaseState s = status_.state;
  // A few transitions may chain in one frame (e.g. feedback → mode already CAN → brake).
  for (int pass = 0; pass < 4; ++pass) {
    const BaseState before = s;
    switch (s) {
      case BaseState::kWaitFeedback:
        if (fresh) s = BaseState::kRequestMode;
        break;
      case BaseState::kRequestMode:
        if (mode == kModeCan)
          s = BaseState::kReleaseBrake;
        else if (mode == kModeRc)
          s = BaseState::kRcOverride;
        break;
      case BaseState::kReleaseBrake:
        if (mode != kModeCan)
          s = mode == kModeRc ? BaseState::kRcOverride : BaseState::kRequestMode;
        else if (status_.system.brake_state == kBrakeReleased)
          s = BaseState::kRunning;
        break;
      case BaseState::kRunning:
        if (mode == kModeStandby) {
          ++status_.standby_recoveries;
          s = BaseState::kRequestMode;
        } else if (mode == kModeRc) {
          s = BaseState::kRcOverride;
        } else if (status_.system.brake_state != kBrakeReleased) {
          s = BaseState::kReleaseBrake;
        }
        break;
      case BaseState::kRcOverride:
        if (mode == kModeCan)
          s = BaseState::kReleaseBrake;
        else if (mode == kModeStandby)
          s = BaseState::kRequestMode;
        break;
      case BaseState::kStopped:
        break;
    }
    if (s == before) break;
  }
  if (s != status_.state) {
    status_.state = s;
    request_timer_ = 0;  // a new request goes out at once
  }
}

void BaseSupervisor::send_requests() {
  if (request_timer_ > 0) --request_timer_;
  if (request_timer_ != 0) return;
  if (status_.state == BaseState::kRequestMode) {
    emit(encode_control_mode(kModeCan));
    ++status_.mode_requests;
    request_timer_ = cfg_.request_retry_frames;
  } else if (status_.state == BaseState::kReleaseBrake) {
    emit(encode_brake(kBrakeReleased));
    ++status_.brake_releases;
    request_timer_ = cfg_.request_retry_frames;
  }
}

void BaseSupervisor::send_command(double v_x_mps, double v_yaw_radps) {
  if (!std::isfinite(v_x_mps) || !std::isfinite(v_yaw_radps)) {
    ++status_.nonfinite_requests;
    v_x_mps = 0.0;
    v_yaw_radps = 0.0;
  }
  const BaseState s = status_.state;
  const bool running = s == BaseState::kRunning && !status_.fault_hold;
  status_.target = twist_to_hunter(v_x_mps, v_yaw_radps, cfg_.kin);
  status_.clamped = status_.target.clamped;
  // Anything but running is a zero command: speed drops to 0 at once, steering is held.
  if (!running) status_.command.v_mps = 0.0;

  if (cmd_timer_ > 0) --cmd_timer_;
  if (s == BaseState::kWaitFeedback || cmd_timer_ != 0) return;
  cmd_timer_ = cfg_.cmd_period_frames;

  MotionCommand& c = status_.command;
  status_.rate_limited = false;
  if (running) {
    const double dt = static_cast<double>(cfg_.cmd_period_frames) * core::kFramePeriod_s;
    const double goal = status_.target.v_mps;
    // Speeding up (|goal| > |v|, same direction) uses the acceleration limit; everything else
    // is braking and uses the deceleration limit, stopping at zero before reversing.
    double next;
    if (c.v_mps * goal < 0.0) {
      next = c.v_mps + limit_step(-c.v_mps, cfg_.max_decel_mps2 * dt);
    } else {
      const bool up = std::fabs(goal) > std::fabs(c.v_mps);
      next = c.v_mps +
             limit_step(goal - c.v_mps, (up ? cfg_.max_accel_mps2 : cfg_.max_decel_mps2) * dt);
    }
    const double steer_goal = status_.target.steer_inner_rad;
    const double steer_next = c.steer_inner_rad + limit_step(steer_goal - c.steer_inner_rad,
                                                             cfg_.max_steer_rate_radps * dt);
    status_.rate_limited = next != goal || steer_next != steer_goal;
    c.v_mps = next;
    c.steer_inner_rad = steer_next;
  }
  emit(encode_motion_command(c));
  ++status_.commands_sent;
}

}  // namespace harmoni::base
