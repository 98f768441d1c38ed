#include "firmware/arm/haptic_laws.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware/modes/haptic_cue.hpp"
#include "firmware/modes/nav_mapping.hpp"
#include "firmware/modes/poses.hpp"
#include "generated/panda_kinematics.hpp"

namespace harmoni::arm {
namespace {

Mat67 some_jacobian() {
  Mat67 J;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 7; ++c) J(r, c) = 0.1 * (r + 1) - 0.05 * c + (r == c ? 0.5 : 0.0);
  }
  return J;
}

TEST(PoseError, TranslationAndRotationVector) {
  Pose ref;
  ref.p_m = {0.3, 0.0, 0.5};
  Pose x = ref;
  x.p_m.y() += 0.02;
  x.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Vec6 e = pose_error(x, ref);
  EXPECT_NEAR(e[0], 0.0, 1e-15);
  EXPECT_NEAR(e[1], 0.02, 1e-15);
  EXPECT_NEAR(e[3], 0.1, 1e-12);
  EXPECT_NEAR(e[4], 0.0, 1e-12);
  EXPECT_NEAR(e[5], 0.0, 1e-12);
}

TEST(WorkspaceTorque, StiffInYFreeInX) {
  const Mat67 J = some_jacobian();
  Pose home;
  Pose x = home;
  x.p_m = {0.1, 0.02, 0.0};  // 0.1 m along x (free), 0.02 m along y (stiff)
  Vec6 K;
  K << 0, 1000, 1000, 30, 30, 0;
  const Vec6 D = Vec6::Zero();
  const Vec7 tau = workspace_torque(J, x, home, Vec7::Zero(), K, D);
  Vec6 F_expected = Vec6::Zero();
  F_expected[1] = -1000 * 0.02;  // -20 N along y, nothing along x
  const Vec7 tau_expected = J.transpose() * F_expected;
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(tau[i], tau_expected[i], 1e-12);
}

TEST(WorkspaceTorque, FreeAboutGammaStiffInRoll) {
  const Mat67 J = some_jacobian();
  Pose home;
  Vec6 K;
  K << 0, 1000, 1000, 30, 30, 0;
  Pose yawed = home;
  yawed.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(workspace_torque(J, yawed, home, Vec7::Zero(), K, Vec6::Zero()).norm(), 0.0, 1e-12);
  Pose rolled = home;
  rolled.R = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Vec7 tau = workspace_torque(J, rolled, home, Vec7::Zero(), K, Vec6::Zero());
  Vec6 F = Vec6::Zero();
  F[3] = -30 * 0.1;
  const Vec7 expect = J.transpose() * F;
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(tau[i], expect[i], 1e-12);
}

TEST(WorkspaceTorque, DampingOpposesFlangeVelocity) {
  const Mat67 J = some_jacobian();
  Pose home;
  Vec7 dq = Vec7::Zero();
  dq[0] = 0.1;
  Vec6 D = Vec6::Constant(10.0);
  const Vec7 tau = workspace_torque(J, home, home, dq, Vec6::Zero(), D);
  // Power delivered by the damping is negative: dqᵀ·τ = −vᵀ D v < 0.
  EXPECT_LT(dq.dot(tau), 0.0);
}

TEST(MirrorTorque, Eq2WithDampingOpposingVelocity) {
  const Vec7 q_lra = (Vec7() << 0.1, 0, 0, 0, 0, 0, 0).finished();
  const Vec7 q_fra = Vec7::Zero();
  const Vec7 dq_fra = (Vec7() << 0, 0.2, 0, 0, 0, 0, 0).finished();
  const Vec7 Kp = Vec7::Constant(600);
  const Vec7 Kd = Vec7::Constant(50);
  const Vec7 tau = mirror_torque(q_lra, q_fra, dq_fra, Kp, Kd);
  EXPECT_DOUBLE_EQ(tau[0], 60.0);
  EXPECT_DOUBLE_EQ(tau[1], -10.0);  // the paper's +Kd would give +10
}

TEST(FollowerErrorWrench, ReflectsTheFollowerLagging) {
  Pose lra;
  lra.p_m = {0.4, 0, 0.4};
  Pose fra = lra;
  fra.p_m.x() -= 0.01;  // follower 1 cm behind
  const Vec6 K = Vec6::Constant(500);
  const Vec6 F = follower_error_wrench(fra, lra, K);
  EXPECT_NEAR(F[0], -5.0, 1e-12);  // the operator feels it pulling back
}

TEST(JointImpedance, SpringAndDamper) {
  const Vec7 tau = joint_impedance(Vec7::Zero(), Vec7::Constant(0.1), Vec7::Constant(0.2),
                                   Vec7::Zero(), Vec7::Constant(100), Vec7::Constant(10));
  EXPECT_DOUBLE_EQ(tau[3], 100 * 0.2 - 10 * 0.1);
}

