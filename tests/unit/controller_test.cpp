// The Controller end to end: eq. 1's composition per mode, the mode machine driven by marker
// detections and keys, and safety on every output.
#include "firmware/app/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "firmware/modes/poses.hpp"
#include "generated/panda_kinematics.hpp"

namespace harmoni::app {
namespace {

using modes::Mode;

struct Rig {
  std::unique_ptr<Controller> ctl = std::make_unique<Controller>();
  CycleInput in;
  CycleOutput out;
  Rig() {
    in.lra.fresh = true;
    in.fra.fresh = true;
    in.lra.q_rad = modes::kLraHome_rad;
    in.fra.q_rad = modes::kFraCarry_rad;
  }
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) ctl->step(in, out);
  }
  // Pushes the leader's flange 9 cm forward (out of VB_i) without tilting it: shoulder and
  // elbow by the same angle keep the flange z pointing down.
  void push_forward() {
    in.lra.q_rad[1] += 0.3;
    in.lra.q_rad[3] += 0.3;
  }
  bool notified(Notification n) const {
    return std::find(out.notifications.begin(), out.notifications.end(), n) !=
           out.notifications.end();
  }
  // A detection of marker `id` at `ahead_m` in front of the follower's base.
  void see_marker(std::uint32_t id, double ahead_m) {
    gen::panda::Pose fl;
    gen::panda::Jacobian J;
    gen::panda::pose_jacobian_flange(arm::to_vec7(in.fra.q_rad), fl, J);
    const Eigen::Vector3d target(ahead_m, 0.0, 0.1);
    Eigen::Vector3d p_cam = fl.R.transpose() * (target - fl.p);
    p_cam -= Eigen::Vector3d(ctl->params().get(core::ParamId::kArmFraCameraX),
                             ctl->params().get(core::ParamId::kArmFraCameraY),
                             ctl->params().get(core::ParamId::kArmFraCameraZ));
    in.has_marker = true;
    in.marker.marker_id = id;
    in.marker.x_m = p_cam.x();
    in.marker.y_m = p_cam.y();
    in.marker.z_m = p_cam.z();
  }
};

double max_abs(const Joints& t) {
  double m = 0;
  for (double v : t) m = std::max(m, std::fabs(v));
  return m;
}

TEST(Controller, LeaderAtHomeAndStillFeelsNothingInNavigation) {
  Rig r;
  r.step(5);
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
  EXPECT_LT(max_abs(r.out.tau_lra_Nm), 1e-9);
  EXPECT_LT(max_abs(r.out.tau_fra_Nm), 1e-9);
  EXPECT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0);
}

// eq. 8: γ_lra is the flange's rotation about its own z axis, which points down at home. Joint 7
// turns the flange about exactly that axis; joint 1 turns it about the base +z, the other way.
TEST(Controller, TwistingTheLeaderLeftTurnsTheBaseLeft) {
  Rig r;
  r.push_forward();          // out of the dead band
  r.in.lra.q_rad[6] -= 0.2;  // a twist to the left seen from above = -0.2 about the flange z
  r.step();
  EXPECT_NEAR(r.out.telemetry.gamma_lra_rad, -0.2, 1e-9);
  EXPECT_NEAR(r.out.telemetry.v_gamma_cmd_radps, 0.2, 1e-9);  // eq. 8, K_r = -1: left
  r.in.lra.q_rad[6] = modes::kLraHome_rad[6];
  r.in.lra.q_rad[0] += 0.2;  // the whole arm turned left about the base +z: the same twist
  r.step();
  EXPECT_NEAR(r.out.telemetry.gamma_lra_rad, -0.2, 1e-9);
  EXPECT_NEAR(r.out.telemetry.v_gamma_cmd_radps, 0.2, 1e-9);
}

