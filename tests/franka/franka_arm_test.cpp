// hal/franka/franka_arm: the FCI adapter against the stand-in's simple bench.
#include "hal/franka/franka_arm.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>

#include "tests/franka/franka_test_util.hpp"
#include "tests/franka_standin/simple_bench.h"

namespace harmoni::hal {
namespace {

using harmoni::test::eventually;
using harmoni::test::test_arm_config;

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

class FrankaArmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    HARMONI_SKIP_THREADED_UNDER_QEMU();
    bench_ = std::make_shared<franka_standin::SimpleBench>();
    leader_bench_ = &bench_->add_arm("lra");
    follower_bench_ = &bench_->add_arm("fra");
    franka_standin::install_bench(bench_);
  }
  void TearDown() override { franka_standin::install_bench(nullptr); }

  static std::uint64_t seq(const FrankaArm& arm) {
    ArmSample s;
    return arm.latest(s) ? s.seq : 0;
  }

  std::shared_ptr<franka_standin::SimpleBench> bench_;
  franka_standin::SimpleArm* leader_bench_ = nullptr;
  franka_standin::SimpleArm* follower_bench_ = nullptr;
};

TEST_F(FrankaArmTest, AnUnknownAddressFailsToStartWithTheLibfrankaText) {
  FrankaArm arm(test_arm_config("leader", "10.9.9.9"));
  const std::string err = arm.start();
  EXPECT_NE(err.find("leader: cannot connect to FCI at 10.9.9.9"), std::string::npos) << err;
  EXPECT_EQ(arm.status().state, ArmLoopState::kStopped);
  EXPECT_EQ(arm.status().error, err);
  ArmSample s;
  EXPECT_FALSE(arm.latest(s));
}

TEST_F(FrankaArmTest, BadCollisionThresholdsAreRefusedBeforeConnecting) {
  FrankaArmConfig c = test_arm_config("leader", "lra");
  c.upper_torque_Nm[2] = 5.0;  // below lower (20)
  FrankaArm arm(c);
  EXPECT_NE(arm.start().find("torque_Nm[2] must satisfy 0 <= lower <= upper"), std::string::npos);
  EXPECT_EQ(arm.status().state, ArmLoopState::kIdle);
  c = test_arm_config("leader", "lra");
  c.cutoff_hz = 0.0;
  FrankaArm arm2(c);
  EXPECT_NE(arm2.start().find("cutoff_hz must lie in (0, 1000]"), std::string::npos);
}

TEST_F(FrankaArmTest, StatesArriveAndCommandsReachTheBenchFilteredAndRateLimited) {
  FrankaArmConfig c = test_arm_config("leader", "lra");
  c.upper_torque_Nm[1] = 33.0;
  FrankaArm arm(c);
  ASSERT_EQ(arm.start(), "");
  EXPECT_DOUBLE_EQ(leader_bench_->upper_torque_Nm()[1], 33.0);  // setCollisionBehavior
  ASSERT_TRUE(eventually([&] { return seq(arm) > 0; }));
  app::Joints tau;
  tau.fill(10.0);
  arm.command(tau, now_ns());
  ASSERT_TRUE(eventually([&] { return leader_bench_->last_command()[0] > 9.9; }));
  arm.stop();
  // Every cycle moved at most one rate-limiter step (~1 Nm) from the last (§7.4): 10 Nm needs
  // at least ten cycles, never a jump.
  const auto sent = leader_bench_->command_history();
  ASSERT_GE(sent.size(), 10u);
  double previous = 0.0;
  for (const auto& t : sent) {
    EXPECT_LE(std::fabs(t[0] - previous), 0.999999 + 1e-9);
    previous = t[0];
  }
  ArmSample s;
  ASSERT_TRUE(arm.latest(s));
  EXPECT_TRUE(s.finite);
  EXPECT_FALSE(s.state.fresh);
  EXPECT_GT(s.stamp_ns, 0u);
  EXPECT_EQ(arm.status().state, ArmLoopState::kStopped);
  EXPECT_EQ(arm.status().error, "");  // stop() finished the motion: no error
  EXPECT_FALSE(leader_bench_->moving());
}