TEST(JointLimitRepulsion, PushesAwayOnlyInsideTheMargin) {
  const Vec7 q_min = Vec7::Constant(-1.0);
  const Vec7 q_max = Vec7::Constant(1.0);
  Vec7 q = Vec7::Zero();
  q[0] = -0.95;  // 0.05 inside a 0.1 margin of the lower limit
  q[1] = 0.98;   // 0.02 from the upper limit
  q[2] = 1.2;    // past the limit: full push
  const Vec7 tau = joint_limit_repulsion(q, q_min, q_max, 0.1, 50.0);
  EXPECT_NEAR(tau[0], 50 * 0.05, 1e-12);
  EXPECT_NEAR(tau[1], -50 * 0.08, 1e-12);
  EXPECT_NEAR(tau[2], -50 * 0.1, 1e-12);
  EXPECT_EQ(tau[3], 0.0);
}

// The leader's home flange orientation and Jacobian, from the generated kinematics.
struct Leader {
  Pose flange;
  Mat67 J;
  explicit Leader(const Vec7& q) {
    gen::panda::Pose p;
    gen::panda::pose_jacobian_flange(q, p, J);
    flange.p_m = p.p;
    flange.R = p.R;
  }
};

// eq. 8's γ is about the flange's own z, which points down at home: joint 7 (whose axis is the
// flange z) turns it by +δ, a turn of the whole arm about the base +z (left, seen from above)
// by -δ.
TEST(FlangeTwist, IsTheRotationAboutTheFlangesOwnZ) {
  const Vec7 home = to_vec7(modes::kLraHome_rad);
  const Leader h(home);
  EXPECT_NEAR(h.flange.R.col(2).z(), -1.0, 1e-9) << "the flange z points down at home";
  Vec7 q = home;
  q[6] += 0.3;
  EXPECT_NEAR(flange_twist_rad(Leader(q).flange.R, h.flange.R), 0.3, 1e-9);
  q = home;
  q[0] += 0.3;
  EXPECT_NEAR(flange_twist_rad(Leader(q).flange.R, h.flange.R), -0.3, 1e-9);
  const Eigen::Matrix3d left = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) * h.flange.R;
  EXPECT_NEAR(flange_twist_rad(left, h.flange.R), -0.2, 1e-9);
  EXPECT_EQ(flange_twist_rad(h.flange.R, h.flange.R), 0.0);
}

TEST(FlangeZMoment, IsAMomentAlongTheFlangeZInTheBaseFrame) {
  const Leader h(to_vec7(modes::kLraHome_rad));
  const Vec6 w = flange_z_moment(h.flange.R, 2.0);
  EXPECT_EQ(w.head<3>().norm(), 0.0);
  EXPECT_NEAR(w[5], -2.0, 1e-9);  // the flange z is the base -z at home
  // Joint 7's axis is the flange z: the whole moment lands on it.
  const Vec7 tau = h.J.transpose() * w;
  EXPECT_NEAR(tau[6], 2.0, 1e-9);
}

// eq. 1 term by term, for both values of φ.
TEST(LeaderTorque, Eq1ComposesTheTermsWithPhi) {
  const Mat67 J = some_jacobian();
  LeaderTerms t;
  for (int i = 0; i < 7; ++i) {
    t.tau_ns[i] = 0.01 * i;
    t.tau_T[i] = -0.2 * i + 0.1;
  }
  t.F_fra << 1, 2, 3, 0.1, 0.2, 0.3;
  t.F_fmr << 5, 0, 0, 0, 0, -0.5;
  const Vec7 nav = leader_torque(J, 0.0, t);
  const Vec7 manip = leader_torque(J, 1.0, t);
  const Vec7 nav_expected = t.tau_ns + t.tau_T + J.transpose() * t.F_fmr;
  const Vec7 manip_expected = t.tau_ns + J.transpose() * t.F_fra;
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(nav[i], nav_expected[i], 1e-12);
    EXPECT_NEAR(manip[i], manip_expected[i], 1e-12);
  }
}

// eq. 9 through eq. 1 and back through eq. 8: the cue's moment, applied to the leader, moves it
// (along the torque, a compliant arm's first response) so that the base turns towards the
// reference: left for a reference to the left, right for one to the right.
TEST(LeaderTorque, TheTurnCuePullsTheLeaderTheWayTheBaseShouldTurn) {
  const Vec7 home = to_vec7(modes::kLraHome_rad);
  const Leader h(home);
  for (const double side : {1.0, -1.0}) {
    modes::Pose2 base;
    modes::Pose2 target;
    target.x_m = 0.5;
    target.y_m = 0.2 * side;
    target.yaw_rad = 0.3 * side;  // side > 0: the reference lies to the left
    const modes::HapticCue cue = modes::compute_haptic_cue(base, target, true, {});
    LeaderTerms t;
    t.F_fmr = flange_z_moment(h.flange.R, cue.M_z_Nm);
    const Vec7 tau = leader_torque(h.J, 0.0, t);
    const Vec7 q = home + 0.05 * tau / tau.norm();
    const double gamma = flange_twist_rad(Leader(q).flange.R, h.flange.R);
    modes::NavMapping map;
    const modes::NavCommand c = map.update(0.2, gamma, false, modes::NavMappingConfig{});
    EXPECT_GT(side * c.v_gamma_radps, 0.0) << "side " << side << " gamma " << gamma;
  }
}

}  // namespace
}  // namespace harmoni::arm
