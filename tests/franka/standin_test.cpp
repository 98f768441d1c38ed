// The libfranka 0.9.2 stand-in itself (libfranka-0.9.md §7): what the adapter tests rely on.
#include <franka/exception.h>
#include <franka/gripper.h>
#include <franka/lowpass_filter.h>
#include <franka/rate_limiting.h>
#include <franka/robot.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tests/franka/franka_test_util.hpp"
#include "tests/franka_standin/simple_bench.h"

namespace {

using franka::Duration;
using franka::RobotState;
using franka::Torques;
using A7 = std::array<double, 7>;

constexpr double kMaxStep_Nm = (1000.0 - 1e-3) * 1e-3;  // kMaxTorqueRate * kDeltaT
constexpr double kPi = 3.14159265358979323846;
const double kGain100Hz = 1e-3 / (1e-3 + 1.0 / (2.0 * kPi * 100.0));  // §7.4 at f_c = 100 Hz

class StandIn : public ::testing::Test {
 protected:
  void SetUp() override {
    bench_ = std::make_shared<franka_standin::SimpleBench>();
    arm_ = &bench_->add_arm("arm");
    hand_ = &bench_->add_hand("arm");
    franka_standin::install_bench(bench_);
  }
  void TearDown() override { franka_standin::install_bench(nullptr); }

  // Runs control() with a constant torque for `cycles` callbacks (the last one MotionFinished).
  std::vector<A7> run_constant(double tau_Nm, int cycles, bool limit_rate, double cutoff) {
    franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
    int n = 0;
    robot.control(
        [&](const RobotState&, Duration) {
          A7 tau;
          tau.fill(tau_Nm);
          return ++n < cycles ? Torques(tau) : franka::MotionFinished(Torques(tau));
        },
        limit_rate, cutoff);
    return arm_->command_history();
  }

