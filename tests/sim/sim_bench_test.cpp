// The MuJoCo bench behind the libfranka stand-in (hal/sim/bench): the stand-in's franka::Robot and
// franka::Gripper on it, the simulated sensors and the operator's station. Threaded (the bench's
// physics thread, the stand-in's control loops): host build only, skipped under qemu-user.
#include <franka/exception.h>
#include <franka/gripper.h>
#include <franka/robot.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>

#include "hal/sim/bench/sim_bench_set.hpp"
#include "hal/sim/mujoco/arm_plant.hpp"
#include "hal/sim/mujoco/scene_mjcf.hpp"
#include "tests/franka/franka_test_util.hpp"  // eventually(), HARMONI_SKIP_THREADED_UNDER_QEMU

namespace harmoni::hal {
namespace {

using A7 = std::array<double, 7>;
using test::eventually;
constexpr char kLeader[] = "10.0.0.2";
constexpr char kFollower[] = "10.0.1.2";
constexpr std::uint8_t kModeManip = 2;

RobotDescription test_robot() {
  RobotDescription r = builtin_robot();
  r.devices.leader_fci = kLeader;
  r.devices.follower_fci = kFollower;
  return r;
}

// The paper's scenario with the base starting at the pre-grasp pose (the object in front of the
// follower, within the camera's reach).
Scenario at_pregrasp() {
  Scenario sc = paper_scenario();
  pregrasp_pose(sc, sc.start_x_m, sc.start_y_m, sc.start_yaw_rad, test_robot());
  return sc;
}

// A point of an arm in that arm's base frame.
Eigen::Vector3d in_base(const sim::ArmPlant& p, sim::Arm arm, const Eigen::Vector3d& w) {
  const sim::FramePose b = p.arm_base_pose(arm);
  return b.R.transpose() * (w - b.p);
}

class Bench : public ::testing::Test {
 protected:
  void make(const Scenario& sc, SimCondition c = SimCondition::kHaptic) {
    std::string error;
    set_ = make_sim_bench(sc, test_robot(), c, 1, error);
    ASSERT_NE(set_, nullptr) << error;
    EXPECT_EQ(error, "");
    franka_standin::install_bench(set_->bench);
  }
  void TearDown() override {
    franka_standin::install_bench(nullptr);
    if (set_) set_->bench->stop();
  }
  A7 q(sim::Arm arm) {
    return set_->bench->with_plant([&](const sim::ArmPlant& p) { return p.arm_state(arm).q_rad; });
  }
  // Runs `cycles` torque callbacks on an arm (the last one MotionFinished).
  static void run_loop(const char* address, int cycles,
                       const std::function<A7(const franka::RobotState&)>& tau) {
    franka::Robot robot(address, franka::RealtimeConfig::kIgnore);
    int n = 0;
    robot.control([&](const franka::RobotState& s, franka::Duration) {
      const franka::Torques t(tau(s));
      return ++n < cycles ? t : franka::MotionFinished(t);
    });
  }

  std::unique_ptr<SimBenchSet> set_;
};

double max_abs_diff(const A7& a, const A7& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < 7; ++k) m = std::fmax(m, std::fabs(a[k] - b[k]));
  return m;
}

TEST(SimBenchFactory, RefusesMissingOrSharedAddressesAndNoHaptic) {
  std::string error;
  RobotDescription r = test_robot();
  r.devices.follower_fci.clear();
  EXPECT_EQ(make_sim_bench(paper_scenario(), r, SimCondition::kHaptic, 1, error), nullptr);
  EXPECT_NE(error.find("devices.follower_fci"), std::string::npos) << error;
  r.devices.follower_fci = kLeader;
  EXPECT_EQ(make_sim_bench(paper_scenario(), r, SimCondition::kHaptic, 1, error), nullptr);
  EXPECT_NE(error.find("one address per arm"), std::string::npos) << error;
  EXPECT_EQ(make_sim_bench(paper_scenario(), test_robot(), SimCondition::kNoHaptic, 1, error),
            nullptr);
  EXPECT_NE(error.find("haptic.enabled = false"), std::string::npos) << error;
}

TEST_F(Bench, ArmsAndTheHandAnswerOnTheRobotFilesAddressesOnly) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  make(paper_scenario());
  EXPECT_THROW(franka::Robot("10.0.9.9", franka::RealtimeConfig::kIgnore),
               franka::NetworkException);
  EXPECT_THROW(franka::Gripper g(kLeader), franka::NetworkException);  // no Hand on the leader
  EXPECT_NO_THROW(franka::Robot(kLeader, franka::RealtimeConfig::kIgnore));
  EXPECT_NO_THROW(franka::Gripper g(kFollower));
}

