#include "hal/sim/hunter_emulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

namespace harmoni::sim {
namespace {

using base::CanFrame;

// Drives the emulator directly with hand-made host frames.
struct Bench {
  explicit Bench(const HunterEmulatorConfig& c = HunterEmulatorConfig{}) : emu(c) {}
  // One frame; returns what the emulator sent.
  std::vector<CanFrame> step(std::vector<CanFrame> rx = {}) {
    core::FixedVector<CanFrame, 16> tx;
    emu.step(rx.data(), rx.size(), tx);
    std::vector<CanFrame> out(tx.begin(), tx.end());
    for (const CanFrame& f : out) {
      base::HunterMessage m;
      if (base::decode_frame(f, m) == base::DecodeStatus::kOk &&
          m.kind == base::FrameKind::kSystemState) {
        last_state = m.system;
        ++states;
      }
    }
    return out;
  }
  void run(int frames, const CanFrame* every20 = nullptr) {
    for (int i = 0; i < frames; ++i) {
      if (every20 && i % 20 == 0)
        step({*every20});
      else
        step();
    }
  }
  void enable() {
    step({base::encode_control_mode(base::kModeCan)});
    step({base::encode_brake(base::kBrakeReleased)});
  }
  HunterEmulator emu;
  base::SystemState last_state;
  int states = 0;
};

TEST(HunterEmulator, BootsInStandbyWithTheBrakeLocked) {
  Bench b;
  b.run(100);
  ASSERT_GE(b.states, 1);
  EXPECT_EQ(b.last_state.control_mode, base::kModeStandby);
  EXPECT_EQ(b.last_state.brake_state, base::kBrakeLocked);
  EXPECT_EQ(b.last_state.vehicle_state, base::kVehicleNormal);
  EXPECT_EQ(b.last_state.fault_word, 0);
  EXPECT_NEAR(b.last_state.battery_V, 25.2, 0.05);
}

TEST(HunterEmulator, SendsMotionFeedbackEvery20msAndStateEvery100ms) {
  Bench b;
  std::map<std::uint32_t, std::vector<std::uint64_t>> seen;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t frame = b.emu.frame();
    for (const CanFrame& f : b.step()) seen[f.id].push_back(frame);
  }
  for (std::uint32_t id : {0x221u, 0x251u, 0x252u, 0x253u}) {
    ASSERT_EQ(seen[id].size(), 50u) << std::hex << id;
    for (std::size_t k = 1; k < seen[id].size(); ++k) EXPECT_EQ(seen[id][k] - seen[id][k - 1], 20u);
  }
  for (std::uint32_t id : {0x211u, 0x261u, 0x262u, 0x263u}) {
    ASSERT_EQ(seen[id].size(), 10u) << std::hex << id;
    for (std::size_t k = 1; k < seen[id].size(); ++k)
      EXPECT_EQ(seen[id][k] - seen[id][k - 1], 100u);
  }
  EXPECT_EQ(seen.size(), 8u);  // nothing else unasked
}

TEST(HunterEmulator, IgnoresMotionUntilCanModeAndBrakeRelease) {
  Bench b;
  const CanFrame go = base::encode_motion_command({0.5, 0.0});
  b.run(200, &go);
  EXPECT_EQ(b.emu.speed_mps(), 0.0);
  EXPECT_GT(b.emu.commands_ignored(), 0u);
  b.step({base::encode_brake(base::kBrakeReleased)});  // standby ignores the brake too
  EXPECT_TRUE(b.emu.brake_locked());

  b.step({base::encode_control_mode(base::kModeCan)});
  EXPECT_EQ(b.emu.control_mode(), base::kModeCan);
  b.run(200, &go);
  EXPECT_EQ(b.emu.speed_mps(), 0.0) << "moved with the parking brake locked";

  b.step({base::encode_brake(base::kBrakeReleased)});
  b.run(200, &go);
  EXPECT_GT(b.emu.speed_mps(), 0.2);
  EXPECT_GT(b.emu.pose().x_m, 0.0);
}

TEST(HunterEmulator, AcceptsTheDocumentedOneByteCommands) {
  Bench b;
  CanFrame mode = base::encode_control_mode(base::kModeCan);
  mode.dlc = 1;
  b.step({mode});
  EXPECT_EQ(b.emu.control_mode(), base::kModeCan);
  CanFrame brake = base::encode_brake(base::kBrakeReleased);
  brake.dlc = 1;
  b.step({brake});
  EXPECT_FALSE(b.emu.brake_locked());
}

TEST(HunterEmulator, DropsToStandbyAfter500msWithoutCommands) {
  Bench b;
  b.enable();
  b.step({base::encode_motion_command({0.0, 0.0})});
  b.run(498);
  EXPECT_EQ(b.emu.control_mode(), base::kModeCan);
  EXPECT_EQ(b.emu.fault_word(), 0);
  b.run(1);  // the 500th frame without a command
  EXPECT_EQ(b.emu.control_mode(), base::kModeStandby);
  EXPECT_EQ(b.emu.fault_word(), 0x1000);  // host communication lost, sheet layout
  b.run(100);
  EXPECT_EQ(b.last_state.control_mode, base::kModeStandby);
  EXPECT_EQ(b.last_state.fault_word, 0x1000);
}

TEST(HunterEmulator, StaysInStandbyUntilCanModeIsRequestedAgain) {
  Bench b;
  b.enable();
  b.run(600);
  ASSERT_EQ(b.emu.control_mode(), base::kModeStandby);
  const CanFrame go = base::encode_motion_command({0.3, 0.0});
  b.run(200, &go);  // commands alone do not bring it back
  EXPECT_EQ(b.emu.control_mode(), base::kModeStandby);
  EXPECT_EQ(b.emu.speed_mps(), 0.0);
  b.step({base::encode_control_mode(base::kModeCan)});
  EXPECT_NE(b.emu.fault_word(), 0) << "the fault clears on the next 0x111, not on 0x421";
  b.step({go});
  EXPECT_EQ(b.emu.fault_word(), 0);
  b.run(200, &go);
  EXPECT_GT(b.emu.speed_mps(), 0.2);
}

TEST(HunterEmulator, HostCommBitFollowsTheConfiguredLayout) {
  HunterEmulatorConfig c;
  c.fault_layout = base::FaultLayout::kA;
  Bench b(c);
  b.enable();
  b.run(600);
  EXPECT_EQ(b.emu.fault_word(), 0x0200);
}

TEST(HunterEmulator, LimitsAccelerationSpeedAndSteeringRate) {
  Bench b;
  b.enable();
  const CanFrame go = base::encode_motion_command({1.5, 0.576});
  b.run(100, &go);
  // 1.5 m/s² and 1.2 rad/s for about 100 ms (the command arrived one frame in).
  EXPECT_NEAR(b.emu.speed_mps(), 0.15, 0.003);
  EXPECT_NEAR(b.emu.steer_inner_rad(), 0.12, 0.003);
  b.run(2000, &go);
  EXPECT_NEAR(b.emu.speed_mps(), 1.5, 1e-9);
  EXPECT_NEAR(b.emu.steer_inner_rad(), 0.576, 1e-9);
}

TEST(HunterEmulator, FollowsTheBicycleModel) {
  Bench b;
  b.enable();
  const double inner = 0.3;
  const CanFrame go = base::encode_motion_command({0.5, inner});
  b.run(1000, &go);  // reach the steady state
  const double yaw0 = b.emu.pose().yaw_rad;
  b.run(1000, &go);
  const double central = base::inner_to_central(inner, b.emu.config().geometry);
  const double expected = 0.5 * std::tan(central) / 0.650;  // θ̇ = v tan δ_c / L
  EXPECT_NEAR(b.emu.pose().yaw_rad - yaw0, expected * 1.0, 1e-6);
  EXPECT_GT(b.emu.pose().y_m, 0.0);  // positive steering turns left
}

// Odometry error: the 0x221 speed carries the scale, the steering the bias, and the body slips,
// so integrating the feedback drifts from the true pose; without it the two agree.
double reported_travel(Bench& b, const CanFrame& go, int frames, double& steer_reported) {
  double travel = 0.0;
  for (int i = 0; i < frames; ++i) {
    for (const CanFrame& f :
         b.step(i % 20 == 0 ? std::vector<CanFrame>{go} : std::vector<CanFrame>{})) {
      base::HunterMessage m;
      if (base::decode_frame(f, m) == base::DecodeStatus::kOk &&
          m.kind == base::FrameKind::kMotionState) {
        travel += m.motion.v_mps * 0.020;  // one 0x221 every 20 ms
        steer_reported = m.motion.steer_inner_rad;
      }
    }
  }
  return travel;
}

TEST(HunterEmulator, OdometryErrorMakesTheFeedbackDriftFromTheTruePose) {
  HunterEmulatorConfig c;
  c.odometry.speed_scale = 1.03;
  c.odometry.steer_bias_rad = 0.01;
  c.odometry.slip_sigma = 0.02;
  Bench b(c);
  Bench exact;
  b.enable();
  exact.enable();
  const CanFrame go = base::encode_motion_command({1.0, 0.0});
  double steer_b = 0.0, steer_exact = 0.0;
  const double travel_b = reported_travel(b, go, 10000, steer_b);
  const double travel_exact = reported_travel(exact, go, 10000, steer_exact);
  // Exact odometry: the feedback integrates to the true travel (to the 1 mm/s quantisation).
  EXPECT_NEAR(travel_exact, exact.emu.pose().x_m, 0.02);
  EXPECT_NEAR(steer_exact, 0.0, 1e-9);
  // With the error: some 3 % more than the wheels travelled, and the body slips besides.
  EXPECT_GT(travel_b - b.emu.pose().x_m, 0.2);
  EXPECT_NEAR(steer_b, 0.01, 0.0015);
  EXPECT_NEAR(b.emu.pose().yaw_rad, 0.0, 1e-9);  // the true wheels stay straight
}

TEST(HunterEmulator, EstopStopsTheBaseAndIsReported) {
  Bench b;
  b.enable();
  const CanFrame go = base::encode_motion_command({1.0, 0.0});
  b.run(1000, &go);
  ASSERT_GT(b.emu.speed_mps(), 0.9);
  b.emu.set_estop(true);
  b.run(400, &go);
  EXPECT_EQ(b.emu.speed_mps(), 0.0);
  EXPECT_EQ(b.last_state.vehicle_state, base::kVehicleEstop);
}

TEST(HunterEmulator, FaultClearCodesClearInjectedFaults) {
  Bench b;
  b.enable();
  b.emu.inject_fault(0x0008);
  b.emu.inject_fault(0x0020, /*clearable=*/false);
  EXPECT_EQ(b.emu.fault_word(), 0x0028);
  EXPECT_FALSE(b.emu.motion_enabled());
  b.step({base::encode_fault_clear(0x07)});  // not a clear-all code
  EXPECT_EQ(b.emu.fault_word(), 0x0028);
  b.step({base::encode_fault_clear(0xFF)});
  EXPECT_EQ(b.emu.fault_word(), 0x0020);
  EXPECT_EQ(b.emu.fault_clears(), 2u);
  b.emu.clear_injected_faults();
  EXPECT_TRUE(b.emu.motion_enabled());
}

TEST(HunterEmulator, AnswersTheSteeringZeroRequest) {
  Bench b;
  b.enable();
  const auto out = b.step({base::encode_steer_zero()});
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out[0].id, 0x43Au);
  EXPECT_EQ(out[0].data[0], 0xEE);
}

TEST(HunterEmulator, RcTakeoverIgnoresCanModeRequests) {
  Bench b;
  b.emu.set_rc_mode(true);
  b.step({base::encode_control_mode(base::kModeCan)});
  EXPECT_EQ(b.emu.control_mode(), base::kModeRc);
  b.emu.set_rc_mode(false);
  EXPECT_EQ(b.emu.control_mode(), base::kModeStandby);
}

TEST(HunterEmulator, MutedSendsNothing) {
  Bench b;
  b.emu.set_muted(true);
  for (int i = 0; i < 300; ++i) EXPECT_TRUE(b.step().empty());
}

TEST(HunterEmulator, CountsFramesThatDoNotFitTheCallersBuffer) {
  HunterEmulator emu;
  core::FixedVector<CanFrame, 2> tx;
  emu.step(nullptr, 0, tx);  // frame 0 sends 0x221, 3 × 0x25x, 0x211, 3 × 0x26x
  EXPECT_EQ(tx.size(), 2u);
  EXPECT_EQ(emu.tx_dropped(), 6u);
}

}  // namespace
}  // namespace harmoni::sim
