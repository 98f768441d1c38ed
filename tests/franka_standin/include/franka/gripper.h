#pragma once
// Stand-in for libfranka 0.9.2 include/franka/gripper.h. All calls block as the real ones do.
#include <cstdint>
#include <memory>
#include <string>

#include "franka/gripper_state.h"

namespace franka {

class Gripper {
 public:
  using ServerVersion = uint16_t;

  // Throws NetworkException when nothing answers at the address.
  explicit Gripper(const std::string& franka_address);
  Gripper(Gripper&& gripper) noexcept;
  Gripper& operator=(Gripper&& gripper) noexcept;
  ~Gripper() noexcept;
  Gripper(const Gripper&) = delete;
  Gripper& operator=(const Gripper&) = delete;

  bool homing() const;
  bool grasp(double width, double speed, double force, double epsilon_inner = 0.005,
             double epsilon_outer = 0.005) const;
  bool move(double width, double speed) const;
  bool stop() const;
  GripperState readOnce() const;
  ServerVersion serverVersion() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace franka
