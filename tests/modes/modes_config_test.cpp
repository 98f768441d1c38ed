// The modes' configurations come from the parameter table and nowhere else: the struct defaults
// are the table's, every field follows its parameter, and each parameter that used to be a
// constant in the code changes the behaviour it names.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "firmware/arm/damped_pinv.hpp"
#include "firmware/modes/haptic_cue.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "firmware/modes/nav_mapping.hpp"

namespace harmoni::modes {
namespace {

using core::ParamId;

// Sets `id` to a value inside its range that is not its default (the midpoint of the longer
// side, rounded for integers), and returns that value.
double set_off_default(core::ParamStore& p, ParamId id) {
  const core::ParamDef* d = core::find_param(static_cast<std::uint16_t>(id));
  EXPECT_NE(d, nullptr);
  double v = (d->max - d->def > d->def - d->min) ? (d->def + d->max) / 2 : (d->def + d->min) / 2;
  if (d->type != core::ParamType::Float)
    v = d->type == core::ParamType::Bool ? 1.0 - d->def : double(long(v));
  // A parameter of a pair rule (kParamPairRules) moved alone must stay on its side of its
  // partner: the other side of its default, then.
  const core::ParamAssignment first{static_cast<std::uint16_t>(id), {d->type, v}};
  if (d->type == core::ParamType::Float &&
      core::ParamStore{}.check_together(&first, 1).status == core::ParamStatus::kInconsistent) {
    v = v > d->def ? (d->def + d->min) / 2 : (d->def + d->max) / 2;
  }
  const core::ParamAssignment a{static_cast<std::uint16_t>(id), {d->type, v}};
  EXPECT_TRUE(p.apply_batch(&a, 1, false).ok()) << d->name;
  EXPECT_NE(v, d->def) << d->name;
  return v;
}

// One row per config field: its parameter, and how to read the field as a double.
template <typename Config>
struct Field {
  ParamId id;
  double (*read)(const Config&);
};

const std::vector<Field<ModeConfig>> kModeFields = {
    {ParamId::kModesMarkerId, [](const ModeConfig& c) { return double(c.expected_marker_id); }},
    {ParamId::kModesDetections, [](const ModeConfig& c) { return double(c.detections_needed); }},
    {ParamId::kModesDetectionGap,
     [](const ModeConfig& c) { return double(c.detection_gap_frames); }},
    {ParamId::kModesGraspMin, [](const ModeConfig& c) { return c.grasp_min_m; }},
    {ParamId::kModesGraspMax, [](const ModeConfig& c) { return c.grasp_max_m; }},
    {ParamId::kModesGraspLateralMax, [](const ModeConfig& c) { return c.grasp_lateral_max_m; }},
    {ParamId::kModesAlignTol, [](const ModeConfig& c) { return c.align_tol_rad; }},
    {ParamId::kModesStill, [](const ModeConfig& c) { return c.still_radps; }},
    {ParamId::kModesAlignTol, [](const ModeConfig& c) { return c.home_tol_rad; }},
};
const std::vector<Field<NavMappingConfig>> kNavMappingFields = {
    {ParamId::kNavMapVbInner, [](const NavMappingConfig& c) { return c.vb_inner_m; }},
    {ParamId::kNavMapVbOuter, [](const NavMappingConfig& c) { return c.vb_outer_m; }},
    {ParamId::kNavMapKvFree, [](const NavMappingConfig& c) { return c.k_v_free; }},
    {ParamId::kNavMapKvNear, [](const NavMappingConfig& c) { return c.k_v_near; }},
    {ParamId::kNavMapKr, [](const NavMappingConfig& c) { return c.k_r; }},
    {ParamId::kNavMapVMax, [](const NavMappingConfig& c) { return c.v_max_mps; }},
    {ParamId::kNavMapVGammaMax, [](const NavMappingConfig& c) { return c.v_gamma_max_radps; }},
};
const std::vector<Field<HapticCueConfig>> kHapticFields = {
    {ParamId::kHapticKx, [](const HapticCueConfig& c) { return c.k_x_Npm; }},
    {ParamId::kHapticKyaw, [](const HapticCueConfig& c) { return c.k_yaw_Nmprad; }},
    {ParamId::kHapticFMax, [](const HapticCueConfig& c) { return c.f_max_N; }},
    {ParamId::kHapticMMax, [](const HapticCueConfig& c) { return c.m_max_Nm; }},
    {ParamId::kNavMapKr, [](const HapticCueConfig& c) { return c.k_r; }},
    {ParamId::kHapticEnabled, [](const HapticCueConfig& c) { return c.enabled ? 1.0 : 0.0; }},
};
const std::vector<Field<arm::NullspaceDamping>> kDampingFields = {
    {ParamId::kArmNsSigmaThreshold,
     [](const arm::NullspaceDamping& c) { return c.sigma_threshold; }},
    {ParamId::kArmNsLambdaMax, [](const arm::NullspaceDamping& c) { return c.lambda_max; }},
};

// A field added to a config without a row above changes its size and fails here (LP64 layout:
// the same on x86-64 and aarch64).
static_assert(sizeof(ModeConfig) == 3 * 4 + 4 + 6 * 8, "ModeConfig changed: update kModeFields");
static_assert(sizeof(NavMappingConfig) == 7 * 8, "NavMappingConfig changed: update the list");
static_assert(sizeof(HapticCueConfig) == 6 * 8, "HapticCueConfig changed: update the list");
static_assert(sizeof(arm::NullspaceDamping) == 2 * 8, "NullspaceDamping changed: update it");

template <typename Config>
void expect_from_table(const std::vector<Field<Config>>& fields,
                       Config (*from_params)(const core::ParamStore&)) {
  const Config defaults{};
  const Config at_defaults = from_params(core::ParamStore{});
  for (const auto& f : fields) {
    const char* name = core::find_param(static_cast<std::uint16_t>(f.id))->name;
    // The struct's default is the table's default, not a copy that could drift.
    EXPECT_EQ(f.read(defaults), core::param_default(f.id)) << name;
    EXPECT_EQ(f.read(at_defaults), core::param_default(f.id)) << name;
    // And the field follows its parameter.
    core::ParamStore p;
    const double v = set_off_default(p, f.id);
    EXPECT_EQ(f.read(from_params(p)), v) << name;
  }
}

TEST(ModesConfig, EveryModeConfigValueComesFromTheTable) {
  expect_from_table(kModeFields, &mode_config_from_params);
}

TEST(ModesConfig, EveryNavMappingConfigValueComesFromTheTable) {
  expect_from_table(kNavMappingFields, &nav_mapping_config_from_params);
}

TEST(ModesConfig, EveryHapticCueConfigValueComesFromTheTable) {
  expect_from_table(kHapticFields, &haptic_cue_config_from_params);
}

TEST(ModesConfig, EveryNullspaceDampingValueComesFromTheTable) {
  expect_from_table(kDampingFields, &arm::nullspace_damping_from_params);
}

TEST(ModesConfig, TodaysValuesAreTheDefaults) {
  // The constants these parameters replace: the defaults keep the behaviour unchanged.
  EXPECT_EQ(core::param_default(ParamId::kHapticFMax), 10.0);
  EXPECT_EQ(core::param_default(ParamId::kHapticMMax), 1.5);
  EXPECT_EQ(core::param_default(ParamId::kModesGraspLateralMax), 0.15);
  EXPECT_EQ(core::param_default(ParamId::kModesDetectionGap), 300.0);
  EXPECT_EQ(core::param_default(ParamId::kNavMapVGammaMax), 0.5);
}

core::ParamStore with(ParamId id, double v) {
  core::ParamStore p;
  const core::ParamAssignment a{static_cast<std::uint16_t>(id),
                                {core::find_param(static_cast<std::uint16_t>(id))->type, v}};
  EXPECT_TRUE(p.apply_batch(&a, 1, false).ok());
  return p;
}

TEST(ModesConfig, LowerForceSaturationClipsTheCueThere) {
  const Pose2 base{0, 0, 0};
  const Pose2 far_ahead{1.0, 0, 0};  // 40 N/m * 1 m = 40 N before saturation
  EXPECT_EQ(
      compute_haptic_cue(base, far_ahead, true, haptic_cue_config_from_params(core::ParamStore{}))
          .F_x_N,
      10.0);
  EXPECT_EQ(compute_haptic_cue(base, far_ahead, true,
                               haptic_cue_config_from_params(with(ParamId::kHapticFMax, 3.0)))
                .F_x_N,
            3.0);
}

TEST(ModesConfig, LowerMomentSaturationClipsTheTurnCueThere) {
  const Pose2 base{0, 0, 0};
  const Pose2 turned{0, 0, 1.5};  // 2 Nm/rad * 1.5 rad = 3 Nm before saturation
  EXPECT_EQ(std::fabs(compute_haptic_cue(base, turned, true,
                                         haptic_cue_config_from_params(core::ParamStore{}))
                          .M_z_Nm),
            1.5);
  EXPECT_EQ(
      std::fabs(compute_haptic_cue(base, turned, true,
                                   haptic_cue_config_from_params(with(ParamId::kHapticMMax, 0.5)))
                    .M_z_Nm),
      0.5);
}

TEST(ModesConfig, TurnRateCapLimitsTheCommandedTurnRate) {
  // x = 0.1 m lies between VB_i and VB_e, where eq. 8 turns the base.
  NavMapping m;
  EXPECT_EQ(
      m.update(0.1, 0.8, false, nav_mapping_config_from_params(core::ParamStore{})).v_gamma_radps,
      -0.5);
  EXPECT_EQ(m.update(0.1, 0.8, false,
                     nav_mapping_config_from_params(with(ParamId::kNavMapVGammaMax, 0.3)))
                .v_gamma_radps,
            -0.3);
}

// Frames of the given marker detection in reach, with the object `lateral_m` to the side.
ModeInputs seen(double lateral_m) {
  ModeInputs in;
  in.marker_fresh = true;
  in.marker_id = 7;
  in.object_ahead_m = 0.3;
  in.object_lateral_m = lateral_m;
  return in;
}

bool switches_after_detections(const ModeConfig& cfg, double lateral_m) {
  ModeMachine m;
  for (std::uint32_t i = 0; i < cfg.detections_needed; ++i) m.step(seen(lateral_m), cfg);
  return m.mode() == Mode::Align;
}

TEST(ModesConfig, GraspableLateralWindowIsAParameter) {
  // 0.2 m to the side is outside today's 0.15 m window, inside a 0.25 m one.
  EXPECT_FALSE(switches_after_detections(mode_config_from_params(core::ParamStore{}), 0.2));
  EXPECT_TRUE(switches_after_detections(
      mode_config_from_params(with(ParamId::kModesGraspLateralMax, 0.25)), 0.2));
  EXPECT_FALSE(switches_after_detections(
      mode_config_from_params(with(ParamId::kModesGraspLateralMax, 0.05)), 0.1));
}

TEST(ModesConfig, DetectionGapRestartsTheCountAfterThatManyFrames) {
  for (const std::uint32_t gap : {10u, 300u}) {
    const ModeConfig cfg = mode_config_from_params(with(ParamId::kModesDetectionGap, gap));
    ModeMachine m;
    m.step(seen(0.0), cfg);
    m.step(seen(0.0), cfg);
    ModeInputs none;
    for (std::uint32_t i = 0; i < gap; ++i) m.step(none, cfg);
    EXPECT_EQ(m.detections(), 2u) << gap;  // a gap of exactly `gap` frames keeps the count
    m.step(none, cfg);
    EXPECT_EQ(m.detections(), 0u) << gap;  // one more restarts it
  }
}

}  // namespace
}  // namespace harmoni::modes
