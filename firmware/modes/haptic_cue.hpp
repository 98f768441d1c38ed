#pragma once
// The navigation haptic cue (eq. 9): F_fmr = K_fmr (P_fmr^{t+40} − P_fmr), only the x and γ rows
// non-zero. The target is the planned trajectory's pose 40 steps ahead; the error is expressed in
// the base's body frame, then mapped to the LRA flange through the same axes the operator uses to
// command the base (eq. 7 and eq. 8), so the cue pulls the hand the way the base should go.
#include "firmware/core/params.hpp"
#include "firmware/nav/nav_types.hpp"

namespace harmoni::modes {

using Pose2 = nav::Pose2;

// The haptic.* parameters (and teleop.k_r), defaults from the table;
// haptic_cue_config_from_params (in modes_config.cpp) fills it from the store.
struct HapticCueConfig {
  // Along LRA x per metre of along-track error, about the LRA flange z per radian of heading error.
  double k_x_Npm = core::kParamDefault<core::ParamId::kHapticKx>;
  double k_yaw_Nmprad = core::kParamDefault<core::ParamId::kHapticKyaw>;
  double f_max_N = core::kParamDefault<core::ParamId::kHapticFMax>;  // saturation
  double m_max_Nm = core::kParamDefault<core::ParamId::kHapticMMax>;
  // eq. 8's sign: turning the LRA by +γ turns the base by K_r·γ.
  double k_r = core::kParamDefault<core::ParamId::kNavMapKr>;
  // false: experiment condition "no haptic".
  bool enabled = core::kParamDefault<core::ParamId::kHapticEnabled> != 0.0;
};

HapticCueConfig haptic_cue_config_from_params(const core::ParamStore& p);

struct HapticCue {
  double along_track_m = 0.0;  // reference error, always computed and logged
  double heading_rad = 0.0;
  double F_x_N = 0.0;   // force along the LRA base x (the x_lra of eq. 7)
  double M_z_Nm = 0.0;  // moment about the LRA flange's own z axis (the gamma_lra of eq. 8)
};

double wrap_angle(double a);

HapticCue compute_haptic_cue(const Pose2& base, const Pose2& target, bool target_valid,
                             const HapticCueConfig& cfg);

}  // namespace harmoni::modes
