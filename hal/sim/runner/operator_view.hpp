#pragma once
// What the simulated operator sees (hal/sim/operator_model.hpp), assembled from the MuJoCo plant:
// the leader's flange and its twist in the LRA base frame, the follower's TCP and the object in
// the FRA base frame (the cameras), the base as the person sees it. One function for `harmoni
// sim` (SimWorld) and the hardware-in-the-loop bench (hal/sim/bench), so both operators see the
// same things.
#include <Eigen/Core>
#include <cstdint>

#include "firmware/app/cycle_io.hpp"
#include "hal/sim/hunter_emulator.hpp"
#include "hal/sim/operator_model.hpp"

namespace harmoni::sim {
class ArmPlant;
}

namespace harmoni::hal {

// The leader's flange at its home joints (modes::kLraHome_rad), in the LRA base frame.
struct LeaderHome {
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};
LeaderHome leader_home();

// The view for one frame: `lra` is the leader state the core gets this frame, `mode` the mode
// the notifications announced, `base` and `base_v_mps` the base as the person sees it.
OperatorView operator_view(const sim::ArmPlant& plant, const app::ArmState& lra, std::uint8_t mode,
                           const sim::Pose2D& base, double base_v_mps, const LeaderHome& home);

}  // namespace harmoni::hal
