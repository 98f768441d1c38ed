#pragma once
// Navigation mode's mapping from the leader's displacement to a base command (eq. 7, eq. 8).
//
// Frames: x_lra is the LRA flange's displacement from its home pose along the LRA base x axis
// (m, positive = pushed away from the operator = forward). gamma_lra is the flange's rotation
// from home about the flange's OWN z axis (rad, right-handed about that axis), which points down
// at the home pose: a twist to the left seen from above is a negative gamma_lra, and with
// K_r = -1 it turns the base left. The base command is v_x (m/s, positive = forward) and v_gamma
// (rad/s, counter-clockwise seen from above = left), in the Hunter's body frame.
//
// Virtual boundaries: inside VB_i nothing is commanded (neither v_x nor v_gamma); beyond VB_e
// the leader is driven home, in x and about gamma, and commands nothing until it is back inside
// VB_i.
#include "firmware/core/params.hpp"

namespace harmoni::modes {

// The teleop.* parameters, defaults from the table; nav_mapping_config_from_params (in
// modes_config.cpp) fills it from the store.
struct NavMappingConfig {
  double vb_inner_m = core::kParamDefault<core::ParamId::kNavMapVbInner>;  // VB_i: dead band of x,
                                                                           // for v_x and v_gamma
  double vb_outer_m = core::kParamDefault<core::ParamId::kNavMapVbOuter>;  // VB_e: see eq. 7
  double k_v_free = core::kParamDefault<core::ParamId::kNavMapKvFree>;     // K_v, no obstacle near
  double k_v_near = core::kParamDefault<core::ParamId::kNavMapKvNear>;     // K_v, an obstacle near
  double k_r = core::kParamDefault<core::ParamId::kNavMapKr>;              // K_r (eq. 8)
  double v_max_mps = core::kParamDefault<core::ParamId::kNavMapVMax>;      // base speed cap
  double v_gamma_max_radps = core::kParamDefault<core::ParamId::kNavMapVGammaMax>;  // turn cap
};

NavMappingConfig nav_mapping_config_from_params(const core::ParamStore& p);

struct NavCommand {
  double v_x_mps = 0.0;
  double v_gamma_radps = 0.0;
  bool returning =
      false;  // LRA went beyond VB_e: it is being driven home (x and gamma), no command
};

class NavMapping {
 public:
  NavCommand update(double x_lra_m, double gamma_lra_rad, bool obstacle_near,
                    const NavMappingConfig& cfg);
  bool returning() const { return returning_; }
  void reset() { returning_ = false; }

 private:
  bool returning_ = false;
};

}  // namespace harmoni::modes
