#pragma once
// Stand-in for libfranka 0.9.2 include/franka/errors.h: the 41 flags as `const bool&` members
// bound to a private array, in the real order. Left out: operator<<(std::ostream&, const Errors&).
#include <array>
#include <cstddef>
#include <string>

// The flags in libfranka 0.9.2's order (the stand-in's implementation maps names to indices).
#define FRANKA_STANDIN_ERROR_FLAGS(X)                            \
  X(joint_position_limits_violation)                             \
  X(cartesian_position_limits_violation)                         \
  X(self_collision_avoidance_violation)                          \
  X(joint_velocity_violation)                                    \
  X(cartesian_velocity_violation)                                \
  X(force_control_safety_violation)                              \
  X(joint_reflex)                                                \
  X(cartesian_reflex)                                            \
  X(max_goal_pose_deviation_violation)                           \
  X(max_path_pose_deviation_violation)                           \
  X(cartesian_velocity_profile_safety_violation)                 \
  X(joint_position_motion_generator_start_pose_invalid)          \
  X(joint_motion_generator_position_limits_violation)            \
  X(joint_motion_generator_velocity_limits_violation)            \
  X(joint_motion_generator_velocity_discontinuity)               \
  X(joint_motion_generator_acceleration_discontinuity)           \
  X(cartesian_position_motion_generator_start_pose_invalid)      \
  X(cartesian_motion_generator_elbow_limit_violation)            \
  X(cartesian_motion_generator_velocity_limits_violation)        \
  X(cartesian_motion_generator_velocity_discontinuity)           \
  X(cartesian_motion_generator_acceleration_discontinuity)       \
  X(cartesian_motion_generator_elbow_sign_inconsistent)          \
  X(cartesian_motion_generator_start_elbow_invalid)              \
  X(cartesian_motion_generator_joint_position_limits_violation)  \
  X(cartesian_motion_generator_joint_velocity_limits_violation)  \
  X(cartesian_motion_generator_joint_velocity_discontinuity)     \
  X(cartesian_motion_generator_joint_acceleration_discontinuity) \
  X(cartesian_position_motion_generator_invalid_frame)           \
  X(force_controller_desired_force_tolerance_violation)          \
  X(controller_torque_discontinuity)                             \
  X(start_elbow_sign_inconsistent)                               \
  X(communication_constraints_violation)                         \
  X(power_limit_violation)                                       \
  X(joint_p2p_insufficient_torque_for_planning)                  \
  X(tau_j_range_violation)                                       \
  X(instability_detected)                                        \
  X(joint_move_in_wrong_direction)                               \
  X(cartesian_spline_motion_generator_violation)                 \
  X(joint_via_motion_generator_planning_joint_limit_violation)   \
  X(base_acceleration_initialization_timeout)                    \
  X(base_acceleration_invalid_reading)

namespace franka {

struct Errors {
 private:
  std::array<bool, 41> errors_{};

 public:
  Errors();
  Errors(const Errors& other);
  Errors& operator=(Errors other);
  explicit Errors(const std::array<bool, 41>& errors);

  explicit operator bool() const noexcept;
  // The set flags' names, e.g. "[joint_reflex, power_limit_violation]".
  explicit operator std::string() const;

#define FRANKA_STANDIN_DECLARE_FLAG(name) const bool& name;
  FRANKA_STANDIN_ERROR_FLAGS(FRANKA_STANDIN_DECLARE_FLAG)
#undef FRANKA_STANDIN_DECLARE_FLAG
};

}  // namespace franka
