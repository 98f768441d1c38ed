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

arm::DropConfig Controller::drop_config() const {
  arm::DropConfig c;
  c.q_bin_rad = modes::kFraBin_rad;
  c.q_carry_rad = modes::kFraCarry_rad;
  c.limits = arm::panda_limits_scaled(params_.get(ParamId::kArmDropSpeedFraction));
  c.open_frames = static_cast<std::uint32_t>(params_.get_int(ParamId::kArmDropOpenFrames));
  return c;
}

void Controller::run_control(const CycleInput& in, CycleOutput& out, core::LogRecordWriter& log) {
  // Nothing is known of an arm before its first fresh state (on the robot the FCI loops start
  // independently; init frames carry no state at all): no torque, no base command, no mode
  // change, and the follower's hold pose is its first real state.
  lra_seen_ = lra_seen_ || in.lra.fresh;
  fra_seen_ = fra_seen_ || in.fra.fresh;
  if (!lra_seen_ || !fra_seen_) {
    nav_cmd_ = modes::NavCommand{};
    const double step = params_.get(ParamId::kArmTauRateLimit);
    (void)shaper_lra_.shape(Joints{}, step, out.tau_lra_Nm);
    (void)shaper_fra_.shape(Joints{}, step, out.tau_fra_Nm);
    out.gripper.close = gripper_closed_;
    out.gripper.width_m = gripper_closed_ ? 0.0 : 0.08;
    return;
  }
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
    lra_torque(in, lra, fra, tau_lra);
    fra_torque(in, tau_fra);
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
  // A detection with a poor fit or from an old image is not counted (as if none arrived).
  const bool marker_ok = in.marker.reproj_err_px <= marker_max_reproj_px_ &&
                         in.marker.age_frames <= marker_max_age_frames_;
  if (in.has_marker && in.fra.fresh && !marker_ok) ++markers_rejected_;
  mi.marker_fresh = in.has_marker && in.fra.fresh && marker_ok;
  marker_visible_ = mi.marker_fresh;
  if (mi.marker_fresh) {
    // Camera frame -> FRA flange -> FRA base (the FRA faces the base's forward direction).
    const Eigen::Vector3d p_cam(in.marker.x_m + params_.get(ParamId::kArmFraCameraX),
                                in.marker.y_m + params_.get(ParamId::kArmFraCameraY),
                                in.marker.z_m + params_.get(ParamId::kArmFraCameraZ));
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
  mi.drop_done = drop_.done() && modes_.mode() == Mode::Drop;
  mi.force = static_cast<modes::ForceRequest>(in.force_mode <= 2 ? in.force_mode : 0);

  const modes::Transition t = modes_.step(mi, mode_cfg_);
  if (t.happened()) {
    const bool forced = t.reason == modes::TransitionReason::kForcedNav ||
                        t.reason == modes::TransitionReason::kForcedManip;
    enter_mode(t.to, forced, in);
    // A forced switch is notified as kModeForced together with the mode it starts in (ALIGN or
    // RETURN); the mode it ends in (MANIP or NAV) is notified as usual once reached.
    if (forced) notify(out, Notification::kModeForced);
    notify(out, notification_for(t.to));
    log_mode_change(log, exec_.frame(), static_cast<std::uint8_t>(t.from),
                    static_cast<std::uint8_t>(t.to), static_cast<std::uint8_t>(t.reason));
  }
  // Gripper: `g` grasps, a second press opens (in manipulation only).
  if ((in.keys & kKeyGrasp) != 0 && modes_.mode() == Mode::Manip) {
    gripper_closed_ = !gripper_closed_;
    notify(out, gripper_closed_ ? Notification::kGripperClose : Notification::kGripperOpen);
  }
}

void Controller::enter_mode(Mode m, bool forced, const CycleInput& in) {
  const arm::JointLimits& lim = drop_cfg_.limits;  // the same scaled limits as the drop
  traj_frame_ = 0;
  switch (m) {
    case Mode::Align:
      lra_traj_.plan(in.lra.q_rad, in.fra.q_rad, lim);  // the leader is driven to q_fra
      // Forced (perhaps out of a drop): the follower holds where it is until MANIP.
      if (forced) fra_hold_q_ = in.fra.q_rad;
      drop_.cancel();
      break;
    case Mode::Manip:
      break;
    case Mode::Drop:
      lra_lock_q_ = in.lra.q_rad;
      drop_.start(in.fra.q_rad, drop_cfg_);
      break;
    case Mode::Return:
      lra_traj_.plan(in.lra.q_rad, modes::kLraHome_rad, lim);
      // After a drop the follower is at its carry pose; a forced switch leaves it where it is
      // rather than pulling it across at full stiffness.
      fra_hold_q_ = forced ? in.fra.q_rad : modes::kFraCarry_rad;
      drop_.cancel();
      break;
    case Mode::Nav:
      fra_hold_q_ = in.fra.q_rad;
      nav_map_.reset();
      break;
  }
}

void Controller::lra_torque(const CycleInput& in, const ArmKin& lra, const ArmKin& fra,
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
      // Beyond VB_e the leader is driven home along x and about γ (eq. 7, eq. 8); the spring
      // along x is also the haptic stop cue while the base supervisor holds the base stopped.
      const bool base_stopped = (fault_flags_ & kFaultBaseStopped) != 0;
      const double k_x =
          (nav_cmd_.returning || base_stopped) ? params_.get(ParamId::kArmWsKHome) : 0.0;
      const double k_gamma = nav_cmd_.returning ? params_.get(ParamId::kArmWsKHomeGamma) : 0.0;
      Vec6 K;
      K << k_x, k_yz, k_yz, k_rp, k_rp, 0.0;
      const double d_t = params_.get(ParamId::kArmWsDTrans);
      const double d_r = params_.get(ParamId::kArmWsDRot);
      Vec6 D;
      D << d_t, d_t, d_t, d_r, d_r, d_r;
      arm::LeaderTerms terms;
      terms.tau_ns = tau_ns;
      // τ_T: the workspace impedance (free about the base z, which is the flange z at home) plus
      // the return spring about the flange's own z axis, the γ of eq. 8.
      terms.tau_T =
          arm::workspace_torque(lra.J, lra.flange, lra_home_, dq, K, D) +
          lra.J.transpose() * arm::flange_z_moment(lra.flange.R, -k_gamma * gamma_lra_rad_);
      // eq. 9: F along the LRA base x (x_lra), the moment about the flange's own z (γ_lra).
      terms.F_fmr = arm::flange_z_moment(lra.flange.R, cue_.M_z_Nm);
      terms.F_fmr[0] = cue_.F_x_N;
      tau = arm::leader_torque(lra.J, modes_.phi(), terms);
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
      arm::LeaderTerms terms;
      terms.tau_ns = tau_ns;
      terms.F_fra = arm::follower_error_wrench(fra.flange, lra.flange, K_fra);
      tau = arm::leader_torque(lra.J, modes_.phi(), terms);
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

void Controller::fra_torque(const CycleInput& in, Vec7& tau) {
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
      // The autonomous drop: the follower tracks the sequence's trajectory and lets go over the
      // bin.
      arm::JointVector q_d{};
      arm::JointVector dq_d{};
      if (drop_.step(drop_cfg_, q_d, dq_d)) gripper_closed_ = false;
      tau = arm::joint_impedance(q, dq, arm::to_vec7(q_d), arm::to_vec7(dq_d), kp, kd);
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
  gamma_lra_rad_ = arm::flange_twist_rad(lra.flange.R, lra_home_.R);  // eq. 8
  // A lost arm state or a lost localisation stops the base (the planner's pose is wrong); so does
  // no scan for nav.scan_lost_frames, until one arrives.
  const bool stale =
      (fault_flags_ & (kFaultLraStateLost | kFaultFraStateLost | kFaultLocLost)) != 0;
  if (modes_.mode() != Mode::Nav || stale || scan_age_frames_ > scan_lost_frames_) {
    nav_cmd_ = modes::NavCommand{};
    return;
  }
  // An old scan may miss what came near since: drive at the near-obstacle gain.
  const bool near = obstacle_near_ || scan_age_frames_ > scan_stale_frames_;
  nav_cmd_ = nav_map_.update(x_lra_m_, gamma_lra_rad_, near, nav_map_cfg_);  // eq. 7, 8
}

}  // namespace harmoni::app