TEST(Controller, TwistingTheLeaderRightTurnsTheBaseRight) {
  Rig r;
  r.push_forward();
  r.in.lra.q_rad[6] += 0.2;
  r.step();
  EXPECT_NEAR(r.out.telemetry.gamma_lra_rad, 0.2, 1e-9);
  EXPECT_NEAR(r.out.telemetry.v_gamma_cmd_radps, -0.2, 1e-9);
}

// eq. 7/8: inside VB_i the twist commands nothing.
TEST(Controller, TwistInsideTheDeadBandCommandsNothing) {
  Rig r;
  r.in.lra.q_rad[6] -= 0.2;
  r.step();
  EXPECT_NEAR(r.out.telemetry.gamma_lra_rad, -0.2, 1e-9);
  EXPECT_EQ(r.out.telemetry.v_gamma_cmd_radps, 0.0);
  EXPECT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0);
}

// Past VB_e the leader is driven home in x and about its flange z: the torque on joint 7 (whose
// axis is the flange z) pulls the twist back, and only while returning.
TEST(Controller, BeyondTheOuterBoundaryTheLeaderIsPulledHomeInXAndGamma) {
  Rig r;
  r.push_forward();
  r.in.lra.q_rad[6] += 0.3;  // γ = +0.3
  r.step(200);
  const double tau7_inside = r.out.tau_lra_Nm[6];
  r.in.lra.q_rad[1] = 0.9;  // stretched out, beyond VB_e
  r.in.lra.q_rad[3] = -0.9;
  r.step();
  ASSERT_GT(r.out.telemetry.x_lra_m, 0.4);
  r.in.lra.q_rad = modes::kLraHome_rad;  // back between the boundaries: still returning
  r.push_forward();
  r.in.lra.q_rad[6] += 0.3;
  r.step(200);
  EXPECT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0);
  EXPECT_EQ(r.out.telemetry.v_gamma_cmd_radps, 0.0);
  const double k_gamma = r.ctl->params().get(core::ParamId::kArmWsKHomeGamma);
  ASSERT_GT(k_gamma, 0.0);
  // Joint 7 turns the flange about its own z: the spring's torque is -k·γ on it.
  EXPECT_NEAR(r.out.tau_lra_Nm[6] - tau7_inside, -k_gamma * 0.3, 0.05);
  EXPECT_LT(r.out.tau_lra_Nm[6], tau7_inside - 0.5);
}

TEST(Controller, PushingTheLeaderForwardDrivesTheBaseForward) {
  Rig r;
  r.in.lra.q_rad[1] += 0.25;  // shoulder leans: the flange moves away from the operator
  r.step();
  const double dx = r.out.telemetry.x_lra_m;
  ASSERT_GT(dx, 0.05);
  ASSERT_LT(dx, 0.4);
  EXPECT_NEAR(r.out.telemetry.v_x_cmd_mps, std::min(0.5, 0.5 * dx / 0.35), 1e-9);
  // Displaced in y/z too: the workspace impedance pushes back, so the leader torque is non-zero.
  r.step(100);
  EXPECT_GT(max_abs(r.out.tau_lra_Nm), 0.1);
}

TEST(Controller, WrongMarkerNeverLeavesNavigation) {
  Rig r;
  r.see_marker(3, 0.3);
  r.step(500);
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
}

