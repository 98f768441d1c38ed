// The simulated operator (hal/sim/operator_model): the conditions of one seed share the motor
// noise, and the person twists the leader the way they want the base to turn.
#include "hal/sim/operator_model.hpp"

#include <gtest/gtest.h>

namespace harmoni::hal {
namespace {

// At the start of the paper route, in navigation, the leader at home (flange z down).
OperatorView start_view(const Scenario& sc) {
  OperatorView v;
  v.mode = 0;
  v.base_x_m = sc.start_x_m;
  v.base_y_m = sc.start_y_m;
  v.base_yaw_rad = sc.start_yaw_rad;
  v.home_p = v.lra_p = Eigen::Vector3d(0.307, 0.0, 0.59);
  Eigen::Matrix3d R;
  R << 0.7071067811865476, -0.7071067811865476, 0, -0.7071067811865476, -0.7071067811865476, 0, 0,
      0, -1;  // Franka's ready pose
  v.home_R = v.lra_R = R;
  return v;
}

TEST(OperatorModel, DistractionDrawsFromItsOwnStreamSoTheMotorNoiseIsShared) {
  const Scenario sc = paper_scenario();
  OperatorConfig plain;
  OperatorConfig distracted;
  distracted.distraction = true;
  distracted.distraction_rate_per_s = 1.0;  // often, so that many blanks fall in the window
  OperatorModel a(sc, plain, 1);
  OperatorModel b(sc, distracted, 1);
  OperatorModel other_seed(sc, plain, 2);
  const OperatorView v = start_view(sc);
  bool differs_from_other_seed = false;
  for (int f = 0; f < 20000; ++f) {
    const OperatorAction aa = a.act(v);
    const OperatorAction ab = b.act(v);
    other_seed.act(v);
    ASSERT_EQ(a.motor_noise(), b.motor_noise()) << "frame " << f;
    EXPECT_FALSE(aa.view_blank);
    (void)ab;
    differs_from_other_seed =
        differs_from_other_seed || a.motor_noise() != other_seed.motor_noise();
  }
  EXPECT_GT(b.blanks(), 5u);
  EXPECT_EQ(a.blanks(), 0u);
  EXPECT_NE(a.motor_noise(), 0.0);
  EXPECT_TRUE(differs_from_other_seed);
}

// To turn left (the route bends left of the base's heading) the person twists the handle
// counter-clockwise seen from above: the hand's moment about the LRA base +z is positive.
TEST(OperatorModel, TwistsTheLeaderLeftToTurnLeft) {
  for (const double side : {1.0, -1.0}) {
    Scenario sc = paper_scenario();
    sc.operator_delay_s = 0.0;
    sc.operator_noise = 0.0;
    sc.operator_path = {{sc.start_x_m, sc.start_y_m},
                        {sc.start_x_m + 1.0, sc.start_y_m + side * 1.0},
                        {sc.start_x_m + 2.0, sc.start_y_m + side * 2.0}};
    OperatorModel op(sc, OperatorConfig{}, 1);
    const OperatorAction act = op.act(start_view(sc));
    EXPECT_GT(act.wrench[0], 0.0) << "pushes forward";
    EXPECT_GT(side * act.wrench[5], 0.1) << "side " << side;
  }
}

// A distracted person does not reach on blindly: the reach goal waits through the blank, so
// the hand does not lunge to catch up when they look again.
TEST(OperatorModel, ReachWaitsThroughABlankAndDoesNotLungeAfterIt) {
  const Scenario sc = paper_scenario();
  OperatorConfig cfg;
  cfg.distraction = true;
  cfg.distraction_rate_per_s = 2.0;
  OperatorModel op(sc, cfg, 3);
  OperatorView v = start_view(sc);
  v.mode = 2;  // manipulation: bring the follower's TCP to an object 30 cm away
  v.fra_tcp = Eigen::Vector3d(0.3, 0.0, 0.4);
  v.object = Eigen::Vector3d(0.6, 0.0, 0.1);
  double before_blank_N = -1.0;
  bool was_blank = false;
  int checked = 0;
  for (int f = 0; f < 20000 && checked < 3; ++f) {
    const OperatorAction a = op.act(v);  // the leader held where it is
    const double force_N = a.wrench.head<3>().norm();
    if (!a.view_blank && was_blank) {
      EXPECT_NEAR(force_N, before_blank_N, 0.5) << "frame " << f;
      ++checked;
    }
    if (!a.view_blank) before_blank_N = force_N;
    was_blank = a.view_blank;
  }
  EXPECT_EQ(checked, 3);
}

// At the end of their route, when the switch to arm mode does not come (the object sits a little
// to the side of the arm), the person waits, then creeps towards the object turning the arm to
// face it; with the object already close they do not.
TEST(OperatorModel, CreepsTowardsTheObjectWhenTheSwitchDoesNotCome) {
  for (const double side : {1.0, -1.0}) {
    Scenario sc = paper_scenario();
    sc.operator_delay_s = 0.0;
    sc.operator_noise = 0.0;
    sc.operator_path = {{sc.start_x_m, sc.start_y_m}, {sc.start_x_m + 0.05, sc.start_y_m}};
    const OperatorConfig cfg;
    OperatorModel op(sc, cfg, 1);
    OperatorView v = start_view(sc);
    v.object = Eigen::Vector3d(0.42, side * 0.16, 0.07);  // in the FRA base frame
    OperatorAction act = op.act(v);
    EXPECT_TRUE(op.finished_route());
    for (std::uint32_t f = 1; f + 1 < cfg.creep_after_frames; ++f) act = op.act(v);
    EXPECT_EQ(act.wrench[0], 0.0) << "waits at the route's end first";
    for (int f = 0; f < 10; ++f) act = op.act(v);
    EXPECT_GT(act.wrench[0], 0.0) << "then pushes forward";
    EXPECT_GT(side * act.wrench[5], 0.0) << "and twists towards the object, side " << side;

    OperatorModel close(sc, cfg, 1);
    v.object = Eigen::Vector3d(0.24, side * 0.16, 0.07);
    for (std::uint32_t f = 0; f < cfg.creep_after_frames + 10; ++f) act = close.act(v);
    EXPECT_EQ(act.wrench[0], 0.0) << "the object is close enough: no creeping";
  }
}

}  // namespace
}  // namespace harmoni::hal