TEST_F(Bench, AZeroTorqueCallbackKeepsTheFollowerStill) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  make(paper_scenario());
  const A7 q0 = q(sim::Arm::kFra);
  std::uint64_t states = 0;
  franka::RobotMode mode = franka::RobotMode::kOther;
  run_loop(kFollower, 2000, [&](const franka::RobotState& s) {
    ++states;
    mode = s.robot_mode;
    return A7{};  // the robot compensates gravity
  });
  EXPECT_EQ(states, 2000u);
  EXPECT_EQ(mode, franka::RobotMode::kMove);
  EXPECT_LT(max_abs_diff(q(sim::Arm::kFra), q0), 1e-4);
  // The loop ended: the robot holds the arm (kIdle).
  franka::Robot robot(kFollower, franka::RealtimeConfig::kIgnore);
  EXPECT_EQ(robot.readOnce().robot_mode, franka::RobotMode::kIdle);
}

TEST_F(Bench, TheLeaderMovesUnderTheOperatorsHandOnceItsLoopRuns) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  make(paper_scenario());
  const auto flange_x = [&] {
    return set_->bench->with_plant([](const sim::ArmPlant& p) {
      return in_base(p, sim::Arm::kLra, p.flange_pose(sim::Arm::kLra).p).x();
    });
  };
  // Without a loop the person's hand is off the handle and the robot holds the arm.
  const double x_idle = flange_x();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_NEAR(flange_x(), x_idle, 1e-3);
  // In navigation the person pushes the handle forward (eq. 7's dead band and beyond).
  run_loop(kLeader, 1500, [](const franka::RobotState&) { return A7{}; });
  EXPECT_GT(flange_x() - x_idle, 0.05);
}

TEST_F(Bench, AGraspBlocksUntilThePlantsFingersClosedAndAMoveOpensThem) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  make(paper_scenario());
  franka::Gripper gripper(kFollower);
  const franka::GripperState open = gripper.readOnce();
  EXPECT_NEAR(open.width, 2.0 * sim::kFingerOpenTarget_m, 1e-3);
  EXPECT_NEAR(open.max_width, 0.08, 1e-9);
  // Nothing between the fingers: they close all the way, and the grasp reports no object.
  EXPECT_FALSE(gripper.grasp(0.0, 0.1, 20.0));
  const double closed =
      set_->bench->with_plant([](const sim::ArmPlant& p) { return p.gripper_width_m(); });
  EXPECT_LT(closed, 0.005);
  EXPECT_FALSE(gripper.readOnce().is_grasped);
  EXPECT_TRUE(gripper.move(0.079, 0.1));
  EXPECT_GT(gripper.readOnce().width, 0.075);
  EXPECT_FALSE(gripper.move(std::nan(""), 0.1));
}

TEST_F(Bench, TheSensorSourceDeliversScansAndMarkersAtTheirRatesAndOnePoseFix) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  const Scenario sc = at_pregrasp();
  make(sc);
  SimSensorSource& src = *set_->sensors;
  EXPECT_EQ(src.open(), "");
  int scans = 0, markers = 0, fixes = 0;
  for (std::uint64_t f = 0; f < 1000; ++f) {
    app::CycleInput in;
    src.read(f, in);
    scans += in.has_scan ? 1 : 0;
    markers += in.has_marker ? 1 : 0;
    if (in.has_base_pose) {
      ++fixes;
      EXPECT_EQ(f, 0u);
      EXPECT_DOUBLE_EQ(in.base_pose.x_m, sc.start_x_m);
      EXPECT_DOUBLE_EQ(in.base_pose.y_m, sc.start_y_m);
    }
    if (in.has_scan) {
      EXPECT_EQ(f % 143, 0u);
      int returns = 0;
      for (float r : in.scan.range_m) returns += r > 0.0F ? 1 : 0;
      EXPECT_GT(returns, 100);
    }
    if (in.has_marker) {
      EXPECT_EQ(f % 33, 0u);
      EXPECT_EQ(in.marker.marker_id, sc.marker_id);
    }
  }
  EXPECT_EQ(scans, 7);     // frames 0, 143, ..., 858
  EXPECT_EQ(markers, 31);  // frames 0, 33, ..., 990: the object is in view
  EXPECT_EQ(fixes, 1);
  EXPECT_NE(src.describe().find("lidar: simulated"), std::string::npos);
  EXPECT_NE(src.describe().find("camera: simulated"), std::string::npos);
  EXPECT_NE(src.describe().find("base pose: simulated"), std::string::npos);
}

