// eq. 8 end to end: the Controller with the generated kinematics drives the Hunter emulator over
// CAN. A twist of the leader's flange to the left seen from above (K_r = -1, as in the parameter
// table) must turn the base left, in the command and in the base's own motion.
#include <gtest/gtest.h>

#include <memory>

#include "firmware/app/controller.hpp"
#include "firmware/modes/poses.hpp"
#include "hal/sim/hunter_emulator.hpp"

namespace harmoni::app {
namespace {

struct BaseLoop {
  std::unique_ptr<Controller> ctl = std::make_unique<Controller>();
  sim::HunterEmulator emu;
  core::FixedVector<core::CanFrame, kMaxCanRx> from_base;
  CycleInput in;
  CycleOutput out;
  BaseLoop() {
    in.lra.fresh = true;
    in.fra.fresh = true;
    in.lra.q_rad = modes::kLraHome_rad;
    in.fra.q_rad = modes::kFraCarry_rad;
  }
  std::uint64_t frame = 0;
  void step(int frames) {
    for (int i = 0; i < frames; ++i) {
      // An empty room's scan at the X4's ~7 Hz: without scans the core stops the base
      // (nav.scan_lost_frames).
      in.has_scan = frame++ % 143 == 0;
      in.can_rx.clear();
      for (const core::CanFrame& f : from_base) (void)in.can_rx.try_push_back(f);
      ctl->step(in, out);
      from_base.clear();
      emu.step(out.can_tx.data(), out.can_tx.size(), from_base);
    }
  }
};

// The leader pushed forward out of VB_i and twisted about its flange z by `twist_rad` on joint 7
// (whose axis is the flange z, down at home: a negative twist is to the left seen from above).
void drive(BaseLoop& b, double twist_rad) {
  b.in.lra.q_rad[1] += 0.3;  // shoulder and elbow alike: 9 cm forward, the flange not tilted
  b.in.lra.q_rad[3] += 0.3;
  b.in.lra.q_rad[6] += twist_rad;
  b.step(4000);
}

TEST(LeaderTurn, TwistingTheLeaderLeftTurnsTheBaseLeft) {
  BaseLoop b;
  ASSERT_EQ(b.ctl->params().get(core::ParamId::kNavMapKr), -1.0);
  drive(b, -0.2);
  EXPECT_LT(b.out.telemetry.gamma_lra_rad, 0.0);
  EXPECT_GT(b.out.telemetry.v_x_cmd_mps, 0.0);
  EXPECT_GT(b.out.telemetry.v_gamma_cmd_radps, 0.0) << "commanded: left";
  EXPECT_GT(b.emu.speed_mps(), 0.02) << "the base drives forward";
  EXPECT_GT(b.emu.yaw_rate_radps(), 0.0) << "actual: left";
  EXPECT_GT(b.emu.pose().yaw_rad, 0.05);
}

TEST(LeaderTurn, TwistingTheLeaderRightTurnsTheBaseRight) {
  BaseLoop b;
  drive(b, 0.2);
  EXPECT_GT(b.out.telemetry.gamma_lra_rad, 0.0);
  EXPECT_LT(b.out.telemetry.v_gamma_cmd_radps, 0.0) << "commanded: right";
  EXPECT_GT(b.emu.speed_mps(), 0.02);
  EXPECT_LT(b.emu.yaw_rate_radps(), 0.0) << "actual: right";
  EXPECT_LT(b.emu.pose().yaw_rad, -0.05);
}

}  // namespace
}  // namespace harmoni::app
