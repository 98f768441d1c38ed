#include "firmware/arm/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "generated/panda_kinematics.hpp"

namespace harmoni::arm {
namespace {

// Peaks of the minimum-jerk profile for a unit move over unit time.
constexpr double kPeakVel = 1.875;
constexpr double kPeakAcc = 5.773502691896258;  // 10/sqrt(3)
constexpr double kPeakJerk = 60.0;
constexpr double kFrame_s = 0.001;

}  // namespace

JointLimits panda_limits_scaled(double fraction) {
  // Velocity: the URDF's <limit velocity>, as generated. Acceleration and jerk are not in the
  // URDF: the datasheet's joint limits (panda.md §2.1).
  const JointLimits full{gen::panda::kJointVelocity_radps,
                         {15, 7.5, 10, 12.5, 15, 20, 20},
                         {7500, 3750, 5000, 6250, 7500, 10000, 10000}};
  JointLimits out = full;
  for (int i = 0; i < 7; ++i) {
    out.dq_max_radps[i] *= fraction;
    out.ddq_max_radps2[i] *= fraction;
    out.dddq_max_radps3[i] *= fraction;
  }
  return out;
}

void JointTrajectory::plan(const JointVector& from_in, const JointVector& to_in,
                           const JointLimits& lim, std::uint32_t min_frames) {
  // Copies first: a caller may pass target() (our own to_) as the new start.
  const JointVector from = from_in;
  const JointVector to = to_in;
  from_ = from;
  to_ = to;
  double t_s = static_cast<double>(std::max<std::uint32_t>(min_frames, 1)) * kFrame_s;
  for (int i = 0; i < 7; ++i) {
    const double d = std::fabs(to[i] - from[i]);
    if (!(d > 0.0)) continue;
    t_s = std::max(t_s, kPeakVel * d / lim.dq_max_radps[i]);
    t_s = std::max(t_s, std::sqrt(kPeakAcc * d / lim.ddq_max_radps2[i]));
    t_s = std::max(t_s, std::cbrt(kPeakJerk * d / lim.dddq_max_radps3[i]));
  }
  frames_ = static_cast<std::uint32_t>(std::ceil(t_s / kFrame_s));
}

void JointTrajectory::sample(std::uint32_t frame, JointVector& q, JointVector& dq) const {
  const double T = static_cast<double>(frames_) * kFrame_s;
  const double u = std::min(1.0, static_cast<double>(frame) / static_cast<double>(frames_));
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  const double ds = 30.0 * u2 * (1.0 - 2.0 * u + u2) / T;  // d/dt of s
  for (int i = 0; i < 7; ++i) {
    const double d = to_[i] - from_[i];
    q[i] = from_[i] + d * s;
    dq[i] = d * ds;
  }
}

}  // namespace harmoni::arm
