#include "firmware/base/base_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "tests/base/base_rig.hpp"

namespace harmoni::base {
namespace {

using test::BaseRig;
using test::SentFrame;

double cmd_speed(const CanFrame& f) { return get_phys(f, kSigCmdSpeed); }
double cmd_steer(const CanFrame& f) { return get_phys(f, kSigCmdSteer); }

// Runs the rig until the supervisor is streaming; fails the test if it never gets there.
void boot(BaseRig& rig) {
  ASSERT_GE(rig.run_until([&] { return rig.running(); }, 1000), 0)
      << "still " << base_state_name(rig.sup.status().state);
}

TEST(BaseSupervisor, SendsNothingUntilTheBaseIsHeard) {
  BaseRig rig;
  rig.emu.set_muted(true);
  rig.run(1000, 0.5, 0.0);
  EXPECT_TRUE(rig.sent.empty());
  EXPECT_EQ(rig.sup.status().state, BaseState::kWaitFeedback);
  EXPECT_EQ(rig.sup.status().stop_reasons, 0u) << "silence before first contact is no fault";
}

TEST(BaseSupervisor, WaitsForBothSystemStateAndMotionState) {
  BaseRig rig;
  rig.lose_id = kIdSystemState;  // only 0x221 and the motor frames get through
  rig.run(500);
  EXPECT_TRUE(rig.sent.empty());
  EXPECT_EQ(rig.sup.status().state, BaseState::kWaitFeedback);
}

TEST(BaseSupervisor, BootRequestsCanModeThenReleasesTheBrakeThenStreams) {
  BaseRig rig;
  boot(rig);
  const auto mode = rig.sent_with_id(kIdControlMode);
  const auto brake = rig.sent_with_id(kIdBrakeCommand);
  ASSERT_FALSE(mode.empty());
  ASSERT_FALSE(brake.empty());
  EXPECT_EQ(mode[0].f.data[0], kModeCan);
  EXPECT_EQ(brake[0].f.data[0], kBrakeReleased);
  EXPECT_LT(mode[0].frame, brake[0].frame) << "brake released before CAN mode was confirmed";
  for (const SentFrame& s : rig.sent) {
    EXPECT_EQ(s.f.dlc, 8);
    if (s.f.id == kIdMotionCommand) {
      EXPECT_EQ(cmd_speed(s.f), 0.0);  // zero until running
    }
  }
  EXPECT_EQ(rig.emu.control_mode(), kModeCan);
  EXPECT_FALSE(rig.emu.brake_locked());
  EXPECT_EQ(rig.sup.status().system.control_mode, kModeCan);
  EXPECT_EQ(rig.sup.status().system.brake_state, kBrakeReleased);
  // The first 0x211 arrives at frame 0: mode confirmed by the next one, brake by the one after.
  EXPECT_LT(rig.n, 320u);
}

TEST(BaseSupervisor, StreamsTheMotionCommandEvery20ms) {
  BaseRig rig;
  boot(rig);
  const std::uint64_t from = rig.n;
  rig.run(1000, 0.3, 0.0);
  const auto cmds = rig.sent_with_id(kIdMotionCommand, from);
  ASSERT_EQ(cmds.size(), 50u);
  for (std::size_t k = 1; k < cmds.size(); ++k) EXPECT_EQ(cmds[k].frame - cmds[k - 1].frame, 20u);
  EXPECT_TRUE(rig.sent_with_id(kIdControlMode, from).empty()) << "no mode requests while fine";
}

TEST(BaseSupervisor, DrivesForwardAndTurnsLeft) {
  BaseRig rig;
  boot(rig);
  rig.run(6000, 0.5, 0.3);
  EXPECT_GT(rig.emu.pose().yaw_rad, 0.0);
  EXPECT_NEAR(rig.emu.speed_mps(), 0.5, 1e-3);
  EXPECT_NEAR(rig.emu.yaw_rate_radps(), 0.3, 0.01);
  const BaseStatus& s = rig.sup.status();
  EXPECT_NEAR(s.measured.v_x_mps, 0.5, 2e-3);
  EXPECT_NEAR(s.measured.v_yaw_radps, 0.3, 0.01);
}

TEST(BaseSupervisor, ReversingWithALeftYawRateTurnsCounterClockwise) {
  BaseRig rig;
  boot(rig);
  const double x0 = rig.emu.pose().x_m;
  rig.run(4000, -0.4, 0.3);
  EXPECT_LT(rig.emu.pose().x_m, x0);
  EXPECT_LT(rig.emu.steer_inner_rad(), 0.0);
  EXPECT_GT(rig.emu.pose().yaw_rad, 0.3);
}

TEST(BaseSupervisor, LimitsAccelerationDecelerationAndSteeringRate) {
  BaseSupervisorConfig cfg;
  BaseRig rig(cfg);
  boot(rig);
  std::uint64_t from = rig.n;
  rig.run(3000, 1.5, 2.0);
  auto cmds = rig.sent_with_id(kIdMotionCommand, from);
  ASSERT_GT(cmds.size(), 10u);
  const double dv_up = cfg.max_accel_mps2 * 0.020 + 0.0005;  // plus half a count of rounding
  const double dsteer = cfg.max_steer_rate_radps * 0.020 + 0.0005;
  bool limited = false;
  for (std::size_t k = 1; k < cmds.size(); ++k) {
    EXPECT_LE(cmd_speed(cmds[k].f) - cmd_speed(cmds[k - 1].f), dv_up);
    EXPECT_LE(std::fabs(cmd_steer(cmds[k].f) - cmd_steer(cmds[k - 1].f)), dsteer);
    limited |= cmd_speed(cmds[k].f) - cmd_speed(cmds[k - 1].f) > dv_up - 0.001;
  }
  EXPECT_TRUE(limited) << "the request should have been limited at least once";
  EXPECT_NEAR(cmd_speed(cmds.back().f), 1.5, 1e-9);

  // Reversing: braking at the deceleration limit, through zero, then accelerating.
  from = rig.n;
  rig.run(4000, -1.0, 0.0);
  cmds = rig.sent_with_id(kIdMotionCommand, from);
  const double dv_down = cfg.max_decel_mps2 * 0.020 + 0.0005;
  bool hit_zero = false;
  for (std::size_t k = 1; k < cmds.size(); ++k) {
    const double a = cmd_speed(cmds[k - 1].f), b = cmd_speed(cmds[k].f);
    if (a > 0.0 || b > 0.0) {
      EXPECT_LE(a - b, dv_down);
    } else {
      EXPECT_LE(a - b, dv_up);
    }
    hit_zero |= b == 0.0;
  }
  EXPECT_TRUE(hit_zero) << "reversal must stop at zero before speeding up backwards";
  EXPECT_NEAR(cmd_speed(cmds.back().f), -1.0, 1e-9);
}

TEST(BaseSupervisor, StopsAndCuesAfter100msOfFeedbackSilence) {
  BaseRig rig;
  boot(rig);
  rig.run(1000, 0.5, 0.0);
  rig.emu.set_muted(true);
  const std::uint32_t since = rig.sup.status().frames_since_motion;
  int cues = 0;
  int frames_to_stop = -1;
  for (int i = 0; i < 300; ++i) {
    rig.step(0.5, 0.0);
    if (rig.sup.status().stop_cue) ++cues;
    if (frames_to_stop < 0 && rig.sup.status().state == BaseState::kStopped) frames_to_stop = i + 1;
  }
  EXPECT_EQ(cues, 1) << "the haptic stop cue is raised once";
  EXPECT_EQ(frames_to_stop + static_cast<int>(since), 100)
      << "stops exactly 100 frames after the last 0x221";
  EXPECT_TRUE(rig.sup.status().stop_reasons & kStopFeedbackLost);
  // The measured twist does not hold the last 0x221's 0.5 m/s: odometry stops integrating.
  EXPECT_EQ(rig.sup.status().measured.v_x_mps, 0.0);
  EXPECT_EQ(rig.sup.status().measured.v_yaw_radps, 0.0);
  // Zero speed from the first command after the stop on.
  const auto cmds = rig.sent_with_id(kIdMotionCommand, rig.n - 190);
  ASSERT_FALSE(cmds.empty());
  for (const SentFrame& s : cmds) EXPECT_EQ(cmd_speed(s.f), 0.0);
}

TEST(BaseSupervisor, StaysStoppedWhenFeedbackReturnsUntilCleared) {
  BaseRig rig;
  boot(rig);
  rig.run(500, 0.5, 0.0);
  rig.lose_feedback = true;
  rig.run(150, 0.5, 0.0);
  ASSERT_EQ(rig.sup.status().state, BaseState::kStopped);
  rig.lose_feedback = false;
  rig.run(500, 0.5, 0.0);
  EXPECT_EQ(rig.sup.status().state, BaseState::kStopped);
  EXPECT_LT(std::fabs(rig.emu.speed_mps()), 1e-9);
  rig.sup.clear_faults();
  ASSERT_GE(rig.run_until([&] { return rig.running(); }, 500, 0.5, 0.0), 0);
  EXPECT_EQ(rig.sup.status().stop_reasons, 0u);
  rig.run(1500, 0.5, 0.0);
  EXPECT_NEAR(rig.emu.speed_mps(), 0.5, 1e-3);
}

TEST(BaseSupervisor, StopsWhenTheSystemStateGoesSilent) {
  BaseRig rig;
  boot(rig);
  rig.run(100, 0.3, 0.0);
  rig.lose_id = kIdSystemState;
  const int frames =
      rig.run_until([&] { return rig.sup.status().state == BaseState::kStopped; }, 1000, 0.3, 0.0);
  ASSERT_GE(frames, 0);
  EXPECT_EQ(rig.sup.status().stop_reasons, kStopStateLost);
  EXPECT_EQ(rig.sup.status().frames_since_state, 350u);
}

TEST(BaseSupervisor, RequestsCanModeAgainAfterTheBaseFallsToStandby) {
  BaseRig rig;
  boot(rig);
  rig.run(1000, 0.4, 0.0);
  ASSERT_GT(rig.emu.speed_mps(), 0.35);
  rig.lose_commands = true;  // e.g. a blocked transmit queue
  rig.run(600, 0.4, 0.0);
  ASSERT_EQ(rig.emu.control_mode(), kModeStandby);
  const std::uint64_t from = rig.n;
  rig.lose_commands = false;
  const int back = rig.run_until(
      [&] { return rig.running() && !rig.sup.status().fault_hold && rig.emu.motion_enabled(); },
      1000, 0.4, 0.0);
  ASSERT_GE(back, 0) << base_state_name(rig.sup.status().state);
  EXPECT_FALSE(rig.sent_with_id(kIdControlMode, from).empty());
  EXPECT_EQ(rig.sup.status().standby_recoveries, 1u);
  EXPECT_EQ(rig.sup.status().stop_reasons, 0u) << "host-comm loss is recoverable, not latched";
  EXPECT_EQ(rig.emu.fault_word(), 0);
  rig.run(1500, 0.4, 0.0);
  EXPECT_NEAR(rig.emu.speed_mps(), 0.4, 1e-3);
}

TEST(BaseSupervisor, HoldsZeroWhileARecoverableFaultBitIsSet) {
  BaseRig rig;
  boot(rig);
  rig.run(1000, 0.4, 0.0);
  rig.emu.inject_fault(0x1000);
  rig.run(300, 0.4, 0.0);
  EXPECT_TRUE(rig.sup.status().fault_hold);
  EXPECT_EQ(rig.sup.status().state, BaseState::kRunning);
  EXPECT_EQ(rig.sup.status().command.v_mps, 0.0);
  rig.emu.clear_injected_faults();
  rig.run(1500, 0.4, 0.0);
  EXPECT_FALSE(rig.sup.status().fault_hold);
  EXPECT_NEAR(rig.emu.speed_mps(), 0.4, 1e-3);
}

TEST(BaseSupervisor, EstopStopsAndLatchesUntilCleared) {
  BaseRig rig;
  boot(rig);
  rig.run(1000, 0.5, 0.0);
  rig.emu.set_estop(true);
  int cues = 0;
  for (int i = 0; i < 200; ++i) {
    rig.step(0.5, 0.0);
    cues += rig.sup.status().stop_cue ? 1 : 0;
  }
  EXPECT_EQ(cues, 1);
  EXPECT_EQ(rig.sup.status().state, BaseState::kStopped);
  EXPECT_TRUE(rig.sup.status().stop_reasons & kStopEstop);
  EXPECT_EQ(rig.sup.status().command.v_mps, 0.0);
  rig.emu.set_estop(false);
  rig.run(500, 0.5, 0.0);
  EXPECT_EQ(rig.sup.status().state, BaseState::kStopped) << "e-stop release alone must not drive";
  rig.sup.clear_faults();
  ASSERT_GE(rig.run_until([&] { return rig.running(); }, 500, 0.5, 0.0), 0);
  const auto clears = rig.sent_with_id(kIdFaultClear);
  ASSERT_EQ(clears.size(), 1u);
  EXPECT_EQ(clears[0].f.data[0], 0xFF);
}

TEST(BaseSupervisor, ClearWhileTheEstopIsStillPressedStopsAgain) {
  BaseRig rig;
  boot(rig);
  rig.emu.set_estop(true);
  rig.run(200);
  rig.sup.clear_faults();
  rig.run(300, 0.5, 0.0);
  EXPECT_EQ(rig.sup.status().state, BaseState::kStopped);
  EXPECT_TRUE(rig.sup.status().stop_reasons & kStopEstop);
  EXPECT_EQ(rig.emu.speed_mps(), 0.0);
}

TEST(BaseSupervisor, KeepsTheRawFaultWordAndReadsBothLayouts) {
  BaseRig rig;
  boot(rig);
  rig.run(500, 0.3, 0.0);
  rig.emu.inject_fault(0x0008 | 0x0080);  // steering driver comm (both) + 0x0080 (disputed)
  rig.run(200, 0.3, 0.0);
  const BaseStatus& s = rig.sup.status();
  EXPECT_EQ(s.state, BaseState::kStopped);
  EXPECT_TRUE(s.stop_reasons & kStopBaseFault);
  EXPECT_EQ(s.latched_fault_word, 0x0088);
  EXPECT_EQ(s.fault.raw, 0x0088);
  EXPECT_EQ(s.fault.certain, kFaultSteerDriverComm);
  EXPECT_TRUE(s.fault.layout_a & kFaultSteerEncoder);
  EXPECT_TRUE(s.fault.layout_b & kFaultMotorOverCurrent);

  rig.sup.clear_faults();  // the emulator clears injected faults on 0xFF
  ASSERT_GE(rig.run_until([&] { return rig.running(); }, 500, 0.3, 0.0), 0);
  EXPECT_EQ(rig.sup.status().latched_fault_word, 0);
  EXPECT_EQ(rig.emu.fault_word(), 0);
}

TEST(BaseSupervisor, APersistentFaultStopsAgainAfterAClear) {
  BaseRig rig;
  boot(rig);
  rig.emu.inject_fault(0x0010, /*clearable=*/false);
  rig.run(200);
  ASSERT_EQ(rig.sup.status().state, BaseState::kStopped);
  rig.sup.clear_faults();
  int cues = 0;
  for (int i = 0; i < 400; ++i) {
    rig.step(0.3, 0.0);
    cues += rig.sup.status().stop_cue ? 1 : 0;
  }
  EXPECT_EQ(rig.sup.status().state, BaseState::kStopped);
  EXPECT_EQ(rig.sup.status().latched_fault_word, 0x0010);
  EXPECT_EQ(cues, 1);
}

TEST(BaseSupervisor, FaultClearSendsTheConfiguredCode) {
  BaseSupervisorConfig cfg;
  cfg.fault_clear_code = 0x00;  // the English manual's table
  BaseRig rig(cfg);
  boot(rig);
  rig.sup.clear_faults();
  rig.step();
  const auto clears = rig.sent_with_id(kIdFaultClear);
  ASSERT_EQ(clears.size(), 1u);
  EXPECT_EQ(clears[0].f.data[0], 0x00);
  EXPECT_EQ(rig.sup.status().fault_clears, 1u);
}

TEST(BaseSupervisor, RcTakeoverZeroesCommandsUntilTheBaseIsBackInCanMode) {
  BaseRig rig;
  boot(rig);
  rig.run(500, 0.3, 0.0);
  rig.emu.set_rc_mode(true);
  rig.run(200, 0.3, 0.0);
  EXPECT_EQ(rig.sup.status().state, BaseState::kRcOverride);
  std::uint64_t from = rig.n;
  rig.run(1000, 0.3, 0.0);
  EXPECT_TRUE(rig.sent_with_id(kIdControlMode, from).empty()) << "RC has priority";
  for (const SentFrame& s : rig.sent_with_id(kIdMotionCommand, from))
    EXPECT_EQ(cmd_speed(s.f), 0.0);
  rig.emu.set_rc_mode(false);  // back to standby: the supervisor takes over again
  ASSERT_GE(rig.run_until([&] { return rig.running(); }, 1000, 0.3, 0.0), 0);
  EXPECT_EQ(rig.sup.status().stop_reasons, 0u);
}

TEST(BaseSupervisor, ReleasesTheBrakeAgainIfItLocksWhileRunning) {
  BaseRig rig;
  boot(rig);
  rig.run(200);
  const std::uint64_t from = rig.n;
  rig.to_base.push_back(encode_brake(kBrakeLocked));  // someone else locked it
  rig.step();
  ASSERT_TRUE(rig.emu.brake_locked());
  ASSERT_GE(rig.run_until([&] { return !rig.emu.brake_locked() && rig.running(); }, 500), 0);
  EXPECT_FALSE(rig.sent_with_id(kIdBrakeCommand, from).empty());
}

TEST(BaseSupervisor, RepeatsTheModeRequestUntilConfirmed) {
  BaseRig rig;
  rig.lose_commands = true;  // the base hears nothing, so it stays in standby
  rig.run(350);
  const auto mode = rig.sent_with_id(kIdControlMode);
  ASSERT_EQ(mode.size(), 4u);  // at first contact, then every 100 frames
  for (std::size_t k = 1; k < mode.size(); ++k) EXPECT_EQ(mode[k].frame - mode[k - 1].frame, 100u);
  EXPECT_EQ(rig.sup.status().state, BaseState::kRequestMode);
  EXPECT_EQ(rig.sup.status().mode_requests, 4u);
}

TEST(BaseSupervisor, NonFiniteRequestsAreTreatedAsZero) {
  BaseRig rig;
  boot(rig);
  rig.run(1000, std::numeric_limits<double>::quiet_NaN(), 0.2);
  EXPECT_GT(rig.sup.status().nonfinite_requests, 900u);
  EXPECT_EQ(rig.emu.speed_mps(), 0.0);
  EXPECT_EQ(rig.sup.status().state, BaseState::kRunning);
}

TEST(BaseSupervisor, CountsFramesThatDoNotFitTheCallersBuffer) {
  BaseSupervisor sup;
  const CanFrame rx[2] = {encode_system_state(SystemState{}), encode_motion_state({})};
  core::FixedVector<CanFrame, 1> tx;
  sup.step(rx, 2, 0.0, 0.0, tx);  // first contact: 0x421 and a zero 0x111
  EXPECT_EQ(tx.size(), 1u);
  EXPECT_EQ(tx[0].id, kIdControlMode);
  EXPECT_EQ(sup.status().tx_dropped, 1u);
}

TEST(BaseSupervisor, CountsBadFramesFromTheBus) {
  BaseSupervisor sup;
  CanFrame bad_dlc = encode_system_state(SystemState{});
  bad_dlc.dlc = 4;
  CanFrame unknown;
  unknown.id = 0x151;
  unknown.dlc = 8;
  const CanFrame rx[2] = {bad_dlc, unknown};
  core::FixedVector<CanFrame, 4> tx;
  sup.step(rx, 2, 0.0, 0.0, tx);
  EXPECT_EQ(sup.rx_counters().wrong_dlc, 1u);
  EXPECT_EQ(sup.rx_counters().unknown_id, 1u);
  EXPECT_EQ(sup.status().state, BaseState::kWaitFeedback) << "a rejected 0x211 is not contact";
}

TEST(BaseSupervisorParams, DefaultsMatchTheParameterTable) {
  const core::ParamStore p;
  const BaseSupervisorConfig c = base_config_from_params(p);
  const BaseSupervisorConfig d;
  EXPECT_EQ(c.cmd_period_frames, d.cmd_period_frames);
  EXPECT_EQ(c.feedback_timeout_frames, d.feedback_timeout_frames);
  EXPECT_EQ(c.state_timeout_frames, d.state_timeout_frames);
  EXPECT_EQ(c.request_retry_frames, d.request_retry_frames);
  EXPECT_EQ(c.max_accel_mps2, d.max_accel_mps2);
  EXPECT_EQ(c.max_decel_mps2, d.max_decel_mps2);
  EXPECT_EQ(c.max_steer_rate_radps, d.max_steer_rate_radps);
  EXPECT_EQ(c.fault_clear_code, d.fault_clear_code);
  EXPECT_EQ(c.recoverable_fault_mask, d.recoverable_fault_mask);
  EXPECT_EQ(c.kin.wheelbase_m, d.kin.wheelbase_m);
  EXPECT_EQ(c.kin.track_m, d.kin.track_m);
  EXPECT_EQ(c.kin.max_central_rad, d.kin.max_central_rad);
  EXPECT_EQ(c.kin.max_inner_rad, d.kin.max_inner_rad);
  EXPECT_EQ(c.kin.max_speed_mps, d.kin.max_speed_mps);
  EXPECT_EQ(c.kin.speed_floor_mps, d.kin.speed_floor_mps);
  EXPECT_EQ(c.kin.yaw_deadband_radps, d.kin.yaw_deadband_radps);
}

TEST(BaseSupervisorParams, BaseSectionUsesIdsFrom100AndTheBasePrefix) {
  int n = 0;
  for (const core::ParamDef& d : core::kParamTable) {
    const bool base = std::strncmp(d.name, "base.", 5) == 0;
    EXPECT_EQ(base, d.id >= 100 && d.id < 200) << d.name;
    if (!base) continue;
    ++n;
    EXPECT_GE(d.def, d.min) << d.name;
    EXPECT_LE(d.def, d.max) << d.name;
    EXPECT_GT(std::strlen(d.description), 20u) << d.name;
  }
  EXPECT_EQ(n, 16);
  ASSERT_NE(core::find_param("base.fault_clear_code"), nullptr);
  EXPECT_EQ(core::find_param("base.fault_clear_code")->def, 255.0);
}

}  // namespace
}  // namespace harmoni::base