TEST_F(FrankaArmTest, AControlExceptionEndsOneArmsLoopTheOtherRunsOnAndRecoverRestartsIt) {
  FrankaArm leader(test_arm_config("leader", "lra"));
  FrankaArm follower(test_arm_config("follower", "fra"));
  ASSERT_EQ(leader.start(), "");
  ASSERT_EQ(follower.start(), "");
  ASSERT_TRUE(eventually([&] { return seq(leader) > 5 && seq(follower) > 5; }));

  franka_standin::inject_control_exception("fra", "libfranka: Motion aborted by reflex!",
                                           "joint_reflex");
  ASSERT_TRUE(eventually([&] { return follower.status().state == ArmLoopState::kStopped; }));
  const ArmStatus st = follower.status();
  EXPECT_NE(st.error.find("ControlException: libfranka: Motion aborted by reflex!"),
            std::string::npos)
      << st.error;
  EXPECT_NE(st.current_errors.find("joint_reflex"), std::string::npos) << st.current_errors;

  // The follower's samples stop; the leader's keep coming.
  const std::uint64_t follower_seq = seq(follower);
  const std::uint64_t leader_seq = seq(leader);
  ASSERT_TRUE(eventually([&] { return seq(leader) > leader_seq + 20; }));
  EXPECT_EQ(seq(follower), follower_seq);
  EXPECT_EQ(leader.status().state, ArmLoopState::kRunning);
  EXPECT_EQ(leader.status().error, "");

  EXPECT_EQ(follower.recover(), "");
  EXPECT_EQ(follower_bench_->recoveries(), 1u);
  ASSERT_TRUE(eventually([&] { return seq(follower) > follower_seq + 5; }));
  EXPECT_EQ(follower.status().state, ArmLoopState::kRunning);
  EXPECT_EQ(follower.status().error, "");
  EXPECT_EQ(follower.status().current_errors, "");
  EXPECT_EQ(follower.status().restarts, 1u);
  EXPECT_EQ(leader.recover(), "leader: the control loop is still running");
}

TEST_F(FrankaArmTest, ANetworkExceptionEndsTheLoopAndRecoverReconnects) {
  FrankaArm arm(test_arm_config("follower", "fra"));
  ASSERT_EQ(arm.start(), "");
  ASSERT_TRUE(eventually([&] { return seq(arm) > 0; }));
  franka_standin::inject_network_exception("fra", "libfranka: UDP receive: Timeout");
  ASSERT_TRUE(eventually([&] { return arm.status().state == ArmLoopState::kStopped; }));
  EXPECT_EQ(arm.status().error, "NetworkException: libfranka: UDP receive: Timeout");
  const std::uint64_t before = seq(arm);
  EXPECT_EQ(arm.recover(), "");
  ASSERT_TRUE(eventually([&] { return seq(arm) > before + 5; }));
  EXPECT_EQ(arm.status().state, ArmLoopState::kRunning);
}

TEST_F(FrankaArmTest, ABenchReflexIsReportedWithItsFlags) {
  FrankaArm arm(test_arm_config("leader", "lra"));
  ASSERT_EQ(arm.start(), "");
  ASSERT_TRUE(eventually([&] { return seq(arm) > 0; }));
  leader_bench_->raise_flag("cartesian_reflex");
  ASSERT_TRUE(eventually([&] { return arm.status().state == ArmLoopState::kStopped; }));
  EXPECT_NE(arm.status().error.find("ControlException"), std::string::npos);
  EXPECT_NE(arm.status().current_errors.find("cartesian_reflex"), std::string::npos);
}

TEST_F(FrankaArmTest, NanInAStateFieldMarksTheSampleNotFinite) {
  FrankaArm arm(test_arm_config("leader", "lra"));
  ASSERT_EQ(arm.start(), "");
  ASSERT_TRUE(eventually([&] {
    ArmSample s;
    return arm.latest(s) && s.finite;
  }));
  for (auto field : {franka_standin::StateField::kDq, franka_standin::StateField::kTauJ,
                     franka_standin::StateField::kQ}) {
    leader_bench_->put_nan(field);
    ASSERT_TRUE(eventually([&] {
      ArmSample s;
      return arm.latest(s) && !s.finite;
    }));
    leader_bench_->put_nan(franka_standin::StateField::kNone);
    ASSERT_TRUE(eventually([&] {
      ArmSample s;
      return arm.latest(s) && s.finite;
    }));
  }
  EXPECT_EQ(arm.status().state, ArmLoopState::kRunning);
}