TEST_F(Bench, TheBaseGoesWhereTheCoresOdometryPutsIt) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  const Scenario sc = paper_scenario();
  make(sc);
  const auto fra_base_x = [&] {
    return set_->bench->with_plant(
        [](const sim::ArmPlant& p) { return p.arm_base_pose(sim::Arm::kFra).p.x(); });
  };
  const double x0 = fra_base_x();
  app::CycleOutput out;
  out.telemetry.base = app::BasePose{sc.start_x_m + 1.0, sc.start_y_m, sc.start_yaw_rad};
  set_->sensors->observe(out);
  EXPECT_TRUE(eventually([&] { return std::fabs(fra_base_x() - (x0 + 1.0)) < 1e-6; }));
  EXPECT_TRUE(eventually([&] { return set_->bench->task().steps > 0; }));
  EXPECT_GT(set_->bench->task().clearance_m, 0.0);
  EXPECT_EQ(set_->bench->task().base_collisions, 0u);
  // Odometry that puts the base into the wall behind it: a base collision, no clearance.
  out.telemetry.base = app::BasePose{0.1, sc.start_y_m, 0.0};
  set_->sensors->observe(out);
  EXPECT_TRUE(eventually([&] { return set_->bench->task().base_collisions == 1; }));
  EXPECT_LE(set_->bench->task().clearance_m, 1e-6);
  EXPECT_LE(set_->bench->task().min_clearance_m, 1e-6);
}

TEST_F(Bench, TheTaskIsDoneOnceTheDroppedObjectLiesInTheBinAndNavigationIsShown) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  const Scenario sc = paper_scenario();
  make(sc);
  const sim::SceneConfig c = scene_for(sc, test_robot());
  set_->bench->with_plant_mutable([&](sim::ArmPlant& p) {
    // The base is at the start pose, heading along +x.
    p.set_object_position(sc.start_x_m + c.bin_x_m, sc.start_y_m + c.bin_y_m,
                          c.base_deck_height_m + 0.3);
  });
  SimOperatorStation& station = *set_->station;
  app::CycleOutput out;
  out.telemetry.mode = 0;  // navigation, but nothing was dropped yet
  station.show(out);
  EXPECT_TRUE(eventually([&] { return set_->bench->task().object_in_bin; }));
  EXPECT_FALSE(set_->bench->task().completed);
  out.telemetry.mode = 3;  // DROP
  station.show(out);
  EXPECT_TRUE(eventually([&] { return set_->bench->task().dropped; }));
  EXPECT_FALSE(set_->bench->task().completed);
  out.telemetry.mode = 0;  // back in navigation
  station.show(out);
  EXPECT_TRUE(eventually([&] { return set_->bench->task().completed; }));
  EXPECT_EQ(set_->bench->task().arm_collisions, 0u);
}

// The station: the operator model, shown manipulation, brings the follower's TCP above the
// object and down to it through the leader (here the follower mirrors the leader's joints, as
// the core's manipulation law does at rest) and presses `g`; the key reaches keys() once.
TEST_F(Bench, TheOperatorsGraspKeyReachesTheStation) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  make(at_pregrasp());
  SimOperatorStation& station = *set_->station;
  EXPECT_EQ(station.keys(0), 0);
  app::CycleOutput out;
  out.telemetry.mode = kModeManip;
  station.show(out);
  std::mutex mu;
  A7 q_leader = q(sim::Arm::kLra);
  std::atomic<bool> done{false};
  std::thread follower([&] {
    franka::Robot robot(kFollower, franka::RealtimeConfig::kIgnore);
    robot.control(
        [&](const franka::RobotState& s, franka::Duration) {
          constexpr A7 kp = {600, 600, 600, 600, 250, 150, 50};
          constexpr A7 kd = {50, 50, 50, 20, 20, 20, 10};
          A7 target;
          {
            std::lock_guard<std::mutex> lock(mu);
            target = q_leader;
          }
          A7 tau{};
          for (std::size_t k = 0; k < 7; ++k) {
            tau[k] = kp[k] * (target[k] - s.q[k]) - kd[k] * s.dq[k];
          }
          const franka::Torques t(tau);
          return done.load() ? franka::MotionFinished(t) : t;
        },
        false, franka::kMaxCutoffFrequency);
  });
  std::uint8_t keys = 0;
  std::thread leader([&] {
    franka::Robot robot(kLeader, franka::RealtimeConfig::kIgnore);
    robot.control([&](const franka::RobotState& s, franka::Duration) {
      {
        std::lock_guard<std::mutex> lock(mu);
        q_leader = s.q;
      }
      A7 tau{};
      for (std::size_t k = 0; k < 7; ++k) tau[k] = -2.0 * s.dq[k];
      const franka::Torques t(tau);
      return done.load() ? franka::MotionFinished(t) : t;
    });
  });
  const bool pressed = eventually([&] {
    keys |= station.keys(1);
    return keys != 0;
  });
  done.store(true);
  follower.join();
  leader.join();
  EXPECT_TRUE(pressed);
  EXPECT_EQ(keys, 0x1);           // `g`
  EXPECT_EQ(station.keys(2), 0);  // each press once
}

}  // namespace
}  // namespace harmoni::hal
