#include "firmware/arm/haptic_laws.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace harmoni::arm {

Vec6 pose_error(const Pose& x, const Pose& ref) {
  Vec6 e;
  e.head<3>() = x.p_m - ref.p_m;
  const Eigen::Matrix3d dR = x.R * ref.R.transpose();
  const Eigen::AngleAxisd aa(dR);
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

Vec7 workspace_torque(const Mat67& J, const Pose& x, const Pose& home, const Vec7& dq,
                      const Vec6& K, const Vec6& D) {
  const Vec6 e = pose_error(x, home);
  const Vec6 v = J * dq;
  const Vec6 F = -K.cwiseProduct(e) - D.cwiseProduct(v);
  return J.transpose() * F;
}

double flange_twist_rad(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_home) {
  const Eigen::Matrix3d dR = R_home.transpose() * R;  // home flange -> flange, in the home frame
  return std::atan2(dR(1, 0), dR(0, 0));              // eq. 8's γ_lra
}

Vec6 flange_z_moment(const Eigen::Matrix3d& R, double M_Nm) {
  Vec6 w = Vec6::Zero();
  w.tail<3>() = M_Nm * R.col(2);
  return w;
}

Vec7 leader_torque(const Mat67& J_lra, double phi, const LeaderTerms& t) {
  // eq. 1
  return t.tau_ns + phi * (J_lra.transpose() * t.F_fra) +
         (1.0 - phi) * (t.tau_T + J_lra.transpose() * t.F_fmr);
}

Vec6 follower_error_wrench(const Pose& x_fra, const Pose& x_lra, const Vec6& K_fra) {
  return K_fra.cwiseProduct(pose_error(x_fra, x_lra));
}

Vec7 mirror_torque(const Vec7& q_lra, const Vec7& q_fra, const Vec7& dq_fra, const Vec7& Kp,
                   const Vec7& Kd) {
  return Kp.cwiseProduct(q_lra - q_fra) - Kd.cwiseProduct(dq_fra);  // eq. 2
}

Vec7 joint_impedance(const Vec7& q, const Vec7& dq, const Vec7& q_d, const Vec7& dq_d,
                     const Vec7& K, const Vec7& D) {
  return K.cwiseProduct(q_d - q) + D.cwiseProduct(dq_d - dq);
}

Vec7 joint_limit_repulsion(const Vec7& q, const Vec7& q_min, const Vec7& q_max, double margin_rad,
                           double k_Nm_per_rad) {
  Vec7 tau = Vec7::Zero();
  if (!(margin_rad > 0.0)) return tau;
  for (int i = 0; i < 7; ++i) {
    const double to_min = q[i] - q_min[i];
    const double to_max = q_max[i] - q[i];
    if (to_min < margin_rad) tau[i] += k_Nm_per_rad * (margin_rad - std::fmax(to_min, 0.0));
    if (to_max < margin_rad) tau[i] -= k_Nm_per_rad * (margin_rad - std::fmax(to_max, 0.0));
  }
  return tau;
}

}  // namespace harmoni::arm
