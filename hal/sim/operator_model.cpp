#include "hal/sim/operator_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace harmoni::hal {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint8_t kModeNav = 0, kModeManip = 2;
constexpr std::uint8_t kKeyGrasp = 0x1, kKeyDrop = 0x2;
constexpr double kTcpOffset_m = 0.1034;        // flange to TCP along the flange z (panda.md)
constexpr double kGraspAboveCentre_m = 0.008;  // the TCP's grasp height above the object centre

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

Eigen::Vector3d rot_error(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_ref) {
  // Small-angle rotation vector taking R to R_ref (vee of the skew part of R_ref·Rᵀ).
  const Eigen::Matrix3d E = R_ref * R.transpose();
  return 0.5 * Eigen::Vector3d(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
}

// The distraction times come from a stream of their own, derived from the seed, so that the
// motor noise of one seed is the same with and without distractions.
// (splitmix64 of the seed with a tag: unrelated to the motor stream for every seed).
std::uint64_t distraction_seed(std::uint64_t seed) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * 0x64697374ull;  // "dist"
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

OperatorModel::OperatorModel(const Scenario& sc, const OperatorConfig& cfg, std::uint64_t seed)
    : sc_(sc),
      cfg_(cfg),
      motor_rng_(seed),
      distraction_rng_(distraction_seed(seed)),
      delay_frames_(static_cast<std::size_t>(std::lround(sc.operator_delay_s * 1000.0))) {}

void OperatorModel::navigation_intent(const OperatorView& seen, double& dx_m,
                                      double& twist_left_rad) {
  const auto& path = sc_.operator_path;
  dx_m = 0.0;
  twist_left_rad = 0.0;
  if (path.size() < 2) return;
  if (route_done_) {
    creep_towards_object(seen, dx_m, twist_left_rad);
    return;
  }
  // Pure pursuit on the person's own route: the point a lookahead ahead along it.
  const double px = seen.base_x_m;
  const double py = seen.base_y_m;
  while (seg_ + 1 < path.size()) {
    const Waypoint& b = path[seg_ + 1];
    if (std::hypot(b.x_m - px, b.y_m - py) > cfg_.lookahead_m || seg_ + 2 >= path.size()) break;
    ++seg_;
  }
  const Waypoint& goal = path.back();
  const double to_goal = std::hypot(goal.x_m - px, goal.y_m - py);
  if (seg_ + 2 >= path.size() && to_goal < 0.12) {
    route_done_ = true;
    return;
  }
  const Waypoint& aim = path[std::min(seg_ + 1, path.size() - 1)];
  const double heading = std::atan2(aim.y_m - py, aim.x_m - px);
  const double err = wrap(heading - seen.base_yaw_rad);
  double v = cfg_.cruise_mps * std::max(0.3, std::cos(err));
  if (seg_ + 2 >= path.size()) v = std::min(v, 0.6 * to_goal + 0.05);  // slow down to stop
  const double w = cfg_.k_heading * err;
  // Invert eq. 7 and eq. 8 as the person has learnt them: push to go, twist the handle the way
  // the base should turn (left, counter-clockwise seen from above, to turn left), by the turn
  // rate over the gain |K_r|. Turning needs the handle out of the dead band, as driving does.
  leader_command(v, w, dx_m, twist_left_rad);
}

void OperatorModel::leader_command(double v_mps, double w_radps, double& dx_m,
                                   double& twist_left_rad) const {
  const double span = cfg_.vb_outer_m - cfg_.vb_inner_m;
  dx_m = v_mps > 0.02 ? cfg_.vb_inner_m + 0.01 + v_mps * span / cfg_.k_v : 0.0;
  dx_m = std::min(dx_m, cfg_.vb_outer_m - 0.03);
  twist_left_rad = std::clamp(w_radps / std::fabs(cfg_.k_r), -0.5, 0.5);
}

void OperatorModel::creep_towards_object(const OperatorView& seen, double& dx_m,
                                         double& twist_left_rad) {
  // At the end of their route the person waits for the switch to arm mode. If it does not come
  // (the object on the screen sits a little off to the side of the arm), they creep towards it,
  // turning the arm to face it, as long as it is still comfortably ahead.
  if (++frames_at_route_end_ < cfg_.creep_after_frames) return;
  const double ahead = seen.object.x();
  if (!(ahead > cfg_.creep_min_ahead_m)) return;
  const double bearing = std::atan2(seen.object.y(), ahead);
  leader_command(cfg_.creep_mps, cfg_.k_heading * bearing, dx_m, twist_left_rad);
}

Eigen::Matrix<double, 6, 1> OperatorModel::hand_wrench(const OperatorView& v,
                                                       const Eigen::Vector3d& p_target,
                                                       const Eigen::Matrix3d& R_target,
                                                       double k_scale) const {
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = k_scale * cfg_.hand_k_Npm * (p_target - v.lra_p) - cfg_.hand_d_Nspm * v.lra_v;
  w.tail<3>() =
      k_scale * cfg_.hand_kr_Nmprad * rot_error(v.lra_R, R_target) - cfg_.hand_dr_Nmsprad * v.lra_w;
  return w;
}

OperatorAction OperatorModel::act(const OperatorView& now) {
  OperatorAction a;
  delayed_.push_back(now);
  while (delayed_.size() > delay_frames_ + 1) delayed_.pop_front();
  const OperatorView& seen = delayed_.front();  // what the person has taken in by now

  // Motor noise: slowly varying, multiplicative on the hand's intent (the person is not a
  // controller). Drawn every frame whatever the person sees, so frame k's noise depends on the
  // seed alone and the three conditions of one seed share it.
  std::normal_distribution<double> n(0.0, 1.0);
  noise_state_ = 0.995 * noise_state_ + 0.1 * sc_.operator_noise * n(motor_rng_);

  // Distraction: a blank of 1.5 s now and then; the hand holds its intent.
  if (cfg_.distraction && blank_left_ == 0) {
    std::bernoulli_distribution start(cfg_.distraction_rate_per_s / 1000.0);
    if (start(distraction_rng_)) {
      blank_left_ = static_cast<std::uint32_t>(cfg_.blank_s * 1000.0);
      ++blanks_;
    }
  }
  a.view_blank = blank_left_ > 0;
  if (blank_left_ > 0) --blank_left_;

  if (now.mode != last_mode_) {
    manip_stage_ = 0;
    stage_frames_ = 0;
    manip_R_ = now.lra_R;
    manip_goal_ = now.fra_tcp;
    last_mode_ = now.mode;
  }
  ++stage_frames_;

  if (now.mode == kModeNav) {
    if (!a.view_blank) {
      double dx = 0.0;
      double g = 0.0;
      navigation_intent(seen, dx, g);
      dx_m_ = dx * (1.0 + noise_state_);
      twist_left_rad_ = g * (1.0 + noise_state_);
    }
    const Eigen::Vector3d p = now.home_p + Eigen::Vector3d(dx_m_, 0.0, 0.0);
    // The hand turns the handle about the vertical (the LRA base +z, as the person sees it).
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(twist_left_rad_, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        now.home_R;
    a.wrench = hand_wrench(now, p, R, 1.0);
    return a;
  }
  if (now.mode != kModeManip) {
    // ALIGN, DROP, RETURN: the system moves the leader; the hand rests on it, lightly.
    a.wrench = hand_wrench(now, now.lra_p, now.lra_R, 0.0);
    return a;
  }
  // Manipulation: bring the follower's TCP to the object (first above it, then down), grasp,
  // lift, drop. The leader flange target is where the follower's flange should be.
  const Eigen::Vector3d tcp_to_flange = now.lra_p - now.fra_tcp;  // joint mirroring: same frames
  // Down to the grasp, a person aims the fingers at the upper half of the object, clear of the
  // stand it sits on (the fingertips reach about a centimetre below the TCP).
  Eigen::Vector3d tcp_goal = seen.object + Eigen::Vector3d(0.0, 0.0, 0.10);
  if (manip_stage_ >= 1) tcp_goal = seen.object + Eigen::Vector3d(0.0, 0.0, kGraspAboveCentre_m);
  if (manip_stage_ >= 3) tcp_goal = lift_goal_;
  // A person reaches smoothly: the goal the hand pulls to moves at a bounded speed, and not at
  // all while they cannot see (or the hand would lunge after the blank to catch up).
  const Eigen::Vector3d step = tcp_goal - manip_goal_;
  const double max_step = cfg_.reach_speed_mps * 0.001;
  if (!a.view_blank) manip_goal_ += step.norm() > max_step ? step * (max_step / step.norm()) : step;
  const double err = (now.fra_tcp - tcp_goal).norm();
  switch (manip_stage_) {
    case 0:
      if (err < 0.02 && stage_frames_ > 300) {
        manip_stage_ = 1;
        stage_frames_ = 0;
      }
      break;
    case 1:
      if (err < 0.012 && stage_frames_ > 300) {
        a.keys |= kKeyGrasp;  // the object is between the fingers
        manip_stage_ = 2;
        stage_frames_ = 0;
      }
      break;
    case 2:
      if (now.object_held && stage_frames_ > 500) {
        lift_goal_ = now.fra_tcp + Eigen::Vector3d(0.0, 0.0, 0.12);  // lift it clear of the stand
        manip_stage_ = 3;
        stage_frames_ = 0;
      } else if (!now.object_held && stage_frames_ > 3000) {
        a.keys |= kKeyGrasp;  // missed: open and try again
        manip_stage_ = 0;
        stage_frames_ = 0;
      }
      break;
    case 3:
      if (err < 0.03 && stage_frames_ > 500) {
        a.keys |= kKeyDrop;
        manip_stage_ = 4;
      }
      break;
    default:
      break;
  }
  (void)kTcpOffset_m;
  const Eigen::Vector3d p_target = manip_goal_ + tcp_to_flange;
  a.wrench = hand_wrench(now, a.view_blank ? now.lra_p : p_target, manip_R_, 1.0);
  return a;
}

}  // namespace harmoni::hal
