#pragma once
// The robot's eye-in-hand camera for harmoni-fw --robot (issue 14): devices.cameras[0] at the
// robot file's [camera] size, the intrinsics from [camera].calibration_file if set (else the
// [camera] numbers without distortion), and the [marker] dictionary, id and size, as a
// MarkerFeed (hal/vision/marker_camera.hpp). Not opened here: LidarSensors::open() does.
#include <functional>
#include <memory>
#include <string>

#include "hal/robot/robot_description.hpp"
#include "hal/target/sensors.hpp"

namespace harmoni::hal {

// The camera, or nullptr: with `error` saying why (no camera listed, a calibration file that
// does not load or is for another image size), or with `error` empty when built without
// vision (HARMONI_VISION off: the run has no camera and says so).
std::unique_ptr<MarkerFeed> make_robot_camera(const RobotDescription& robot,
                                              std::function<void(const std::string&)> say,
                                              std::string& error);

}  // namespace harmoni::hal
