// hal/franka/franka_hand: the Hand's worker thread against the stand-in's simple bench, and a
// blocking grasp that leaves the arm's control loop alone.
#include "hal/franka/franka_hand.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "hal/franka/franka_arm.hpp"
#include "tests/franka/franka_test_util.hpp"
#include "tests/franka_standin/simple_bench.h"

namespace harmoni::hal {
namespace {

using harmoni::test::eventually;

class FrankaHandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    HARMONI_SKIP_THREADED_UNDER_QEMU();
    bench_ = std::make_shared<franka_standin::SimpleBench>();
    bench_->add_arm("fra");
    franka_standin::install_bench(bench_);
  }
  void TearDown() override { franka_standin::install_bench(nullptr); }

  FrankaHandConfig config() const {
    FrankaHandConfig c;
    c.address = "fra";
    c.state_period_ms = 5;
    return c;
  }

  std::shared_ptr<franka_standin::SimpleBench> bench_;
};

TEST_F(FrankaHandTest, NoHandAtTheAddressFailsToStart) {
  FrankaHand hand(config());
  const std::string err = hand.start();
  EXPECT_NE(err.find("hand: cannot connect to the Franka Hand at fra"), std::string::npos) << err;
  EXPECT_FALSE(hand.status().connected);
}

TEST_F(FrankaHandTest, GraspsOnAChangeOfCloseOnlyAndReportsTheResult) {
  franka_standin::SimpleHandConfig hc;
  hc.object_width_m = 0.041;
  franka_standin::SimpleHand& bench_hand = bench_->add_hand("fra", hc);
  FrankaHand hand(config());
  ASSERT_EQ(hand.start(), "");
  ASSERT_TRUE(eventually([&] {
    HandSample s;
    return hand.latest(s);
  }));
  app::GripperCommand close{true, 0.04};
  for (int i = 0; i < 50; ++i) {
    hand.command(close);  // every frame: still one grasp
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const char* r = nullptr;
  ASSERT_TRUE(eventually([&] { return (r = hand.take_result()) != nullptr; }));
  EXPECT_STREQ(r, "grasp held at 0.041 m");
  EXPECT_EQ(bench_hand.grasps(), 1u);
  ASSERT_TRUE(eventually([&] {
    HandSample s;
    return hand.latest(s) && s.state.grasped && s.seq > 0;
  }));

  hand.command({false, 0.08});
  ASSERT_TRUE(eventually([&] { return (r = hand.take_result()) != nullptr; }));
  EXPECT_STREQ(r, "opened to 0.080 m");
  EXPECT_EQ(hand.take_result(), nullptr);
  const HandStatus st = hand.status();
  EXPECT_EQ(st.grasps, 1u);
  EXPECT_EQ(st.moves, 1u);
  EXPECT_EQ(st.failures, 0u);
  EXPECT_EQ(st.last_result, "opened to 0.080 m");
}

TEST_F(FrankaHandTest, AFailedGraspIsANotificationNotAHang) {
  franka_standin::SimpleHandConfig hc;
  hc.object_width_m = 0.0;  // nothing between the fingers
  bench_->add_hand("fra", hc);
  FrankaHand hand(config());
  ASSERT_EQ(hand.start(), "");
  hand.command({true, 0.04});
  const char* r = nullptr;
  ASSERT_TRUE(eventually([&] { return (r = hand.take_result()) != nullptr; }));
  EXPECT_EQ(std::string(r).rfind("grasp failed: no object of 0.040 m", 0), 0u) << r;
  EXPECT_EQ(hand.status().failures, 1u);
  EXPECT_FALSE(hand.status().busy);
}

TEST_F(FrankaHandTest, AGraspBlockingThreeSecondsLeavesTheArmLoopRunning) {
  franka_standin::SimpleHandConfig hc;
  hc.grasp_block_ms = 3000;
  franka_standin::SimpleHand& bench_hand = bench_->add_hand("fra", hc);
  FrankaArm arm(harmoni::test::test_arm_config("follower", "fra"));
  FrankaHand hand(config());
  ASSERT_EQ(arm.start(), "");
  ASSERT_EQ(hand.start(), "");
  hand.command({true, 0.04});
  ASSERT_TRUE(eventually([&] { return bench_hand.in_call(); }));
  const std::uint64_t cycles_before = arm.status().cycles;

  // While the grasp blocks, the executive's calls keep returning and the arm's samples advance.
  std::uint64_t executive_calls = 0;
  std::uint64_t last_seq = 0;
  const char* result = nullptr;
  while (bench_hand.in_call() || result == nullptr) {
    ArmSample s;
    if (arm.latest(s)) last_seq = s.seq;
    arm.command(app::Joints{},
                static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                               std::chrono::steady_clock::now().time_since_epoch())
                                               .count()));
    HandSample h;
    hand.latest(h);
    hand.command({true, 0.04});
    if (result == nullptr) result = hand.take_result();
    ++executive_calls;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_LT(executive_calls, 60000u) << "the grasp never finished";
  }
  const std::uint64_t cycles_during = arm.status().cycles - cycles_before;
  EXPECT_STREQ(result, "grasp held at 0.040 m");
  // 3 s at 1 kHz is 3000 callbacks; a loose bound for a loaded machine.
  EXPECT_GT(cycles_during, 500u);
  EXPECT_GT(executive_calls, 100u);
  EXPECT_GT(last_seq, 500u);
  EXPECT_EQ(arm.status().state, ArmLoopState::kRunning);
}

TEST_F(FrankaHandTest, StopEndsABlockingGraspEarly) {
  franka_standin::SimpleHandConfig hc;
  hc.grasp_block_ms = 30000;
  franka_standin::SimpleHand& bench_hand = bench_->add_hand("fra", hc);
  FrankaHand hand(config());
  ASSERT_EQ(hand.start(), "");
  hand.command({true, 0.04});
  ASSERT_TRUE(eventually([&] { return hand.status().busy && bench_hand.in_call(); }));
  hand.stop();  // returns long before 30 s: Gripper::stop() ends the grasp
  EXPECT_FALSE(hand.status().connected);
  EXPECT_FALSE(bench_hand.in_call());
}

}  // namespace
}  // namespace harmoni::hal
