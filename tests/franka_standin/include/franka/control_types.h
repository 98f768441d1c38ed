#pragma once
// Stand-in for libfranka 0.9.2 include/franka/control_types.h: the torque command only. Left out:
// JointPositions, JointVelocities, CartesianPose, CartesianVelocities, ControllerMode.
#include <array>
#include <initializer_list>

namespace franka {

enum class RealtimeConfig { kEnforce, kIgnore };

struct Finishable {
  bool motion_finished = false;
};

class Torques : public Finishable {
 public:
  Torques(const std::array<double, 7>& torques) noexcept;  // NOLINT(google-explicit-constructor)
  // Throws std::invalid_argument unless exactly 7 values.
  Torques(std::initializer_list<double> torques);  // NOLINT(google-explicit-constructor)

  std::array<double, 7> tau_J{};  // NOLINT(readability-identifier-naming)
};

inline Torques MotionFinished(Torques command) noexcept {  // NOLINT(readability-identifier-naming)
  command.motion_finished = true;
  return command;
}

}  // namespace franka
