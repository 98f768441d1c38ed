#pragma once
// A CAN-level AgileX Hunter 2.0 for the simulator and the tests (reference hunter-can.md §2-§5).
// It speaks the protocol through the same frame table and codec as the firmware, stepped once
// per 1 ms with the frames it received and returning the frames it sends. No threads, no heap.
//
// Behaviour (documented where the sheet says it, the Hunter SE manual where it does not):
//   - boots in standby with the parking brake locked; standby accepts only 0x421;
//   - moves only in CAN mode with the brake released (0x131 = 0x00), no e-stop, no fault;
//   - in CAN mode, 500 ms without 0x111 → standby plus the host-communication-lost fault bit
//     (of the configured layout); the bit clears on the next 0x111 in CAN mode, the mode does
//     not come back by itself (the supervisor must send 0x421 again);
//   - sends 0x221 and 0x251-0x253 every 20 ms, 0x211 and 0x261-0x263 every 100 ms;
//   - bicycle model at the rear-axle midpoint with speed, acceleration, steering-angle and
//     steering-rate limits on the inner front wheel;
//   - odometry error (OdometryError, off by default): the reported speed carries a scale error
//     (tyre radius, wear), the reported steering a bias (an imperfect steering zero), and the
//     body slips along its track (true travel = wheel travel x (1 - slip), slip a first-order
//     random process), so dead reckoning from 0x221 drifts as on a real base.
// Test hooks inject e-stop, fault bits, RC takeover, and silence the feedback.
#include <cstddef>
#include <cstdint>

#include "firmware/base/ackermann.hpp"
#include "firmware/base/hunter_codec.hpp"
#include "firmware/core/can_frame.hpp"
#include "firmware/core/fixed_vector.hpp"
#include "firmware/loc/loc_rng.hpp"
#include "firmware/nav/nav_types.hpp"

namespace harmoni::sim {

struct OdometryError {
  double speed_scale = 1.0;     // reported speed / wheel speed
  double steer_bias_rad = 0.0;  // reported inner angle - true inner angle
  double slip_sigma = 0.0;      // stationary standard deviation of the slip fraction
  double slip_time_constant_s = 0.5;
  std::uint64_t seed = 1;
};

struct HunterEmulatorConfig {
  base::AckermannLimits geometry;  // wheelbase, track, inner-angle limit (0.576 rad)
  double max_speed_mps = 1.5;
  double max_accel_mps2 = 1.5;
  double estop_decel_mps2 = 4.0;
  double max_steer_rate_radps = 1.2;  // inner front wheel
  std::uint32_t cmd_timeout_frames = 500;
  base::FaultLayout fault_layout = base::FaultLayout::kB;  // which bit means "host comm lost"
  std::uint8_t clear_code_all = 0xFF;                      // 0x441 codes that clear injected faults
  std::uint8_t clear_code_all_alt = 0x00;  // (sheet and English manual disagree, §3.3)
  double battery_V = 25.2;
  std::uint32_t fast_phase_frames = 0;  // frame offset of the 20 ms feedback
  std::uint32_t slow_phase_frames = 0;  // frame offset of the 100 ms feedback
  // Emulator-only assumptions for the motor frames (not documented for the Hunter 2.0).
  double wheel_radius_m = 0.165;
  double gear_ratio = 30.0;
  double pulses_per_motor_rev = 4096.0;
  OdometryError odometry;
};

using Pose2D = nav::Pose2;  // rear-axle midpoint, heading

class HunterEmulator {
 public:
  static constexpr std::size_t kMaxTxPerStep = 9;

  explicit HunterEmulator(const HunterEmulatorConfig& cfg = HunterEmulatorConfig{})
      : cfg_(cfg), slip_rng_(cfg.odometry.seed) {}

  // One 1 ms frame: consumes `rx`, advances the plant, appends the frames it sends to `tx`
  // (those that do not fit are counted in tx_dropped()).
  template <std::size_t K>
  void step(const core::CanFrame* rx, std::size_t n, core::FixedVector<core::CanFrame, K>& tx) {
    out_.clear();
    step_frame(rx, n);
    for (const core::CanFrame& f : out_)
      if (!tx.try_push_back(f)) ++tx_dropped_;
  }

  // --- test and simulator hooks ---
  void set_estop(bool on) { estop_ = on; }
  // Sets fault-word bits; `clearable` bits go away on a 0x441 clear-all, others stay until
  // clear_injected_faults().
  void inject_fault(std::uint16_t bits, bool clearable = true);
  void clear_injected_faults() { injected_ = persistent_ = 0; }
  void set_rc_mode(bool on);                // the RC transmitter takes (or gives back) the base
  void set_muted(bool on) { muted_ = on; }  // stops all feedback frames
  void set_pose(const Pose2D& p) { pose_ = p; }

  // --- state ---
  const Pose2D& pose() const { return pose_; }
  double speed_mps() const { return v_mps_; }  // the wheels' speed (the body slips: odometry)
  double steer_inner_rad() const { return steer_rad_; }
  double yaw_rate_radps() const;
  std::uint8_t control_mode() const { return mode_; }
  bool brake_locked() const { return brake_locked_; }
  std::uint16_t fault_word() const;
  std::uint8_t vehicle_state() const;
  bool motion_enabled() const;
  std::uint64_t frame() const { return frame_; }
  std::uint32_t commands_ignored() const { return ignored_; }  // 0x111/0x131 not accepted
  std::uint32_t fault_clears() const { return clears_; }
  std::uint32_t tx_dropped() const { return tx_dropped_; }
  const base::DecodeCounters& rx_counters() const { return decoder_.counters(); }
  const HunterEmulatorConfig& config() const { return cfg_; }

 private:
  void step_frame(const core::CanFrame* rx, std::size_t n);
  void handle(const base::HunterMessage& m);
  void integrate();
  void send_feedback();
  void emit(const core::CanFrame& f);

  HunterEmulatorConfig cfg_;
  base::HunterDecoder decoder_;
  core::FixedVector<core::CanFrame, kMaxTxPerStep> out_;
  std::uint64_t frame_ = 0;
  std::uint8_t mode_ = base::kModeStandby;
  bool brake_locked_ = true;
  bool estop_ = false;
  bool rc_ = false;
  bool muted_ = false;
  bool host_comm_lost_ = false;
  std::uint16_t injected_ = 0;
  std::uint16_t persistent_ = 0;
  std::uint32_t frames_since_cmd_ = 0;
  double cmd_v_mps_ = 0.0;
  double cmd_steer_rad_ = 0.0;
  double v_mps_ = 0.0;
  double steer_rad_ = 0.0;
  Pose2D pose_;
  loc::LocRng slip_rng_;
  double slip_ = 0.0;      // fraction of the wheel travel lost this frame
  double motor_rev_[3]{};  // accumulated motor revolutions (steering, rear right, rear left)
  std::uint8_t count_ = 0;
  std::uint32_t ignored_ = 0;
  std::uint32_t clears_ = 0;
  std::uint32_t tx_dropped_ = 0;
};

}  // namespace harmoni::sim
