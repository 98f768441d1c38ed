// Builds the built-in robot's camera as harmoni-fw --robot does (hal/target/robot_camera) on the
// device given, opens it and prints the result: linked like harmoni-fw's camera, so a ctest can
// check that the camera's code loads no imgcodecs, and another that a missing device is said.
#include <cstdio>
#include <string>

#include "hal/robot/robot_description.hpp"
#include "hal/target/robot_camera.hpp"

int main(int argc, char** argv) {
  harmoni::hal::RobotDescription robot = harmoni::hal::builtin_robot();
  if (argc > 1) robot.devices.cameras = {argv[1]};
  std::string e;
  const auto cam = harmoni::hal::make_robot_camera(robot, nullptr, e);
  if (!cam) {
    std::printf("%s\n", e.empty() ? "no camera: built without vision" : e.c_str());
    return 1;
  }
  std::printf("%s\n", cam->describe().c_str());
  e = cam->open();
  std::printf("%s\n", e.empty() ? "open" : e.c_str());
  return e.empty() ? 0 : 1;
}
