#include "firmware/modes/mode_machine.hpp"

#include <gtest/gtest.h>

namespace harmoni::modes {
namespace {

struct Rig {
  ModeMachine m;
  ModeConfig cfg;
  ModeInputs in;
  Transition step() { return m.step(in, cfg); }
  void see_marker(std::uint32_t id, double ahead_m) {
    in.marker_fresh = true;
    in.marker_id = id;
    in.object_ahead_m = ahead_m;
  }
  void to_align() {
    see_marker(7, 0.3);
    for (std::uint32_t i = 0; i < cfg.detections_needed; ++i) step();
    in.marker_fresh = false;
  }
};

TEST(ModeMachine, StartsInNavigationWithPhiZero) {
  Rig r;
  EXPECT_EQ(r.m.mode(), Mode::Nav);
  EXPECT_EQ(r.m.phi(), 0.0);
}

TEST(ModeMachine, SwitchesToAlignAfterNConsecutiveDetectionsInReach) {
  Rig r;
  r.see_marker(7, 0.3);
  for (std::uint32_t i = 0; i + 1 < r.cfg.detections_needed; ++i) {
    EXPECT_FALSE(r.step().happened());
  }
  const Transition t = r.step();
  EXPECT_EQ(t.from, Mode::Nav);
  EXPECT_EQ(t.to, Mode::Align);
  EXPECT_EQ(t.reason, TransitionReason::kObjectGraspable);
  EXPECT_EQ(r.m.mode(), Mode::Align);
}

TEST(ModeMachine, WrongMarkerIdNeverSwitches) {
  Rig r;
  r.see_marker(8, 0.3);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(r.step().happened());
  EXPECT_EQ(r.m.mode(), Mode::Nav);
  EXPECT_EQ(r.m.detections(), 0u);
}

TEST(ModeMachine, WrongIdInTheMiddleRestartsTheCount) {
  Rig r;
  r.see_marker(7, 0.3);
  for (std::uint32_t i = 0; i + 1 < r.cfg.detections_needed; ++i) r.step();
  r.see_marker(3, 0.3);
  r.step();
  r.see_marker(7, 0.3);
  EXPECT_FALSE(r.step().happened());
  EXPECT_EQ(r.m.detections(), 1u);
}

TEST(ModeMachine, ObjectOutOfReachDoesNotSwitch) {
  Rig r;
  for (double d : {0.10, 0.19, 0.46, 1.0}) {
    r.see_marker(7, d);
    for (int i = 0; i < 20; ++i) EXPECT_FALSE(r.step().happened()) << d;
  }
  r.see_marker(7, 0.3);
  r.in.object_lateral_m = 0.5;
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(r.step().happened());
}

TEST(ModeMachine, LongGapBetweenDetectionsRestartsTheCount) {
  Rig r;
  r.see_marker(7, 0.3);
  r.step();
  r.step();
  r.in.marker_fresh = false;
  for (std::uint32_t i = 0; i <= r.cfg.detection_gap_frames; ++i) r.step();
  EXPECT_EQ(r.m.detections(), 0u);
}

TEST(ModeMachine, AlignToManipOnlyWhenCloseAndStill) {
  Rig r;
  r.to_align();
  ASSERT_EQ(r.m.mode(), Mode::Align);
  r.in.q_fra = {0.1, 0.2, 0.3, -1.5, 0.0, 1.6, 0.7};
  r.in.q_lra = r.in.q_fra;
  r.in.q_lra[3] += 0.1;  // too far
  EXPECT_FALSE(r.step().happened());
  r.in.q_lra = r.in.q_fra;
  r.in.dq_lra[0] = 0.2;  // close but moving
  EXPECT_FALSE(r.step().happened());
  r.in.dq_lra[0] = 0.0;
  const Transition t = r.step();
  EXPECT_EQ(t.to, Mode::Manip);
  EXPECT_EQ(t.reason, TransitionReason::kAligned);
  EXPECT_EQ(r.m.phi(), 1.0);
}

TEST(ModeMachine, FullCycleBackToNavigation) {
  Rig r;
  r.to_align();
  r.step();  // aligned at q = 0
  ASSERT_EQ(r.m.mode(), Mode::Manip);
  EXPECT_FALSE(r.step().happened());
  r.in.key_drop = true;
  EXPECT_EQ(r.step().reason, TransitionReason::kDropKey);
  r.in.key_drop = false;
  EXPECT_EQ(r.m.mode(), Mode::Drop);
  EXPECT_EQ(r.m.phi(), 1.0);
  EXPECT_FALSE(r.step().happened());
  r.in.drop_done = true;
  EXPECT_EQ(r.step().reason, TransitionReason::kDropDone);
  EXPECT_EQ(r.m.mode(), Mode::Return);
  EXPECT_EQ(r.m.phi(), 0.0);
  r.in.q_lra_home = {0, 0, 0, -2.0, 0, 2.0, 0.8};  // leader not yet home
  EXPECT_FALSE(r.step().happened());
  r.in.q_lra = r.in.q_lra_home;
  EXPECT_EQ(r.step().reason, TransitionReason::kLeaderHome);
  EXPECT_EQ(r.m.mode(), Mode::Nav);
}

TEST(ModeMachine, DropKeyOutsideManipulationIsIgnored) {
  Rig r;
  r.in.key_drop = true;
  EXPECT_FALSE(r.step().happened());
  EXPECT_EQ(r.m.mode(), Mode::Nav);
}

// The maintenance switch takes the automatic switch's way: to manipulation through ALIGN, to
// navigation through RETURN, each finished by the usual condition. (It used to jump straight
// into MANIP or NAV.)
TEST(ModeMachine, ForcedManipulationGoesThroughAlign) {
  Rig r;
  r.in.q_fra[0] = 0.5;  // the leader is not where the follower is
  r.in.force = ForceRequest::kManip;
  Transition t = r.step();
  EXPECT_EQ(t.reason, TransitionReason::kForcedManip);
  EXPECT_EQ(t.from, Mode::Nav);
  EXPECT_EQ(t.to, Mode::Align);
  EXPECT_STREQ(reason_name(t.reason), "maintenance switch to manipulation");
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(r.step().happened());  // request held: one switch
  EXPECT_EQ(r.m.mode(), Mode::Align);
  r.in.force = ForceRequest::kNone;
  r.in.q_lra = r.in.q_fra;  // aligned and still
  t = r.step();
  EXPECT_EQ(t.reason, TransitionReason::kAligned);
  EXPECT_EQ(r.m.mode(), Mode::Manip);
  r.in.force = ForceRequest::kManip;
  EXPECT_FALSE(r.step().happened());  // already there
}

TEST(ModeMachine, ForcedNavigationGoesThroughReturn) {
  Rig r;
  r.to_align();
  r.step();  // aligned (all joints zero): MANIP
  ASSERT_EQ(r.m.mode(), Mode::Manip);
  r.in.q_lra[3] = -1.0;  // away from home
  r.in.force = ForceRequest::kNav;
  Transition t = r.step();
  EXPECT_EQ(t.reason, TransitionReason::kForcedNav);
  EXPECT_EQ(t.from, Mode::Manip);
  EXPECT_EQ(t.to, Mode::Return);
  EXPECT_STREQ(reason_name(t.reason), "maintenance switch to navigation");
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(r.step().happened());
  EXPECT_EQ(r.m.mode(), Mode::Return);
  r.in.force = ForceRequest::kNone;
  r.in.q_lra = r.in.q_lra_home;
  t = r.step();
  EXPECT_EQ(t.reason, TransitionReason::kLeaderHome);
  EXPECT_EQ(r.m.mode(), Mode::Nav);
  r.in.force = ForceRequest::kNav;
  EXPECT_FALSE(r.step().happened());  // already there
}

TEST(ModeMachine, ForcedSwitchFromEveryOtherModeTakesTheSameWay) {
  Rig r;
  r.to_align();
  ASSERT_EQ(r.m.mode(), Mode::Align);
  r.in.q_fra[0] = 0.5;  // not aligned: ALIGN would not finish by itself
  r.in.force = ForceRequest::kNav;
  EXPECT_EQ(r.step().to, Mode::Return);  // ALIGN -> RETURN
  r.in.q_lra[0] = 0.3;                   // not home
  r.in.force = ForceRequest::kManip;
  EXPECT_EQ(r.step().to, Mode::Align);  // RETURN -> ALIGN
  r.in.force = ForceRequest::kNone;
  r.in.q_lra = r.in.q_fra;
  r.step();
  r.in.key_drop = true;
  r.step();
  r.in.key_drop = false;
  ASSERT_EQ(r.m.mode(), Mode::Drop);
  r.in.force = ForceRequest::kManip;
  EXPECT_EQ(r.step().to, Mode::Align);  // DROP -> ALIGN
  r.in.force = ForceRequest::kNone;
  r.step();  // aligned: MANIP
  r.in.key_drop = true;
  r.step();
  ASSERT_EQ(r.m.mode(), Mode::Drop);
  r.in.key_drop = false;
  r.in.force = ForceRequest::kNav;
  EXPECT_EQ(r.step().to, Mode::Return);  // DROP -> RETURN
}

}  // namespace
}  // namespace harmoni::modes
