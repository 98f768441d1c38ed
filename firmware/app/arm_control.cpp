// The control task of the Controller: kinematics, the mode machine, and eq. 1's composition of
// the leader torque with the follower's, then torque shaping on every output.
#include <cmath>

#include "firmware/app/controller.hpp"
#include "firmware/app/cycle_log.hpp"
#include "firmware/arm/damped_pinv.hpp"
#include "firmware/modes/poses.hpp"
#include "generated/panda_kinematics.hpp"

namespace harmoni::app {
namespace {

using arm::Vec6;
using arm::Vec7;
using core::ParamId;
using modes::Mode;

Vec7 limits(const std::array<double, 7>& a) { return arm::to_vec7(a); }

Vec7 shoulder_wrist(double shoulder, double wrist) {
  Vec7 v;
  v << shoulder, shoulder, shoulder, shoulder, wrist, wrist, wrist;
  return v;
}

// Rotation about the base z axis between two orientations (the leader's γ, eq. 8).
double yaw_between(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_ref) {
  const Eigen::Matrix3d dR = R * R_ref.transpose();
  return std::atan2(dR(1, 0), dR(0, 0));
}

Notification notification_for(Mode m) {
  switch (m) {
    case Mode::Nav:
      return Notification::kModeNav;
    case Mode::Align:
      return Notification::kModeAlign;
    case Mode::Manip:
      return Notification::kModeManip;
    case Mode::Drop:
      return Notification::kModeDrop;
    case Mode::Return:
      return Notification::kModeReturn;
  }
  return Notification::kNone;
}

}  // namespace

void Controller::run_control(const CycleInput& in, CycleOutput& out, core::LogRecordWriter& log) {
  ArmKin lra;
  ArmKin fra;
  gen::panda::Pose p;
  gen::panda::Jacobian J;
  gen::panda::pose_jacobian_flange(arm::to_vec7(in.lra.q_rad), p, J);
  lra.flange.p_m = p.p;
  lra.flange.R = p.R;
  lra.J = J;
  gen::panda::pose_jacobian_flange(arm::to_vec7(in.fra.q_rad), p, J);
  fra.flange.p_m = p.p;
  fra.flange.R = p.R;
  fra.J = J;
  if (!fra_hold_set_) {
    fra_hold_q_ = in.fra.q_rad;
    fra_hold_set_ = true;
  }

  update_modes(in, fra, out, log);
  update_navigation(lra, out);

  Vec7 tau_lra = Vec7::Zero();
  Vec7 tau_fra = Vec7::Zero();
  const bool stale = (fault_flags_ & (kFaultLraStateLost | kFaultFraStateLost)) != 0;
  if (stale) {
    // A lost arm state: the leader stiffens where it was, the follower holds with damping only
    // and the base stops (update_navigation zeroed the command).
    tau_lra = arm::joint_impedance(arm::to_vec7(in.lra.q_rad), arm::to_vec7(in.lra.dq_radps),
                                   arm::to_vec7(lra_lock_q_), Vec7::Zero(),
                                   Vec7::Constant(params_.get(ParamId::kArmLockK)),
                                   Vec7::Constant(params_.get(ParamId::kArmLockD)));
    tau_fra = -shoulder_wrist(params_.get(ParamId::kArmFraKdShoulder),
                              params_.get(ParamId::kArmFraKdWrist))
                   .cwiseProduct(arm::to_vec7(in.fra.dq_radps));
  } else {
    lra_lock_q_ = in.lra.q_rad;
    leader_torque(in, lra, fra, tau_lra);
    follower_torque(in, tau_fra);
    ++traj_frame_;
  }

  const double step = params_.get(ParamId::kArmTauRateLimit);
  const auto r_lra = shaper_lra_.shape(arm::to_array(tau_lra), step, out.tau_lra_Nm);
  const auto r_fra = shaper_fra_.shape(arm::to_array(tau_fra), step, out.tau_fra_Nm);
  const std::uint32_t before = fault_flags_;
  if (r_lra.non_finite) fault_flags_ |= kFaultLraTorqueNonFinite;
  if (r_fra.non_finite) fault_flags_ |= kFaultFraTorqueNonFinite;
  if (fault_flags_ != before) notify(out, Notification::kTorqueFault);
  out.gripper.close = gripper_closed_;
  out.gripper.width_m = gripper_closed_ ? 0.0 : 0.08;
}

void Controller::update_modes(const CycleInput& in, const ArmKin& fra, CycleOutput& out,
                              core::LogRecordWriter& log) {
  modes::ModeInputs mi;
  mi.marker_fresh = in.has_marker && in.fra.fresh;
  marker_visible_ = mi.marker_fresh;
  if (mi.marker_fresh) {
    // Camera frame -> FRA flange -> FRA base (the FRA faces the base's forward direction).
    const Eigen::Vector3d p_cam(in.marker.x_m + modes::kCameraOffsetX_m, in.marker.y_m,
                                in.marker.z_m + modes::kCameraOffsetZ_m);
    const Eigen::Vector3d p_base = fra.flange.R * p_cam + fra.flange.p_m;
    mi.marker_id = in.marker.marker_id;
    mi.object_ahead_m = p_base.x();
    mi.object_lateral_m = p_base.y();
  }
  mi.q_lra = in.lra.q_rad;
  mi.dq_lra = in.lra.dq_radps;
  mi.q_fra = in.fra.q_rad;
  mi.q_lra_home = modes::kLraHome_rad;
  mi.key_drop = (in.keys & kKeyDrop) != 0;
  mi.drop_done = drop_phase_ == DropPhase::kDone && modes_.mode() == Mode::Drop;
  mi.force = static_cast<modes::ForceRequest>(in.force_mode <= 2 ? in.force_mode : 0);

  const modes::Transition t = modes_.step(mi, mode_cfg_);
  if (t.happened()) {
    enter_mode(t.to, in);
    notify(out, t.reason == modes::TransitionReason::kForcedNav ||
                        t.reason == modes::TransitionReason::kForcedManip
                    ? Notification::kModeForced
                    : notification_for(t.to));
    log_mode_change(log, exec_.frame(), static_cast<std::uint8_t>(t.from),
                    static_cast<std::uint8_t>(t.to), static_cast<std::uint8_t>(t.reason));
  }
  // Gripper: `g` grasps, a second press opens (in manipulation only).
  if ((in.keys & kKeyGrasp) != 0 && modes_.mode() == Mode::Manip) {
    gripper_closed_ = !gripper_closed_;
    notify(out, gripper_closed_ ? Notification::kGripperClose : Notification::kGripperOpen);
  }
}

void Controller::enter_mode(Mode m, const CycleInput& in) {
  const arm::JointLimits lim =
      arm::panda_limits_scaled(params_.get(ParamId::kArmDropSpeedFraction));
  traj_frame_ = 0;
  switch (m) {
    case Mode::Align:
      lra_traj_.plan(in.lra.q_rad, in.fra.q_rad, lim);  // the leader is driven to q_fra
      break;
    case Mode::Manip:
      break;
    case Mode::Drop:
      lra_lock_q_ = in.lra.q_rad;
      fra_traj_.plan(in.fra.q_rad, modes::kFraBin_rad, lim);
      fra_traj_frame_ = 0;
      drop_phase_ = DropPhase::kToBin;
      break;
    case Mode::Return:
      lra_traj_.plan(in.lra.q_rad, modes::kLraHome_rad, lim);
      fra_hold_q_ = modes::kFraCarry_rad;
      break;
    case Mode::Nav:
      fra_hold_q_ = in.fra.q_rad;
      nav_map_.reset();
      break;
  }
}

void Controller::leader_torque(const CycleInput& in, const ArmKin& lra, const ArmKin& fra,
                               Vec7& tau) const {
  const Vec7 q = arm::to_vec7(in.lra.q_rad);
  const Vec7 dq = arm::to_vec7(in.lra.dq_radps);
  const Mode m = modes_.mode();
  // eq. 3: null-space damping in every mode, q_ns = q, beta = 2 sqrt(alpha).
  const double alpha = params_.get(ParamId::kArmNsAlpha);
  const Vec7 v_ns = alpha * (q - q) - 2.0 * std::sqrt(alpha) * dq;
  Vec7 tau_ns = Vec7::Zero();
  arm::project_nullspace(lra.J, ns_damping_, v_ns, tau_ns);

  const Vec7 k_align = Vec7::Constant(params_.get(ParamId::kArmAlignK));
  const Vec7 d_align = Vec7::Constant(params_.get(ParamId::kArmAlignD));
  arm::JointVector q_d{};
  arm::JointVector dq_d{};
  switch (m) {
    case Mode::Nav: {
      // eq. 1 with φ = 0: τ_ns + τ_T + J_lraᵀ·F_fmr.
      const double k_yz = params_.get(ParamId::kArmWsKTrans);
      const double k_rp = params_.get(ParamId::kArmWsKRot);
      // The spring along x drives a leader home after VB_e, and is the haptic stop cue while the
      // base supervisor holds the base stopped.
      const bool base_stopped = (fault_flags_ & kFaultBaseStopped) != 0;
      const double k_x =
          (nav_cmd_.returning || base_stopped) ? params_.get(ParamId::kArmWsKHome) : 0.0;
      Vec6 K;
      K << k_x, k_yz, k_yz, k_rp, k_rp, 0.0;
      const double d_t = params_.get(ParamId::kArmWsDTrans);
      const double d_r = params_.get(ParamId::kArmWsDRot);
      Vec6 D;
      D << d_t, d_t, d_t, d_r, d_r, d_r;
      Vec6 F_fmr = Vec6::Zero();
      F_fmr[0] = cue_.F_x_N;
      F_fmr[5] = cue_.M_z_Nm;
      tau = tau_ns + arm::workspace_torque(lra.J, lra.flange, lra_home_, dq, K, D) +
            lra.J.transpose() * F_fmr;
      break;
    }
    case Mode::Align:
    case Mode::Return:
      // Stiff joints driven along a min-jerk trajectory (to q_fra, or home).
      lra_traj_.sample(traj_frame_, q_d, dq_d);
      tau = arm::joint_impedance(q, dq, arm::to_vec7(q_d), arm::to_vec7(dq_d), k_align, d_align);
      break;
    case Mode::Manip: {
      // eq. 1 with φ = 1: τ_ns + J_lraᵀ·F_fra.
      Vec6 K_fra;
      const double kt = params_.get(ParamId::kArmFraReflectTrans);
      const double kr = params_.get(ParamId::kArmFraReflectRot);
      K_fra << kt, kt, kt, kr, kr, kr;
      const Vec6 F_fra = arm::follower_error_wrench(fra.flange, lra.flange, K_fra);
      tau = tau_ns + lra.J.transpose() * F_fra;
      break;
    }
    case Mode::Drop:
      tau = arm::joint_impedance(q, dq, arm::to_vec7(lra_lock_q_), Vec7::Zero(),
                                 Vec7::Constant(params_.get(ParamId::kArmLockK)),
                                 Vec7::Constant(params_.get(ParamId::kArmLockD)));
      break;
  }
  tau += arm::joint_limit_repulsion(
      q, limits(gen::panda::kJointLower_rad), limits(gen::panda::kJointUpper_rad),
      params_.get(ParamId::kArmLimitMargin), params_.get(ParamId::kArmLimitK));
}

void Controller::follower_torque(const CycleInput& in, Vec7& tau) {
  const Vec7 q = arm::to_vec7(in.fra.q_rad);
  const Vec7 dq = arm::to_vec7(in.fra.dq_radps);
  const Vec7 kp =
      shoulder_wrist(params_.get(ParamId::kArmFraKpShoulder), params_.get(ParamId::kArmFraKpWrist));
  const Vec7 kd =
      shoulder_wrist(params_.get(ParamId::kArmFraKdShoulder), params_.get(ParamId::kArmFraKdWrist));
  switch (modes_.mode()) {
    case Mode::Manip:
      tau = arm::mirror_torque(arm::to_vec7(in.lra.q_rad), q, dq, kp, kd);  // eq. 2
      break;
    case Mode::Drop: {
      arm::JointVector q_d{};
      arm::JointVector dq_d{};
      fra_traj_.sample(fra_traj_frame_, q_d, dq_d);
      tau = arm::joint_impedance(q, dq, arm::to_vec7(q_d), arm::to_vec7(dq_d), kp, kd);
      ++fra_traj_frame_;
      if (drop_phase_ == DropPhase::kToBin && fra_traj_.done(fra_traj_frame_)) {
        drop_phase_ = DropPhase::kOpen;
        drop_open_frames_ = 0;
        gripper_closed_ = false;  // release over the bin
      } else if (drop_phase_ == DropPhase::kOpen &&
                 ++drop_open_frames_ >=
                     static_cast<std::uint32_t>(params_.get_int(ParamId::kArmDropOpenFrames))) {
        fra_traj_.plan(fra_traj_.target(), modes::kFraCarry_rad,
                       arm::panda_limits_scaled(params_.get(ParamId::kArmDropSpeedFraction)));
        fra_traj_frame_ = 0;
        drop_phase_ = DropPhase::kToCarry;
      } else if (drop_phase_ == DropPhase::kToCarry && fra_traj_.done(fra_traj_frame_)) {
        drop_phase_ = DropPhase::kDone;
      }
      break;
    }
    case Mode::Nav:
    case Mode::Align:
    case Mode::Return:
      // The follower holds its pose (the carry pose after a drop).
      tau = arm::mirror_torque(arm::to_vec7(fra_hold_q_), q, dq, kp, kd);
      break;
  }
}

void Controller::update_navigation(const ArmKin& lra, CycleOutput& out) {
  (void)out;
  x_lra_m_ = lra.flange.p_m.x() - lra_home_.p_m.x();
  gamma_lra_rad_ = yaw_between(lra.flange.R, lra_home_.R);
  const bool stale = (fault_flags_ & (kFaultLraStateLost | kFaultFraStateLost)) != 0;
  if (modes_.mode() != Mode::Nav || stale) {
    nav_cmd_ = modes::NavCommand{};
    return;
  }
  nav_cmd_ = nav_map_.update(x_lra_m_, gamma_lra_rad_, obstacle_near_, nav_map_cfg_);  // eq. 7, 8
}

}  // namespace harmoni::app
