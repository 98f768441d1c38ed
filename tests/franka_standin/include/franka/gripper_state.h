#pragma once
// Stand-in for libfranka 0.9.2 include/franka/gripper_state.h (operator<< left out).
#include <cstdint>

#include "franka/duration.h"

namespace franka {

struct GripperState {
  double width{};
  double max_width{};
  bool is_grasped{};
  uint16_t temperature{};
  Duration time{};
};

}  // namespace franka
