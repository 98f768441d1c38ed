#pragma once
// The leader and follower control laws of DESIGN §1, as pure functions of the arm states and the
// kinematics. All vectors are in each arm's own base frame; twists and wrenches are ordered
// (vx vy vz wx wy wz) / (Fx Fy Fz Mx My Mz), as the generated Jacobians.
#include <Eigen/Core>
#include <array>

namespace harmoni::arm {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat67 = Eigen::Matrix<double, 6, 7>;

struct Pose {
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

// e = [p − p_ref; θ·axis of R·R_refᵀ], the rotation vector taking the reference to the pose.
Vec6 pose_error(const Pose& x, const Pose& ref);

// τ_T, navigation mode's workspace impedance around the LRA home pose: τ = Jᵀ(−K·e − D·J·dq),
// with K and D diagonal. Navigation sets K = diag(k_x_home, k_y, k_z, k_roll, k_pitch, 0): free
// along x (k_x_home = 0 except while the leader is being driven home) and about the base z; the
// return about γ is a moment about the flange's own z added beside it (flange_z_moment).
Vec7 workspace_torque(const Mat67& J, const Pose& x, const Pose& home, const Vec7& dq,
                      const Vec6& K, const Vec6& D);

// γ_lra of eq. 8: the flange's rotation from its home orientation about the flange's OWN z axis
// (the z of R_homeᵀ·R, the rotation seen in the home flange frame), rad. At the home pose the
// flange z points down, so a twist to the left seen from above is a negative γ.
double flange_twist_rad(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_home);

// A moment of M_Nm about the flange's own z axis (the γ axis of eq. 8) as a base-frame wrench
// (zero force, moment M·z_flange), for J_lraᵀ.
Vec6 flange_z_moment(const Eigen::Matrix3d& R, double M_Nm);

// F_fra = K_fra·(X_fra − X_lra): the follower's pose error as a wrench on the leader flange;
// τ = J_lraᵀ·F_fra (eq. 1, φ = 1 term).
Vec6 follower_error_wrench(const Pose& x_fra, const Pose& x_lra, const Vec6& K_fra);

// eq. 2: τ_fra = Kp·(q_lra − q_fra) − Kd·q̇_fra. The paper prints +Kd; damping must oppose the
// follower's velocity, so the sign here is minus.
Vec7 mirror_torque(const Vec7& q_lra, const Vec7& q_fra, const Vec7& dq_fra, const Vec7& Kp,
                   const Vec7& Kd);

// Joint impedance to a desired state: τ = K·(q_d − q) + D·(dq_d − dq). Used to stiffen and align
// the leader (ALIGN), lock it (DROP), home it (RETURN) and track the follower's drop trajectory.
Vec7 joint_impedance(const Vec7& q, const Vec7& dq, const Vec7& q_d, const Vec7& dq_d,
                     const Vec7& K, const Vec7& D);

// Repulsion near joint limits: inside `margin_rad` of a limit, a torque k·(margin − distance)
// pushes the joint back, growing linearly to k·margin at the limit.
Vec7 joint_limit_repulsion(const Vec7& q, const Vec7& q_min, const Vec7& q_max, double margin_rad,
                           double k_Nm_per_rad);

// The terms of eq. 1, each in the leader's base frame.
struct LeaderTerms {
  Vec7 tau_ns = Vec7::Zero();  // eq. 3, null-space damping
  Vec6 F_fra = Vec6::Zero();   // reflected follower error (manipulation)
  Vec7 tau_T = Vec7::Zero();   // workspace impedance around home (navigation)
  Vec6 F_fmr = Vec6::Zero();   // eq. 9, the haptic cue (navigation)
};

// eq. 1: τ_lra = τ_ns + φ·J_lraᵀ·F_fra + (1−φ)·(τ_T + J_lraᵀ·F_fmr), φ ∈ {0, 1}.
Vec7 leader_torque(const Mat67& J_lra, double phi, const LeaderTerms& t);

inline Vec7 to_vec7(const std::array<double, 7>& a) { return Vec7(a.data()); }
inline std::array<double, 7> to_array(const Vec7& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
}

}  // namespace harmoni::arm
