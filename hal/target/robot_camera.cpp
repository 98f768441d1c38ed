#include "hal/target/robot_camera.hpp"

#include <utility>

#if HARMONI_VISION
#include "hal/vision/camera_calibration.hpp"
#include "hal/vision/marker_camera.hpp"
#endif

namespace harmoni::hal {

#if HARMONI_VISION
// The eye-in-hand camera (devices.cameras[0]) at the robot file's size, its intrinsics from the
// calibration file if the robot file names one, else [camera] without distortion.
std::unique_ptr<MarkerFeed> make_robot_camera(const RobotDescription& robot,
                                              std::function<void(const std::string&)> say,
                                              std::string& error) {
  error.clear();
  if (robot.devices.cameras.empty()) {
    error = "camera: the robot file lists no camera (devices.cameras)";
    return nullptr;
  }
  vision::MarkerCameraConfig c;
  const auto& rc = robot.camera;
  c.cam = {rc.fx_px, rc.fy_px, rc.cx_px, rc.cy_px, {}, rc.width_px, rc.height_px};
  c.intrinsics_from = "the robot file's [camera], no distortion";
  if (!rc.calibration_file.empty()) {
    const vision::CalibrationLoad cl = vision::load_calibration(rc.calibration_file);
    if (!cl.ok) {
      error = "camera: " + cl.error;
      return nullptr;
    }
    if (cl.cam.width_px != rc.width_px || cl.cam.height_px != rc.height_px) {
      error = "camera: " + rc.calibration_file + " is for " + std::to_string(cl.cam.width_px) +
              "x" + std::to_string(cl.cam.height_px) + " images, the robot file's camera is " +
              std::to_string(rc.width_px) + "x" + std::to_string(rc.height_px);
      return nullptr;
    }
    c.cam = cl.cam;
    c.intrinsics_from = rc.calibration_file;
  }
  c.marker = {robot.marker.dictionary_index(), robot.marker.id, robot.marker.size_m};
  c.say = std::move(say);
  return std::make_unique<vision::MarkerCamera>(
      std::make_unique<vision::V4l2FrameSource>(robot.devices.cameras[0], rc.width_px,
                                                rc.height_px),
      c);
}
#else
std::unique_ptr<MarkerFeed> make_robot_camera(const RobotDescription& robot,
                                              std::function<void(const std::string&)> say,
                                              std::string& error) {
  (void)robot, (void)say;
  error.clear();
  return nullptr;
}
#endif

}  // namespace harmoni::hal