TEST(Controller, FullTaskCycleThroughEveryMode) {
  Rig r;
  r.see_marker(7, 0.3);
  r.step(5);
  ASSERT_EQ(r.ctl->mode(), Mode::Align);
  EXPECT_TRUE(r.notified(Notification::kModeAlign));
  r.in.has_marker = false;
  // ALIGN drives the leader towards the follower: move the follower away first.
  r.in.fra.q_rad[0] = 0.3;
  r.step();
  // the trajectory was planned from the leader's pose at entry to the old q_fra: still home.
  r.in.lra.q_rad = r.in.fra.q_rad;
  r.step();
  ASSERT_EQ(r.ctl->mode(), Mode::Manip);
  EXPECT_TRUE(r.notified(Notification::kModeManip));
  EXPECT_EQ(r.out.telemetry.phi, 1.0);
  // eq. 2: leader ahead on joint 2 -> follower torque positive on joint 2 (after the ramp).
  r.in.lra.q_rad[1] += 0.01;
  r.step(50);
  EXPECT_NEAR(r.out.tau_fra_Nm[1], 600.0 * 0.01, 1e-9);
  // g grasps, a second g opens, a third grasps again.
  r.in.keys = kKeyGrasp;
  r.step();
  EXPECT_TRUE(r.out.gripper.close);
  r.step();
  EXPECT_FALSE(r.out.gripper.close);
  r.step();
  EXPECT_TRUE(r.out.gripper.close);
  r.in.keys = kKeyDrop;
  r.step();
  r.in.keys = 0;
  ASSERT_EQ(r.ctl->mode(), Mode::Drop);
  // The drop runs by itself: bin, open, carry pose.
  bool opened = false;
  for (int f = 0; f < 30000 && r.ctl->mode() == Mode::Drop; ++f) {
    r.step();
    opened = opened || !r.out.gripper.close;
  }
  EXPECT_TRUE(opened);
  ASSERT_EQ(r.ctl->mode(), Mode::Return);
  // RETURN: once the leader is home and still, navigation resumes.
  r.in.lra.q_rad = modes::kLraHome_rad;
  r.in.lra.dq_radps = {};
  r.step();
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
  EXPECT_TRUE(r.notified(Notification::kModeNav));
}

// The maintenance switch takes the automatic switch's way (it used to jump into MANIP, the
// follower lurching to the leader's joints, or into NAV with the leader wherever it was).
TEST(Controller, ForcedManipulationAlignsTheLeaderWithTheFollowerFirst) {
  Rig r;
  r.in.fra.q_rad[0] = 0.3;  // the follower is turned away from the leader
  r.step(5);
  r.in.force_mode = 2;
  r.step();
  EXPECT_EQ(r.ctl->mode(), Mode::Align);
  EXPECT_TRUE(r.notified(Notification::kModeForced));
  EXPECT_TRUE(r.notified(Notification::kModeAlign));
  r.step(19);  // the request held for 20 frames: still one switch
  r.in.force_mode = 0;
  r.step(300);
  EXPECT_EQ(r.ctl->mode(), Mode::Align);
  EXPECT_EQ(r.out.telemetry.phi, 0.0);
  EXPECT_GT(r.out.tau_lra_Nm[0], 1.0) << "the leader is driven towards the follower";
  EXPECT_LT(max_abs(r.out.tau_fra_Nm), 1e-9) << "the follower holds where it is";
  r.in.lra.q_rad = r.in.fra.q_rad;  // the leader arrived
  r.step();
  EXPECT_EQ(r.ctl->mode(), Mode::Manip);
  EXPECT_TRUE(r.notified(Notification::kModeManip));
  EXPECT_EQ(r.out.telemetry.phi, 1.0);
}

TEST(Controller, ForcedNavigationReturnsTheLeaderHomeAndNeverStartsTheBase) {
  Rig r;
  // The follower (and, once aligned, the leader) where the leader in navigation would drive
  // the base forward and turn it.
  r.in.fra.q_rad[0] += 0.2;
  r.in.fra.q_rad[1] += 0.3;
  r.in.fra.q_rad[3] += 0.3;
  r.in.force_mode = 2;
  r.step();
  r.in.force_mode = 0;
  r.in.lra.q_rad = r.in.fra.q_rad;
  r.step();
  ASSERT_EQ(r.ctl->mode(), Mode::Manip);
  r.step(100);
  r.in.force_mode = 1;
  r.step();
  EXPECT_EQ(r.ctl->mode(), Mode::Return);
  EXPECT_TRUE(r.notified(Notification::kModeForced));
  EXPECT_TRUE(r.notified(Notification::kModeReturn));
  r.in.force_mode = 0;
  // The leader follows its way home over 2 s; the base is never commanded.
  const Joints from = r.in.lra.q_rad;
  for (int f = 0; f <= 2000; ++f) {
    for (int i = 0; i < 7; ++i) {
      const double s = f / 2000.0;
      r.in.lra.q_rad[i] = from[i] + s * (modes::kLraHome_rad[i] - from[i]);
    }
    r.step();
    ASSERT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0) << f;
    ASSERT_EQ(r.out.telemetry.v_gamma_cmd_radps, 0.0) << f;
    ASSERT_LT(max_abs(r.out.tau_fra_Nm), 1e-9) << "the follower holds where it is, " << f;
    if (r.ctl->mode() == Mode::Nav) break;
  }
  r.in.lra.q_rad = modes::kLraHome_rad;
  r.step();
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
  for (int f = 0; f < 500; ++f) {
    r.step();
    ASSERT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0) << f;
    ASSERT_EQ(r.out.telemetry.v_gamma_cmd_radps, 0.0) << f;
    ASSERT_EQ(r.ctl->base_status().command.v_mps, 0.0) << f;
  }
}

