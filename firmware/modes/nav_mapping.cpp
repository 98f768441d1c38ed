#include "firmware/modes/nav_mapping.hpp"

#include <cmath>

namespace harmoni::modes {
namespace {

double clamp(double v, double lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

}  // namespace

NavCommand NavMapping::update(double x_lra_m, double gamma_lra_rad, bool obstacle_near,
                              const NavMappingConfig& cfg) {
  NavCommand c;
  if (!std::isfinite(x_lra_m) || !std::isfinite(gamma_lra_rad)) {
    returning_ = true;  // a broken leader reading stops the base and homes the leader
  }
  const double ax = std::fabs(x_lra_m);
  // Beyond VB_e the base gets no command until the LRA is back inside VB_i.
  if (ax > cfg.vb_outer_m) returning_ = true;
  if (returning_ && ax < cfg.vb_inner_m) returning_ = false;
  c.returning = returning_;

  // Inside VB_i neither row commands anything (eq. 7, eq. 8): the dead band is the leader's rest.
  const bool commanding = !returning_ && ax >= cfg.vb_inner_m;
  const double k_v = obstacle_near ? cfg.k_v_near : cfg.k_v_free;
  const double span = cfg.vb_outer_m - cfg.vb_inner_m;
  if (commanding && span > 0.0) {
    c.v_x_mps = clamp(k_v * x_lra_m / span, cfg.v_max_mps);  // eq. 7
  }
  if (commanding) {
    c.v_gamma_radps = clamp(cfg.k_r * gamma_lra_rad, cfg.v_gamma_max_radps);  // eq. 8
  }
  return c;
}

}  // namespace harmoni::modes
