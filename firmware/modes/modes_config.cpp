// The modes' configurations from the parameter table: the modes.*, teleop.* and haptic.*
// sections of param_list.inc. The Controller calls these when the parameters change (one place),
// as nav::nav_config_from_params and base::base_config_from_params do for their modules.
#include "firmware/modes/haptic_cue.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "firmware/modes/nav_mapping.hpp"

namespace harmoni::modes {

using core::ParamId;

ModeConfig mode_config_from_params(const core::ParamStore& p) {
  ModeConfig c;
  c.expected_marker_id = static_cast<std::uint32_t>(p.get_int(ParamId::kModesMarkerId));
  c.detections_needed = static_cast<std::uint32_t>(p.get_int(ParamId::kModesDetections));
  c.detection_gap_frames = static_cast<std::uint32_t>(p.get_int(ParamId::kModesDetectionGap));
  c.grasp_min_m = p.get(ParamId::kModesGraspMin);
  c.grasp_max_m = p.get(ParamId::kModesGraspMax);
  c.grasp_lateral_max_m = p.get(ParamId::kModesGraspLateralMax);
  c.align_tol_rad = p.get(ParamId::kModesAlignTol);
  c.still_radps = p.get(ParamId::kModesStill);
  c.home_tol_rad = p.get(ParamId::kModesAlignTol);
  return c;
}

NavMappingConfig nav_mapping_config_from_params(const core::ParamStore& p) {
  NavMappingConfig c;
  c.vb_inner_m = p.get(ParamId::kNavMapVbInner);
  c.vb_outer_m = p.get(ParamId::kNavMapVbOuter);
  c.k_v_free = p.get(ParamId::kNavMapKvFree);
  c.k_v_near = p.get(ParamId::kNavMapKvNear);
  c.k_r = p.get(ParamId::kNavMapKr);
  c.v_max_mps = p.get(ParamId::kNavMapVMax);
  c.v_gamma_max_radps = p.get(ParamId::kNavMapVGammaMax);
  return c;
}

HapticCueConfig haptic_cue_config_from_params(const core::ParamStore& p) {
  HapticCueConfig c;
  c.k_x_Npm = p.get(ParamId::kHapticKx);
  c.k_yaw_Nmprad = p.get(ParamId::kHapticKyaw);
  c.f_max_N = p.get(ParamId::kHapticFMax);
  c.m_max_Nm = p.get(ParamId::kHapticMMax);
  c.k_r = p.get(ParamId::kNavMapKr);
  c.enabled = p.get_bool(ParamId::kHapticEnabled);
  return c;
}

}  // namespace harmoni::modes
