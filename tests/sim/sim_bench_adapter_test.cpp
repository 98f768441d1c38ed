// The FCI adapter (hal/franka) on the MuJoCo bench, as harmoni-fw --robot wires them in the
// stand-in build: both FrankaArms and the FrankaHand connect to the robot file's addresses and
// see the plant. Threaded: host build only, skipped under qemu-user.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "hal/franka/franka_arm.hpp"
#include "hal/franka/franka_hand.hpp"
#include "hal/sim/bench/sim_bench_set.hpp"
#include "tests/franka/franka_test_util.hpp"

namespace harmoni::hal {
namespace {

using test::eventually;

TEST(SimBenchAdapter, BothArmsAndTheHandRunOnTheBench) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  RobotDescription robot = builtin_robot();
  robot.devices.leader_fci = "10.0.0.2";
  robot.devices.follower_fci = "10.0.1.2";
  std::string error;
  auto set = make_sim_bench(paper_scenario(), robot, SimCondition::kHaptic, 1, error);
  ASSERT_NE(set, nullptr) << error;
  franka_standin::install_bench(set->bench);
  {
    FrankaArm leader(test::test_arm_config("leader", robot.devices.leader_fci));
    FrankaArm follower(test::test_arm_config("follower", robot.devices.follower_fci));
    FrankaHandConfig hc;
    hc.address = robot.devices.follower_fci;
    FrankaHand hand(hc);
    ASSERT_EQ(leader.start(), "");
    ASSERT_EQ(follower.start(), "");
    ASSERT_EQ(hand.start(), "");
    ArmSample l0, f0;
    ASSERT_TRUE(eventually([&] { return leader.latest(l0) && follower.latest(f0); }));
    // The follower's state is the plant's follower.
    const app::Joints q_fra = set->bench->with_plant(
        [](const sim::ArmPlant& p) { return p.arm_state(sim::Arm::kFra).q_rad; });
    for (std::size_t k = 0; k < 7; ++k) EXPECT_NEAR(f0.state.q_rad[k], q_fra[k], 1e-3);
    // Zero torque from the core: the operator's hand moves the leader, the follower stays.
    const app::Joints zero{};
    ArmSample l1, f1;
    EXPECT_TRUE(eventually([&] {
      const auto now =
          static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::steady_clock::now().time_since_epoch())
                                         .count());
      leader.command(zero, now);
      follower.command(zero, now);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      leader.latest(l1);
      follower.latest(f1);
      double moved = 0.0;
      for (std::size_t k = 0; k < 7; ++k) moved += std::fabs(l1.state.q_rad[k] - l0.state.q_rad[k]);
      return moved > 0.05;
    }));
    for (std::size_t k = 0; k < 7; ++k) EXPECT_NEAR(f1.state.q_rad[k], f0.state.q_rad[k], 1e-3);
    // The core closes the gripper: the Hand's grasp closes the plant's fingers (on nothing).
    app::GripperCommand close;
    close.close = true;
    hand.command(close);
    HandSample h;
    EXPECT_TRUE(eventually([&] { return hand.latest(h) && h.state.width_m < 0.005; }));
    EXPECT_FALSE(h.state.grasped);
    hand.stop();
    follower.stop();
    leader.stop();
    EXPECT_GT(follower.status().cycles, 0u);
  }
  franka_standin::install_bench(nullptr);
  set->bench->stop();
}

}  // namespace
}  // namespace harmoni::hal
