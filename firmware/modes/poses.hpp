#pragma once
// Fixed joint configurations and mounting transforms of the HARMONI setup.
#include <array>

namespace harmoni::modes {

using JointArray = std::array<double, 7>;

// Franka's "ready" pose: the leader's home (its navigation neutral) and the follower's carry pose.
inline constexpr JointArray kLraHome_rad = {0.0, -0.785398163397, 0.0,           -2.35619449019,
                                            0.0, 1.57079632679,   0.785398163397};
inline constexpr JointArray kFraCarry_rad = kLraHome_rad;
// The follower over the bin fixed on the base, to its left and behind the arm's base.
inline constexpr JointArray kFraBin_rad = {1.9, 0.25, 0.0, -1.9, 0.0, 2.15, 0.785398163397};
// The eye-in-hand camera's offset on the FRA flange comes from the robot file through the
// parameters arm.fra.camera_x/y/z (hal/robot/hunter-panda.toml).

}  // namespace harmoni::modes
