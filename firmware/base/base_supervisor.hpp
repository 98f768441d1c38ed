#pragma once
// The Hunter 2.0 base supervisor (reference hunter-can.md §4). Stepped once per 1 ms frame with
// the CAN frames received in that frame and the requested body twist; it returns the frames to
// send. Pure: time is the number of step() calls, no heap, no exceptions, no I/O.
//
// Sequence: wait until both 0x211 and 0x221 have been heard → request CAN mode (0x421 = 0x01,
// repeated until 0x211 byte 1 confirms it) → release the parking brake (0x131 = 0x00, repeated
// until 0x211 byte 6 confirms it) → running. From the CAN-mode request on, 0x111 is streamed
// every cmd_period frames: zero until running, then the rate-limited request.
//
// While running, 0x211 is checked every time it arrives: standby → request CAN mode again (a
// real base may not leave the host-communication-lost standby by itself); RC mode → zero
// commands until the base is back in CAN mode; brake locked → release it again.
//
// Stops (zero speed at once, steering held, latched until clear_faults(), stop_cue raised for
// one frame): no 0x221 for feedback_timeout frames, no 0x211 for state_timeout frames, the
// base's e-stop or system-exception state, or a fault-word bit outside recoverable_fault_mask.
// Bits inside that mask (host communication lost) only hold the command at zero while they are
// set, since the base clears them itself once it hears 0x111 again.
//
// Sign convention: see ackermann.hpp (v_x > 0 forward, v_yaw > 0 counter-clockwise).
#include <cstddef>
#include <cstdint>

#include "firmware/base/ackermann.hpp"
#include "firmware/base/hunter_codec.hpp"
#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/params.hpp"

namespace harmoni::base {

struct BaseSupervisorConfig {
  std::uint32_t cmd_period_frames = 20;
  std::uint32_t feedback_timeout_frames = 100;
  std::uint32_t state_timeout_frames = 350;
  std::uint32_t request_retry_frames = 100;
  double max_accel_mps2 = 0.8;
  double max_decel_mps2 = 1.5;
  double max_steer_rate_radps = 0.8;
  std::uint8_t fault_clear_code = 0xFF;
  std::uint16_t recoverable_fault_mask = 0x1200;
  AckermannLimits kin;
};

// The configuration the parameter table describes (the base.* section of param_list.inc).
BaseSupervisorConfig base_config_from_params(const core::ParamStore& p);

enum class BaseState : std::uint8_t {
  kWaitFeedback = 0,  // nothing heard from the base yet (or since clear_faults)
  kRequestMode,       // sending 0x421 = CAN until 0x211 reports CAN mode
  kReleaseBrake,      // sending 0x131 = release until 0x211 reports the brake released
  kRunning,           // streaming the requested motion
  kRcOverride,        // the RC transmitter has the base: zero commands, no mode requests
  kStopped,           // a stop reason is latched: zero commands until clear_faults()
};
const char* base_state_name(BaseState s);

enum BaseStopReason : std::uint32_t {
  kStopFeedbackLost = 1u << 0,   // no 0x221 for feedback_timeout frames
  kStopStateLost = 1u << 1,      // no 0x211 for state_timeout frames
  kStopEstop = 1u << 2,          // 0x211 vehicle state = emergency stop
  kStopBaseException = 1u << 3,  // 0x211 vehicle state = system exception
  kStopBaseFault = 1u << 4,      // a latching bit in the fault word
};

struct BaseStatus {
  BaseState state = BaseState::kWaitFeedback;
  std::uint32_t stop_reasons = 0;  // BaseStopReason bits, latched until clear_faults()
  bool stop_cue = false;           // the haptic stop cue: true only in the frame a stop is raised
  bool fault_hold = false;         // recoverable fault bits are set: command held at zero
  bool rate_limited = false;       // the last 0x111 was limited by the accel or steer-rate limit
  bool clamped = false;            // the last request hit a speed or steering limit

  SystemState system;                    // latest 0x211
  FaultInfo fault;                       // its fault word, read under both layouts
  std::uint16_t latched_fault_word = 0;  // the word that raised kStopBaseFault
  MotionState motion;                    // latest 0x221
  BodyTwist measured;                    // the twist the last 0x221 implies; zero once it is lost
  HunterSetpoint target;                 // the request after the Ackermann conversion
  MotionCommand command;                 // the last 0x111 sent

  std::uint32_t frames_since_motion = 0;  // since the last 0x221 (saturates)
  std::uint32_t frames_since_state = 0;   // since the last 0x211
  std::uint32_t mode_requests = 0;        // 0x421 frames sent
  std::uint32_t brake_releases = 0;       // 0x131 frames sent
  std::uint32_t standby_recoveries = 0;   // times the base was found in standby while running
  std::uint32_t fault_clears = 0;         // 0x441 frames sent
  std::uint32_t commands_sent = 0;        // 0x111 frames sent
  std::uint32_t nonfinite_requests = 0;   // requests with NaN/inf (treated as zero)
  std::uint32_t tx_dropped = 0;           // frames that did not fit the caller's tx vector
};

class BaseSupervisor {
 public:
  static constexpr std::size_t kMaxTxPerStep = 4;

  explicit BaseSupervisor(const BaseSupervisorConfig& cfg = BaseSupervisorConfig{}) : cfg_(cfg) {}

  // Live parameters may change between steps; timing changes take effect at the next period.
  void set_config(const BaseSupervisorConfig& cfg) { cfg_ = cfg; }
  const BaseSupervisorConfig& config() const { return cfg_; }

  // One 1 ms frame: `rx` are the frames received since the last step, (v_x, v_yaw) the
  // requested twist. Frames to send are appended to `tx`; any that do not fit are counted in
  // status().tx_dropped.
  template <std::size_t N>
  void step(const CanFrame* rx, std::size_t n, double v_x_mps, double v_yaw_radps,
            core::FixedVector<CanFrame, N>& tx) {
    out_.clear();
    step_frame(rx, n, v_x_mps, v_yaw_radps);
    for (const CanFrame& f : out_)
      if (!tx.try_push_back(f)) ++status_.tx_dropped;
  }

  // Operator acknowledgement: sends 0x441 with the configured code in the next step, forgets
  // the latched stop reasons and restarts the sequence (mode and brake are checked again).
  void clear_faults() { clear_requested_ = true; }

  const BaseStatus& status() const { return status_; }
  const DecodeCounters& rx_counters() const { return decoder_.counters(); }
  std::uint64_t frame() const { return frame_; }

 private:
  void step_frame(const CanFrame* rx, std::size_t n, double v_x_mps, double v_yaw_radps);
  void on_system_state(const SystemState& s);
  void raise_stop(std::uint32_t reason);
  void advance_sequence();
  void send_requests();
  void send_command(double v_x_mps, double v_yaw_radps);
  void emit(const CanFrame& f);

  BaseSupervisorConfig cfg_;
  BaseStatus status_;
  HunterDecoder decoder_;
  core::FixedVector<CanFrame, kMaxTxPerStep> out_;
  std::uint64_t frame_ = 0;
  bool seen_state_ = false;
  bool seen_motion_ = false;
  bool clear_requested_ = false;
  std::uint32_t cmd_timer_ = 0;      // frames until the next 0x111
  std::uint32_t request_timer_ = 0;  // frames until the next 0x421 / 0x131 retry
};

}  // namespace harmoni::base