TEST(Controller, StaleArmStateStopsTheBaseAndRaisesAFault) {
  Rig r;
  r.push_forward();
  r.in.lra.q_rad[0] += 0.2;
  r.step();
  EXPECT_NE(r.out.telemetry.v_gamma_cmd_radps, 0.0);
  r.in.fra.fresh = false;
  // Lost in the frame the age passes arm.safety.state_timeout (the notification comes then).
  r.step(static_cast<int>(r.ctl->params().get_int(core::ParamId::kArmStateTimeout)) + 1);
  EXPECT_NE(r.out.telemetry.fault_flags & kFaultFraStateLost, 0u);
  EXPECT_TRUE(r.notified(Notification::kArmStateLost));
  EXPECT_EQ(r.out.telemetry.v_gamma_cmd_radps, 0.0);
  EXPECT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0);
  r.in.fra.fresh = true;
  r.step();
  EXPECT_TRUE(r.notified(Notification::kArmStateRestored));
}

TEST(Controller, AStaleScanSlowsTheBaseToTheNearObstacleGainThenStopsIt) {
  // A lidar that stalls or goes away hands over no scans (hal/ydlidar): the core's scan age
  // grows. Past nav.scan_stale_frames the base drives at K_v near (DESIGN §1), past
  // nav.scan_lost_frames it gets no command, and a new scan restores both.
  Rig r;
  const int stale = r.ctl->params().get_int(core::ParamId::kNavScanStaleFrames);
  const int lost = r.ctl->params().get_int(core::ParamId::kNavScanLostFrames);
  ASSERT_EQ(stale, 500);  // the defaults
  ASSERT_EQ(lost, 1500);
  r.in.lra.q_rad[1] += 0.25;  // leader pushed forward
  r.in.has_scan = true;       // an empty room: no return on any beam
  r.step();
  const double dx = r.out.telemetry.x_lra_m;
  const double v_free = std::min(0.5, 0.5 * dx / 0.35);
  const double v_near = 0.2 * dx / 0.35;
  ASSERT_NEAR(r.out.telemetry.v_x_cmd_mps, v_free, 1e-9);
  ASSERT_EQ(r.out.telemetry.fault_flags & kFaultScanStale, 0u);
  r.in.has_scan = false;
  r.step(stale);  // age nav.scan_stale_frames: not stale yet
  EXPECT_NEAR(r.out.telemetry.v_x_cmd_mps, v_free, 1e-9);
  EXPECT_EQ(r.out.telemetry.fault_flags & kFaultScanStale, 0u);
  r.step();
  EXPECT_NEAR(r.out.telemetry.v_x_cmd_mps, v_near, 1e-9);
  EXPECT_NE(r.out.telemetry.fault_flags & kFaultScanStale, 0u);
  EXPECT_FALSE(r.out.telemetry.obstacle_near);  // slowed for the age, not for an obstacle
  r.step(lost - stale - 1);                     // age nav.scan_lost_frames
  EXPECT_NEAR(r.out.telemetry.v_x_cmd_mps, v_near, 1e-9);
  r.step();
  EXPECT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0);
  EXPECT_EQ(r.out.telemetry.v_gamma_cmd_radps, 0.0);
  r.step(5000);  // stays stopped however long it lasts
  EXPECT_EQ(r.out.telemetry.v_x_cmd_mps, 0.0);
  r.in.has_scan = true;
  r.step();
  EXPECT_NEAR(r.out.telemetry.v_x_cmd_mps, v_free, 1e-9);
  EXPECT_EQ(r.out.telemetry.fault_flags & kFaultScanStale, 0u);
}