  std::shared_ptr<franka_standin::SimpleBench> bench_;
  franka_standin::SimpleArm* arm_ = nullptr;
  franka_standin::SimpleHand* hand_ = nullptr;
};

TEST_F(StandIn, AnUnknownAddressThrowsNetworkException) {
  EXPECT_THROW(franka::Robot("10.0.0.99", franka::RealtimeConfig::kIgnore),
               franka::NetworkException);
  EXPECT_THROW(franka::Gripper("10.0.0.99"), franka::NetworkException);
  franka_standin::install_bench(nullptr);
  EXPECT_THROW(franka::Robot("arm", franka::RealtimeConfig::kIgnore), franka::NetworkException);
}

TEST_F(StandIn, TheFirstCallbackGetsZeroDurationThenWholeMilliseconds) {
  franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
  std::vector<std::uint64_t> periods;
  std::vector<std::uint64_t> times;
  robot.control([&](const RobotState& s, Duration d) {
    periods.push_back(d.toMSec());
    times.push_back(s.time.toMSec());
    const Torques t(A7{});
    return periods.size() < 20 ? t : franka::MotionFinished(t);
  });
  ASSERT_EQ(periods.size(), 20u);
  EXPECT_EQ(periods[0], 0u);
  for (std::size_t i = 1; i < periods.size(); ++i) {
    EXPECT_GE(periods[i], 1u);  // 1 ms, or more after a late cycle (lost packets)
    EXPECT_EQ(times[i] - times[i - 1], periods[i]);
  }
  EXPECT_EQ(arm_->commands(), 20u);
  EXPECT_FALSE(arm_->moving());
}

TEST_F(StandIn, MotionFinishedEndsControlAfterThatLastCommand) {
  const std::vector<A7> sent =
      run_constant(0.5, 7, /*limit_rate=*/false, franka::kMaxCutoffFrequency);
  ASSERT_EQ(sent.size(), 7u);
  EXPECT_DOUBLE_EQ(sent.back()[3], 0.5);
  EXPECT_FALSE(arm_->moving());
}

TEST_F(StandIn, TheRateLimiterAllowsAtMostOneNewtonMetrePerCycleRelativeToTauJd) {
  const std::vector<A7> sent =
      run_constant(10.0, 5, /*limit_rate=*/true, franka::kMaxCutoffFrequency);
  ASSERT_EQ(sent.size(), 5u);
  for (std::size_t k = 0; k < sent.size(); ++k) {
    EXPECT_NEAR(sent[k][0], kMaxStep_Nm * static_cast<double>(k + 1), 1e-12) << "cycle " << k;
  }
}

TEST_F(StandIn, TheLowPassFilterBlendsTheCommandWithTauJd) {
  const std::vector<A7> sent = run_constant(10.0, 3, /*limit_rate=*/false, 100.0);
  ASSERT_EQ(sent.size(), 3u);
  double y = 0.0;
  for (std::size_t k = 0; k < sent.size(); ++k) {
    y = kGain100Hz * 10.0 + (1.0 - kGain100Hz) * y;
    EXPECT_NEAR(sent[k][6], y, 1e-12) << "cycle " << k;
  }
}

TEST_F(StandIn, WithTheDefaultsTheFilterRunsFirstAndTheLimiterCapsIt) {
  franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
  int n = 0;
  A7 tau;
  tau.fill(0.5);  // filtered: 0.193 Nm, under the limiter's step
  robot.control([&](const RobotState&, Duration) {
    return ++n < 2 ? Torques(tau) : franka::MotionFinished(Torques(tau));
  });
  const auto sent = arm_->command_history();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_NEAR(sent[0][0], kGain100Hz * 0.5, 1e-12);
  EXPECT_NEAR(franka::lowpassFilter(1e-3, 10.0, 0.0, 100.0), kGain100Hz * 10.0, 1e-12);
  EXPECT_NEAR(franka::limitRate(franka::kMaxTorqueRate, A7{{10, -10, 0, 0, 0, 0, 0}}, A7{})[1],
              -kMaxStep_Nm, 1e-12);
}

TEST_F(StandIn, ANonFiniteTorqueThrowsInvalidArgumentAndNeverReachesTheBench) {
  for (bool limit_rate : {true, false}) {
    for (double cutoff : {100.0, franka::kMaxCutoffFrequency}) {
      franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
      int n = 0;
      EXPECT_THROW(robot.control(
                       [&](const RobotState&, Duration) {
                         A7 tau{};
                         if (++n == 3) tau[2] = std::numeric_limits<double>::quiet_NaN();
                         return Torques(tau);
                       },
                       limit_rate, cutoff),
                   std::invalid_argument);
      EXPECT_EQ(n, 3);
    }
  }
  EXPECT_EQ(arm_->nonfinite_commands(), 0u);
  EXPECT_FALSE(arm_->moving());
}

TEST_F(StandIn, AnInjectedReflexThrowsControlExceptionWithTheFlagUntilRecovery) {
  franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
  int n = 0;
  try {
    robot.control([&](const RobotState&, Duration) {
      if (++n == 5) franka_standin::inject_control_exception("arm", "reflex!", "joint_reflex");
      return Torques(A7{});
    });
    FAIL() << "control() returned";
  } catch (const franka::ControlException& e) {
    EXPECT_STREQ(e.what(), "reflex!");
    ASSERT_FALSE(e.log.empty());
    EXPECT_TRUE(e.log.back().state.current_errors.joint_reflex);
  }
  EXPECT_EQ(n, 5);
  RobotState s = robot.readOnce();
  EXPECT_TRUE(s.current_errors.joint_reflex);
  EXPECT_EQ(s.robot_mode, franka::RobotMode::kReflex);
  EXPECT_NE(static_cast<std::string>(s.current_errors).find("joint_reflex"), std::string::npos);
  robot.automaticErrorRecovery();
  s = robot.readOnce();
  EXPECT_FALSE(static_cast<bool>(s.current_errors));
  EXPECT_EQ(s.robot_mode, franka::RobotMode::kIdle);
  EXPECT_THROW(franka_standin::inject_control_exception("arm", "x", "no_such_flag"),
               std::invalid_argument);
}

TEST_F(StandIn, AnInjectedNetworkFaultLosesTheConnectionUntilANewRobot) {
  franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
  franka_standin::inject_network_exception("arm", "link lost");
  EXPECT_THROW(robot.control([](const RobotState&, Duration) { return Torques(A7{}); }),
               franka::NetworkException);
  EXPECT_THROW(robot.readOnce(), franka::NetworkException);
  EXPECT_THROW(robot.automaticErrorRecovery(), franka::NetworkException);
  franka::Robot again("arm", franka::RealtimeConfig::kIgnore);
  EXPECT_NO_THROW(again.readOnce());
}

TEST_F(StandIn, ABenchRaisedFlagAbortsTheMotionAsAReflex) {
  franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
  arm_->raise_flag("power_limit_violation");
  EXPECT_THROW(robot.control([](const RobotState&, Duration) { return Torques(A7{}); }),
               franka::ControlException);
  robot.automaticErrorRecovery();
  EXPECT_EQ(arm_->recoveries(), 1u);
  EXPECT_FALSE(static_cast<bool>(robot.readOnce().current_errors));
}

TEST_F(StandIn, ReadOnceWhileControlRunsThrowsInvalidOperation) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
  std::atomic<bool> running{false}, done{false};
  std::thread loop([&] {
    robot.control([&](const RobotState&, Duration) {
      running = true;
      const Torques t(A7{});
      return done.load() ? franka::MotionFinished(t) : t;
    });
  });
  ASSERT_TRUE(harmoni::test::eventually([&] { return running.load(); }));
  EXPECT_THROW(robot.readOnce(), franka::InvalidOperationException);
  EXPECT_THROW(robot.control([](const RobotState&, Duration) { return Torques(A7{}); }),
               franka::InvalidOperationException);
  done = true;
  loop.join();
  EXPECT_NO_THROW(robot.readOnce());
}