TEST_F(FrankaArmTest, ANanTorqueCommandNeverReachesTheBench) {
  FrankaArm arm(test_arm_config("leader", "lra"));
  ASSERT_EQ(arm.start(), "");
  app::Joints tau{};
  tau[0] = 0.25;
  arm.command(tau, now_ns());
  ASSERT_TRUE(
      eventually([&] { return std::fabs(leader_bench_->last_command()[0] - 0.25) < 1e-3; }));
  tau[3] = std::numeric_limits<double>::quiet_NaN();
  arm.command(tau, now_ns());
  tau[3] = std::numeric_limits<double>::infinity();
  arm.command(tau, now_ns());
  const std::uint64_t commands = leader_bench_->commands();
  ASSERT_TRUE(eventually([&] { return leader_bench_->commands() > commands + 20; }));
  EXPECT_EQ(arm.status().nonfinite_commands, 2u);
  EXPECT_EQ(leader_bench_->nonfinite_commands(), 0u);
  EXPECT_EQ(arm.status().state, ArmLoopState::kRunning);      // no std::invalid_argument either
  EXPECT_NEAR(leader_bench_->last_command()[0], 0.25, 1e-3);  // the previous command holds
}

TEST_F(FrankaArmTest, AStaleCommandBecomesZeroTorqueAndThenFinishesTheMotion) {
  FrankaArmConfig c = test_arm_config("leader", "lra");
  c.command_timeout_ms = 5;
  c.stop_after_ms = 100;
  c.cutoff_hz = 1000.0;  // no filter: the zero shows up as a plain ramp
  FrankaArm arm(c);
  ASSERT_EQ(arm.start(), "");
  app::Joints tau{};
  tau[1] = 0.5;
  // Keep the command fresh until it shows, then stop sending.
  ASSERT_TRUE(eventually([&] {
    arm.command(tau, now_ns());
    return leader_bench_->last_command()[1] > 0.49;
  }));
  ASSERT_TRUE(eventually([&] { return arm.status().state == ArmLoopState::kStopped; }));
  const ArmStatus st = arm.status();
  EXPECT_GT(st.stale_commands, 0u);
  EXPECT_NE(st.error.find("leader: no torque command for 100 ms"), std::string::npos) << st.error;
  const auto sent = leader_bench_->command_history();
  ASSERT_FALSE(sent.empty());
  EXPECT_DOUBLE_EQ(sent.back()[1], 0.0);  // the stale command became zero before the end
}

TEST_F(FrankaArmTest, BeforeTheFirstCommandTheLoopWaitsLongerThenGivesUp) {
  FrankaArmConfig c = test_arm_config("leader", "lra");
  c.command_timeout_ms = 5;
  c.stop_after_ms = 20;
  c.first_command_timeout_ms = 600;
  FrankaArm arm(c);
  ASSERT_EQ(arm.start(), "");
  // Well past stop_after_ms without any command: the executive has not started yet.
  ASSERT_TRUE(eventually([&] { return arm.status().cycles > 100; }));
  EXPECT_EQ(arm.status().state, ArmLoopState::kRunning);
  ASSERT_TRUE(eventually([&] { return arm.status().state == ArmLoopState::kStopped; }));
  const ArmStatus st = arm.status();
  EXPECT_NE(st.error.find("no torque command for 600 ms after the loop started"), std::string::npos)
      << st.error;
}

TEST_F(FrankaArmTest, EnforcedRealtimeWithoutAnRtKernelStopsTheLoopWithTheReason) {
  std::ifstream rt("/sys/kernel/realtime");
  int flag = 0;
  if ((rt >> flag) && flag == 1) GTEST_SKIP() << "this kernel is PREEMPT_RT";
  FrankaArmConfig c = test_arm_config("leader", "lra");
  c.enforce_rt = true;
  FrankaArm arm(c);
  ASSERT_EQ(arm.start(), "");
  ASSERT_TRUE(eventually([&] { return arm.status().state == ArmLoopState::kStopped; }));
  // Without SCHED_FIFO permission the adapter refuses; with it (root), libfranka's kEnforce
  // check refuses the non-RT kernel.
  const std::string err = arm.status().error;
  EXPECT_TRUE(err.find("SCHED_FIFO priority 80 is not permitted") != std::string::npos ||
              err.find("RealtimeException: libfranka: Running kernel does not have realtime") !=
                  std::string::npos)
      << err;
  EXPECT_EQ(leader_bench_->commands(), 0u);
}

}  // namespace
}  // namespace harmoni::hal