TEST(Controller, ParameterCommitLandsAtTheFrameBoundary) {
  Rig r;
  r.in.params.commit_id = 7;
  r.in.params.items.push_back(
      {static_cast<std::uint16_t>(core::ParamId::kNavMapKr), {core::ParamType::Float, -2.0}});
  r.push_forward();
  r.in.lra.q_rad[6] += 0.1;  // γ = +0.1 about the flange z
  r.step();
  EXPECT_EQ(r.out.param_ack.commit_id, 7u);
  EXPECT_TRUE(r.out.param_ack.result.ok());
  EXPECT_TRUE(r.notified(Notification::kParamsApplied));
  EXPECT_NEAR(r.out.telemetry.v_gamma_cmd_radps, -0.2, 1e-9);  // the new K_r in the same frame
}

// The configs are rebuilt from the table whenever it changes, and only from it: a later change
// of another parameter keeps the first one's effect.
TEST(Controller, TurnRateCapParameterTakesEffectInTheFrameItIsCommitted) {
  Rig r;
  r.push_forward();          // out of VB_i, where eq. 8 commands a turn
  r.in.lra.q_rad[6] -= 0.8;  // a twist to the left: eq. 8 asks for +0.8 rad/s
  r.step();
  EXPECT_NEAR(r.out.telemetry.v_gamma_cmd_radps, 0.5, 1e-12);  // today's cap
  r.in.params.commit_id = 1;
  r.in.params.items.push_back(
      {static_cast<std::uint16_t>(core::ParamId::kNavMapVGammaMax), {core::ParamType::Float, 0.3}});
  r.step();
  EXPECT_TRUE(r.out.param_ack.result.ok());
  EXPECT_NEAR(r.out.telemetry.v_gamma_cmd_radps, 0.3, 1e-12);
  r.in.params.commit_id = 2;
  r.in.params.items.clear();
  r.in.params.items.push_back(
      {static_cast<std::uint16_t>(core::ParamId::kHapticKx), {core::ParamType::Float, 20.0}});
  r.step();
  EXPECT_TRUE(r.out.param_ack.result.ok());
  EXPECT_NEAR(r.out.telemetry.v_gamma_cmd_radps, 0.3, 1e-12);
}

TEST(Controller, NonLiveParameterIsRefusedWhileAnArmMoves) {
  Rig r;
  r.in.fra.dq_radps[1] = 0.5;
  r.in.params.commit_id = 1;
  r.in.params.items.push_back(
      {static_cast<std::uint16_t>(core::ParamId::kArmTauRateLimit), {core::ParamType::Float, 0.5}});
  r.step();
  EXPECT_EQ(r.out.param_ack.result.status, core::ParamStatus::kNotLiveWhileMoving);
  EXPECT_TRUE(r.notified(Notification::kParamsRejected));
  EXPECT_EQ(r.ctl->params().get(core::ParamId::kArmTauRateLimit), 1.0);
}