TEST_F(StandIn, EnforcedRealtimeWithoutAnRtKernelThrowsRealtimeException) {
  std::ifstream rt("/sys/kernel/realtime");
  int flag = 0;
  if ((rt >> flag) && flag == 1) GTEST_SKIP() << "this kernel is PREEMPT_RT";
  franka::Robot robot("arm");  // kEnforce is the default
  EXPECT_THROW(robot.control([](const RobotState&, Duration) { return Torques(A7{}); }),
               franka::RealtimeException);
  EXPECT_EQ(arm_->commands(), 0u);
}

TEST_F(StandIn, CollisionBehaviourReachesTheBench) {
  franka::Robot robot("arm", franka::RealtimeConfig::kIgnore);
  A7 lower{}, upper{};
  lower.fill(10.0);
  upper.fill(25.0);
  std::array<double, 6> f{};
  f.fill(30.0);
  robot.setCollisionBehavior(lower, upper, f, f);
  EXPECT_DOUBLE_EQ(arm_->upper_torque_Nm()[4], 25.0);
}

TEST_F(StandIn, ErrorsCopyTheirFlagsAndNameThem) {
  std::array<bool, 41> flags{};
  flags[6] = true;  // joint_reflex
  const franka::Errors a(flags);
  franka::Errors b;
  EXPECT_FALSE(static_cast<bool>(b));
  b = a;
  const franka::Errors c(b);
  EXPECT_TRUE(c.joint_reflex);
  EXPECT_FALSE(c.cartesian_reflex);
  EXPECT_EQ(static_cast<std::string>(c), "[\"joint_reflex\"]");
  EXPECT_THROW(Torques({1.0, 2.0}), std::invalid_argument);
}

TEST_F(StandIn, TheGripperGraspsTheBenchObjectWithinTheEpsilons) {
  franka::Gripper gripper("arm");
  EXPECT_TRUE(gripper.grasp(0.04, 0.1, 40.0));
  EXPECT_TRUE(gripper.readOnce().is_grasped);
  EXPECT_FALSE(gripper.grasp(0.02, 0.1, 40.0));  // the object is 4 cm, not 2 +- 0.5
  EXPECT_TRUE(gripper.move(0.08, 0.1));
  EXPECT_DOUBLE_EQ(gripper.readOnce().width, 0.08);
  EXPECT_FALSE(gripper.readOnce().is_grasped);
  EXPECT_EQ(hand_->grasps(), 2u);
}

}  // namespace
