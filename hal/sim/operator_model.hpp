#pragma once
// A seeded model of the person holding the leader (DESIGN §6). The hand is an impedance coupled
// to the LRA flange: it pulls the flange towards where the person wants it and yields to the
// haptic forces the way a compliant hand does. Intent comes from what the person sees, with a
// reaction delay and noise: in navigation they follow their own route through the room (one that
// avoids every obstacle, the unknown ones included); in manipulation they bring the follower's
// gripper to the object, press `g` when it is between the fingers and `o` once it is held.
// Distraction blanks their view for 1.5 s at random times: the hand then holds still. The blanks
// come from a random stream of their own, so the motor noise of one seed is the same in every
// condition.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "hal/sim/scenario.hpp"

namespace harmoni::hal {

struct OperatorView {
  std::uint8_t mode = 0;  // modes::Mode as the notifications tell it
  double base_x_m = 0.0, base_y_m = 0.0, base_yaw_rad = 0.0, base_v_mps = 0.0;
  // The leader's flange in the LRA base frame, and its home.
  Eigen::Vector3d lra_p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d lra_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d lra_v = Eigen::Vector3d::Zero();  // flange linear velocity
  Eigen::Vector3d lra_w = Eigen::Vector3d::Zero();  // flange angular velocity
  Eigen::Vector3d home_p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d home_R = Eigen::Matrix3d::Identity();
  // The follower's TCP and the object in the FRA base frame (seen on the cameras).
  Eigen::Vector3d fra_tcp = Eigen::Vector3d::Zero();
  Eigen::Vector3d object = Eigen::Vector3d::Zero();
  bool object_held = false;
};

struct OperatorAction {
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();  // on the flange
  std::uint8_t keys = 0;
  bool view_blank = false;
  std::array<double, 6> wrench_array() const {
    return {wrench[0], wrench[1], wrench[2], wrench[3], wrench[4], wrench[5]};
  }
};

struct OperatorConfig {
  double hand_k_Npm = 300.0;  // hand stiffness: how hard the person holds the flange
  double hand_d_Nspm = 25.0;
  double hand_kr_Nmprad = 6.0;
  double hand_dr_Nmsprad = 0.6;
  double cruise_mps = 0.35;
  double lookahead_m = 0.9;
  double k_heading = 1.2;  // desired turn rate per radian of heading error
  bool distraction = false;
  double distraction_rate_per_s = 1.0 / 15.0;
  double blank_s = 1.5;
  double reach_speed_mps = 0.08;  // how fast the person moves the gripper towards the object
  // At the route's end without a switch to arm mode: after this long, creep towards the object
  // (at creep_mps, turning the arm to face it) while it is more than creep_min_ahead_m ahead.
  std::uint32_t creep_after_frames = 2000;
  double creep_mps = 0.06;
  double creep_min_ahead_m = 0.26;
  // Matches the firmware's defaults (teleop.*): the person has learnt the mapping.
  double vb_inner_m = 0.05, vb_outer_m = 0.4, k_v = 0.5, k_r = -1.0;
};

class OperatorModel {
 public:
  OperatorModel(const Scenario& sc, const OperatorConfig& cfg, std::uint64_t seed);
  // Called once per 1 ms frame.
  OperatorAction act(const OperatorView& v);
  bool finished_route() const { return route_done_; }
  std::uint32_t blanks() const { return blanks_; }
  // The hand's current motor noise (relative, multiplies its intent).
  double motor_noise() const { return noise_state_; }

 private:
  void navigation_intent(const OperatorView& seen, double& dx_m, double& twist_left_rad);
  void creep_towards_object(const OperatorView& seen, double& dx_m, double& twist_left_rad);
  // Inverts eq. 7 and eq. 8 as the person has learnt them: a speed and a turn rate to a push
  // (out of the dead band) and a twist of the handle.
  void leader_command(double v_mps, double w_radps, double& dx_m, double& twist_left_rad) const;
  Eigen::Matrix<double, 6, 1> hand_wrench(const OperatorView& v, const Eigen::Vector3d& p_target,
                                          const Eigen::Matrix3d& R_target, double k_scale) const;

  Scenario sc_;
  OperatorConfig cfg_;
  std::mt19937_64 motor_rng_;        // motor noise, one draw every frame
  std::mt19937_64 distraction_rng_;  // when the blanks start (distraction condition only)
  std::deque<OperatorView> delayed_;
  std::size_t delay_frames_;
  std::size_t seg_ = 0;
  bool route_done_ = false;
  std::uint32_t frames_at_route_end_ = 0;
  double noise_state_ = 0.0;
  std::uint32_t blank_left_ = 0;
  std::uint32_t blanks_ = 0;
  // The hand's current intent, held through blanks.
  double dx_m_ = 0.0;
  double twist_left_rad_ = 0.0;  // counter-clockwise seen from above
  int manip_stage_ = 0;
  std::uint32_t stage_frames_ = 0;
  Eigen::Matrix3d manip_R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d manip_goal_ = Eigen::Vector3d::Zero();  // the TCP goal, moved at hand speed
  Eigen::Vector3d lift_goal_ = Eigen::Vector3d::Zero();   // where the grasped object is lifted to
  std::uint8_t last_mode_ = 0;
};

}  // namespace harmoni::hal