// Property: whatever arrives — NaN, inf, huge values, random modes — every torque stays inside
// the Panda's limits and changes by at most 1 Nm per cycle.
TEST(ControllerProperty, TorquesStayWithinLimitsAndRateForAnyInput) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             1e300,
                             -1e300,
                             0.0};
  auto value = [&](double scale) {
    const double p = 0.5 * (u(rng) + 1.0);
    if (p < 0.02) return specials[static_cast<std::size_t>(rng() % 6)];
    return scale * u(rng);
  };
  Rig r;
  Joints prev_lra{}, prev_fra{};
  const double tau_max[7] = {87, 87, 87, 87, 12, 12, 12};
  for (int f = 0; f < 20000; ++f) {
    for (int i = 0; i < 7; ++i) {
      r.in.lra.q_rad[i] = modes::kLraHome_rad[i] + value(1.5);
      r.in.lra.dq_radps[i] = value(3.0);
      r.in.fra.q_rad[i] = modes::kFraCarry_rad[i] + value(1.5);
      r.in.fra.dq_radps[i] = value(3.0);
    }
    r.in.lra.fresh = (rng() % 50) != 0;
    r.in.fra.fresh = (rng() % 50) != 0;
    r.in.force_mode = static_cast<std::uint8_t>(rng() % 200 == 0 ? 1 + rng() % 2 : 0);
    r.in.keys = static_cast<std::uint8_t>(rng() % 100 == 0 ? 1 + rng() % 2 : 0);
    r.step();
    for (int i = 0; i < 7; ++i) {
      ASSERT_TRUE(std::isfinite(r.out.tau_lra_Nm[i])) << f;
      ASSERT_TRUE(std::isfinite(r.out.tau_fra_Nm[i])) << f;
      ASSERT_LE(std::fabs(r.out.tau_lra_Nm[i]), tau_max[i]) << f;
      ASSERT_LE(std::fabs(r.out.tau_fra_Nm[i]), tau_max[i]) << f;
      ASSERT_LE(std::fabs(r.out.tau_lra_Nm[i] - prev_lra[i]), 1.0 + 1e-12) << f;
      ASSERT_LE(std::fabs(r.out.tau_fra_Nm[i] - prev_fra[i]), 1.0 + 1e-12) << f;
    }
    prev_lra = r.out.tau_lra_Nm;
    prev_fra = r.out.tau_fra_Nm;
    ASSERT_TRUE(std::isfinite(r.out.telemetry.v_x_cmd_mps));
    ASSERT_LE(std::fabs(r.out.telemetry.v_x_cmd_mps), 0.5);
  }
}

TEST(Controller, LogsACycleRecordEveryDividerFrames) {
  Rig r;
  int cycles = 0;
  for (int f = 0; f < 100; ++f) {
    r.step();
    std::size_t pos = 0;
    while (pos + 4 <= r.out.log.size()) {
      const std::uint8_t kind = r.out.log[pos];
      const std::uint8_t id = r.out.log[pos + 1];
      const std::size_t len = r.out.log[pos + 2] | (r.out.log[pos + 3] << 8);
      if (kind == 'D' && id == kLogCycle) ++cycles;
      pos += 4 + len;
    }
    EXPECT_EQ(pos, r.out.log.size());
  }
  EXPECT_EQ(cycles, 10);
}

void commit(Rig& r, std::uint32_t id, core::ParamId p, core::ParamType t, double v) {
  r.in.params.commit_id = id;
  r.in.params.items.clear();
  r.in.params.items.push_back({static_cast<std::uint16_t>(p), {t, v}});
}
void no_commit(Rig& r) {
  r.in.params.commit_id = 0;
  r.in.params.items.clear();
}

TEST(Controller, ChangedScanThresholdsMoveWhenTheScanStaleFaultRises) {
  Rig r;
  r.in.has_scan = true;
  commit(r, 1, core::ParamId::kNavScanStaleFrames, core::ParamType::Int, 100);
  r.step();
  ASSERT_TRUE(r.out.param_ack.result.ok());
  no_commit(r);
  r.in.has_scan = false;
  r.step(100);  // age 100: not stale yet
  EXPECT_EQ(r.out.telemetry.fault_flags & kFaultScanStale, 0u);
  r.step();  // age 101: stale, 400 frames before the default would say so
  EXPECT_NE(r.out.telemetry.fault_flags & kFaultScanStale, 0u);
  // Raised past the age the scan has: no longer stale.
  commit(r, 2, core::ParamId::kNavScanStaleFrames, core::ParamType::Int, 1000);
  r.step();
  ASSERT_TRUE(r.out.param_ack.result.ok());
  EXPECT_EQ(r.out.telemetry.fault_flags & kFaultScanStale, 0u);
}

