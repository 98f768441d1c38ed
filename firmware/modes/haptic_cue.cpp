#include "firmware/modes/haptic_cue.hpp"

#include <cmath>

namespace harmoni::modes {
namespace {

constexpr double kPi = 3.14159265358979323846;
double clamp(double v, double lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

}  // namespace

double wrap_angle(double a) {
  if (!std::isfinite(a)) return 0.0;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

HapticCue compute_haptic_cue(const Pose2& base, const Pose2& target, bool target_valid,
                             const HapticCueConfig& cfg) {
  HapticCue c;
  if (!target_valid) return c;
  const double dx = target.x_m - base.x_m;
  const double dy = target.y_m - base.y_m;
  c.along_track_m = std::cos(base.yaw_rad) * dx + std::sin(base.yaw_rad) * dy;
  c.heading_rad = wrap_angle(target.yaw_rad - base.yaw_rad);
  if (!cfg.enabled || !std::isfinite(c.along_track_m)) return c;
  c.F_x_N = clamp(cfg.k_x_Npm * c.along_track_m, cfg.f_max_N);  // eq. 9, x row
  // eq. 9, γ row: to turn the base by +heading the LRA must turn by heading / K_r about its
  // flange z, so the moment about that axis has the sign of K_r·heading (K_r = −1: a base that
  // should turn left pulls the flange to negative γ, a twist to the left seen from above).
  const double sign = cfg.k_r < 0.0 ? -1.0 : 1.0;
  c.M_z_Nm = clamp(sign * cfg.k_yaw_Nmprad * c.heading_rad, cfg.m_max_Nm);
  return c;
}

}  // namespace harmoni::modes
