#pragma once
// Stand-in for libfranka 0.9.2 include/franka/log.h. RobotCommand keeps only the torques (the real
// one also holds the four motion-generator commands).
#include "franka/control_types.h"
#include "franka/robot_state.h"

namespace franka {

struct RobotCommand {
  Torques torques{0, 0, 0, 0, 0, 0, 0};
};

struct Record {
  RobotState state;
  RobotCommand command;
};

}  // namespace franka