TEST(Controller, AScanStaleThresholdAtOrPastTheLostOneIsRefused) {
  Rig r;
  commit(r, 1, core::ParamId::kNavScanStaleFrames, core::ParamType::Int, 1500);  // = lost
  r.step();
  EXPECT_EQ(r.out.param_ack.result.status, core::ParamStatus::kInconsistent);
  EXPECT_TRUE(r.notified(Notification::kParamsRejected));
  EXPECT_EQ(r.ctl->params().get_int(core::ParamId::kNavScanStaleFrames), 500);
  commit(r, 2, core::ParamId::kNavScanLostFrames, core::ParamType::Int, 400);  // below stale
  r.step();
  EXPECT_EQ(r.out.param_ack.result.status, core::ParamStatus::kInconsistent);
  EXPECT_EQ(r.ctl->params().get_int(core::ParamId::kNavScanLostFrames), 1500);
}

// A detection with a poor corner fit or from an old image is not counted: it neither advances
// the count towards ALIGN nor shows as visible, and telemetry counts it as rejected.
TEST(Controller, AMarkerWithAPoorFitIsRejectedNotCounted) {
  Rig r;
  r.see_marker(7, 0.3);
  r.in.marker.reproj_err_px = 2.5;  // above modes.marker_max_reproj_px = 2.0
  r.step(500);
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
  EXPECT_FALSE(r.out.telemetry.marker_visible);
  EXPECT_EQ(r.out.telemetry.markers_rejected, 500u);
  // A looser limit lets the same detections count.
  commit(r, 1, core::ParamId::kModesMarkerMaxReproj, core::ParamType::Float, 3.0);
  r.step();
  ASSERT_TRUE(r.out.param_ack.result.ok());
  no_commit(r);
  r.step(4);
  EXPECT_EQ(r.ctl->mode(), Mode::Align);
  EXPECT_EQ(r.out.telemetry.markers_rejected, 500u);
}

TEST(Controller, AMarkerFromAnOldImageIsRejectedNotCounted) {
  Rig r;
  r.see_marker(7, 0.3);
  r.in.marker.age_frames = 201;  // above modes.marker_max_age_frames = 200
  r.step(500);
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
  EXPECT_FALSE(r.out.telemetry.marker_visible);
  EXPECT_EQ(r.out.telemetry.markers_rejected, 500u);
  r.in.marker.age_frames = 5;
  r.step(5);
  EXPECT_EQ(r.ctl->mode(), Mode::Align);
}

TEST(Controller, AMarkerAtTheLimitsCounts) {
  Rig r;
  r.see_marker(7, 0.3);
  r.in.marker.reproj_err_px = 2.0;  // the limits themselves are accepted
  r.in.marker.age_frames = 200;
  r.step(4);
  EXPECT_TRUE(r.out.telemetry.marker_visible);
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
  r.step();  // the fifth detection (modes.detections_needed)
  EXPECT_EQ(r.ctl->mode(), Mode::Align);
  EXPECT_EQ(r.out.telemetry.markers_rejected, 0u);
}

TEST(Controller, AMarkerWithANonFiniteReprojectionErrorIsRejected) {
  Rig r;
  r.see_marker(7, 0.3);
  r.in.marker.reproj_err_px = std::numeric_limits<double>::quiet_NaN();
  r.step(10);
  EXPECT_EQ(r.ctl->mode(), Mode::Nav);
  EXPECT_EQ(r.out.telemetry.markers_rejected, 10u);
}
}  // namespace
}  // namespace harmoni::app
