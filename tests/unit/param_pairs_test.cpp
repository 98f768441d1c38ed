// Parameters that only make sense together (kParamPairRules): every batch and every
// persisted-parameter load is checked on the values it would leave, all or none, with a reason.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/core/params.hpp"
#include "hal/common/init_frames.hpp"

namespace harmoni {
namespace {

using core::ParamAssignment;
using core::ParamId;
using core::ParamStatus;

ParamAssignment set_f(ParamId id, double v) {
  return {static_cast<std::uint16_t>(id), {core::ParamType::Float, v}};
}

std::string reason(const core::ParamResult& r) {
  char buf[256];
  return core::format_param_result(r, buf, sizeof buf);
}

TEST(ParamPairs, DefaultsSatisfyEveryRuleAndEachParameterIsInAtMostOne) {
  const core::ParamStore s;
  EXPECT_TRUE(s.check_together(nullptr, 0).ok());
  std::set<ParamId> seen;
  for (const auto& rule : core::kParamPairRules) {
    EXPECT_TRUE(seen.insert(rule.lo).second);
    EXPECT_TRUE(seen.insert(rule.hi).second);
    const double lo = s.get(rule.lo);
    const double hi = s.get(rule.hi);
    EXPECT_TRUE(rule.strict ? lo < hi : lo <= hi)
        << core::find_param(static_cast<std::uint16_t>(rule.lo))->name;
  }
}

TEST(ParamPairs, GraspMinAboveGraspMaxIsRefusedWithTheReasonAndNothingChanges) {
  core::ParamStore s;
  const ParamAssignment batch[] = {set_f(ParamId::kArmFraKdWrist, 3.0),
                                   set_f(ParamId::kModesGraspMin, 0.6)};
  const core::ParamResult r = s.apply_batch(batch, 2, false);
  EXPECT_EQ(r.status, ParamStatus::kInconsistent);
  EXPECT_EQ(r.index, 1u);
  EXPECT_EQ(reason(r),
            "modes.grasp_min_distance = 0.6 is too large: modes.grasp_min_distance must be at most "
            "modes.grasp_max_distance (the nearest graspable distance cannot be beyond the "
            "farthest)");
  EXPECT_EQ(s.get(ParamId::kArmFraKdWrist), 10.0);  // all or none
  EXPECT_EQ(s.get(ParamId::kModesGraspMin), 0.20);
  EXPECT_EQ(s.change_count(), 0u);
}

TEST(ParamPairs, GraspMaxBelowGraspMinNamesTheMaximum) {
  core::ParamStore s;
  const ParamAssignment a = set_f(ParamId::kModesGraspMax, 0.1);
  const core::ParamResult r = s.apply_batch(&a, 1, false);
  EXPECT_EQ(r.status, ParamStatus::kInconsistent);
  EXPECT_EQ(r.id, static_cast<std::uint16_t>(ParamId::kModesGraspMax));
  EXPECT_NE(reason(r).find("modes.grasp_max_distance = 0.1 is too small"), std::string::npos)
      << reason(r);
}

TEST(ParamPairs, BothOfAPairMovedTogetherInOneBatchAreAccepted) {
  core::ParamStore s;
  const ParamAssignment batch[] = {set_f(ParamId::kModesGraspMin, 0.6),
                                   set_f(ParamId::kModesGraspMax, 0.9)};
  EXPECT_TRUE(s.apply_batch(batch, 2, false).ok());
  EXPECT_EQ(s.get(ParamId::kModesGraspMin), 0.6);
  EXPECT_EQ(s.get(ParamId::kModesGraspMax), 0.9);
}

TEST(ParamPairs, LidarMarkRangeBeyondClearRangeIsRefused) {
  core::ParamStore s;
  const ParamAssignment a = set_f(ParamId::kNavLidarMarkRange, 8.0);
  const core::ParamResult r = s.apply_batch(&a, 1, true);  // both live: moving is no excuse
  EXPECT_EQ(r.status, ParamStatus::kInconsistent);
  EXPECT_NE(reason(r).find("nav.lidar.clear_range"), std::string::npos) << reason(r);
  EXPECT_EQ(s.get(ParamId::kNavLidarMarkRange), 5.0);
  const ParamAssignment equal = set_f(ParamId::kNavLidarMarkRange, 6.0);  // <=: equal is fine
  EXPECT_TRUE(s.apply_batch(&equal, 1, true).ok());
}

TEST(ParamPairs, StrictRulesRefuseEqualValues) {
  core::ParamStore s;
  const ParamAssignment vb[] = {set_f(ParamId::kNavMapVbInner, 0.2),
                                set_f(ParamId::kNavMapVbOuter, 0.2)};
  EXPECT_EQ(s.apply_batch(vb, 2, false).status, ParamStatus::kInconsistent);
  const ParamAssignment range[] = {set_f(ParamId::kNavLidarMinRange, 2.0),
                                   set_f(ParamId::kNavLidarMaxRange, 1.5)};
  EXPECT_EQ(s.apply_batch(range, 2, false).status, ParamStatus::kInconsistent);
  const ParamAssignment rear = set_f(ParamId::kNavFootprintRear, 1.0);
  const ParamAssignment len = set_f(ParamId::kNavFootprintLength, 1.0);
  const ParamAssignment fp[] = {rear, len};
  EXPECT_EQ(s.apply_batch(fp, 2, false).status, ParamStatus::kInconsistent);
  const ParamAssignment steer = set_f(ParamId::kBaseMaxInnerSteer, 0.3);  // below central 0.461
  EXPECT_EQ(s.apply_batch(&steer, 1, false).status, ParamStatus::kInconsistent);
}

TEST(ParamPairs, PersistedLoadThatLeavesAPairOutOfOrderIsRefusedWithTheReason) {
  const std::vector<ParamAssignment> bad = {set_f(ParamId::kNavLidarClearRange, 3.0)};
  const std::string why = hal::check_init_params(bad);
  EXPECT_NE(why.find("nav.lidar.clear_range = 3 is too small"), std::string::npos) << why;
  auto ctl = std::make_unique<app::Controller>();
  auto in = std::make_unique<app::CycleInput>();
  auto out = std::make_unique<app::CycleOutput>();
  EXPECT_EQ(hal::commit_init_params(*ctl, *in, *out, bad, 0, nullptr), why);
  EXPECT_EQ(ctl->params().get(ParamId::kNavLidarClearRange), 6.0);
}

TEST(ParamPairs, PersistedLoadKeepsAPairInOneBatchEvenAtTheBatchBoundary) {
  // Fifteen live changes, then the grasp pair: apart, grasp_min = 0.9 would be refused against
  // the default grasp_max = 0.45 in the first batch.
  std::vector<ParamAssignment> values;
  const ParamId live[] = {
      ParamId::kArmFraKdWrist,    ParamId::kArmFraKdShoulder, ParamId::kArmFraKpWrist,
      ParamId::kArmFraKpShoulder, ParamId::kArmWsKTrans,      ParamId::kArmWsKRot,
      ParamId::kArmWsKHome,       ParamId::kArmWsDTrans,      ParamId::kArmWsDRot,
      ParamId::kArmAlignK,        ParamId::kArmAlignD,        ParamId::kArmLockK,
      ParamId::kArmLockD,         ParamId::kHapticKx,         ParamId::kHapticKyaw};
  for (const ParamId id : live) values.push_back(set_f(id, 1.0));
  values.push_back(set_f(ParamId::kModesGraspMin, 0.9));
  values.push_back(set_f(ParamId::kModesGraspMax, 1.2));
  for (const ParamAssignment& a : values) {
    ASSERT_TRUE(core::find_param(a.id)->live) << core::find_param(a.id)->name;
  }
  EXPECT_EQ(hal::check_init_params(values), "");
  auto ctl = std::make_unique<app::Controller>();
  auto in = std::make_unique<app::CycleInput>();
  auto out = std::make_unique<app::CycleOutput>();
  std::size_t changed = 0;
  EXPECT_EQ(hal::commit_init_params(*ctl, *in, *out, values, 0, nullptr, &changed), "");
  EXPECT_EQ(changed, values.size());
  EXPECT_EQ(ctl->params().get(ParamId::kModesGraspMin), 0.9);
  EXPECT_EQ(ctl->params().get(ParamId::kModesGraspMax), 1.2);
}

}  // namespace
}  // namespace harmoni
