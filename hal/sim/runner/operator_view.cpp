#include "hal/sim/runner/operator_view.hpp"

#include "firmware/arm/haptic_laws.hpp"
#include "firmware/modes/poses.hpp"
#include "generated/panda_kinematics.hpp"
#include "hal/sim/mujoco/arm_plant.hpp"

namespace harmoni::hal {
namespace {

Eigen::Vector3d world_to_frame(const sim::FramePose& f, const Eigen::Vector3d& w) {
  return f.R.transpose() * (w - f.p);
}

}  // namespace

LeaderHome leader_home() {
  gen::panda::Pose home;
  gen::panda::Jacobian J;
  gen::panda::pose_jacobian_flange(arm::to_vec7(modes::kLraHome_rad), home, J);
  LeaderHome h;
  h.p_m = home.p;
  h.R = home.R;
  return h;
}

OperatorView operator_view(const sim::ArmPlant& plant, const app::ArmState& lra, std::uint8_t mode,
                           const sim::Pose2D& base, double base_v_mps, const LeaderHome& home) {
  OperatorView view;
  view.mode = mode;
  view.base_x_m = base.x_m;
  view.base_y_m = base.y_m;
  view.base_yaw_rad = base.yaw_rad;
  view.base_v_mps = base_v_mps;
  gen::panda::Pose lra_fl;
  gen::panda::Jacobian J_lra;
  gen::panda::pose_jacobian_flange(arm::to_vec7(lra.q_rad), lra_fl, J_lra);
  const arm::Vec6 twist = J_lra * arm::to_vec7(lra.dq_radps);
  view.lra_p = lra_fl.p;
  view.lra_R = lra_fl.R;
  view.lra_v = twist.head<3>();
  view.lra_w = twist.tail<3>();
  view.home_p = home.p_m;
  view.home_R = home.R;
  const sim::FramePose fra_base = plant.arm_base_pose(sim::Arm::kFra);
  view.fra_tcp = world_to_frame(fra_base, plant.fra_tcp_pose().p);
  view.object = world_to_frame(fra_base, plant.object_position());
  view.object_held = plant.object_held();
  return view;
}

}  // namespace harmoni::hal
