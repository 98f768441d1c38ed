#include "hal/target/lidar_sensors.hpp"

#include <utility>

namespace harmoni::hal {

LidarSensors::LidarSensors(const std::string& serial, const app::BasePose& start,
                           std::function<void(const std::string&)> say,
                           std::unique_ptr<MarkerFeed> camera)
    : start_(start), camera_(std::move(camera)) {
  ydlidar::DriverConfig c;
  c.path = serial;
  c.say = std::move(say);
  driver_ = std::make_unique<ydlidar::Driver>(c);
}

std::string LidarSensors::open() {
  if (std::string e = driver_->start(); !e.empty()) return "lidar: " + e;
  if (camera_) {
    if (std::string e = camera_->open(); !e.empty()) {
      driver_->stop();
      return e;
    }
  }
  return {};
}

void LidarSensors::read(std::uint64_t frame, app::CycleInput& in) {
  if (frame == 0) {
    in.has_base_pose = true;
    in.base_pose = start_;
  }
  in.has_scan = driver_->take(ydlidar::Driver::now_ns(), in.scan);
  if (camera_) in.has_marker = camera_->take(in.marker);
}

std::string LidarSensors::describe() const {
  return std::string("sensors: the YDLidar X4 (hal/ydlidar); ") +
         (camera_ ? "the eye-in-hand camera's markers (hal/vision/marker_camera)"
                  : "no camera: built without vision") +
         "; the base pose fixed once at the scenario's start, then the Hunter's odometry";
}

std::vector<std::string> LidarSensors::status_lines() const {
  std::vector<std::string> lines = {describe(), driver_->status_line(), driver_->device_line()};
  if (camera_) {
    for (std::string& l : camera_->status_lines()) lines.push_back(std::move(l));
  }
  return lines;
}

}  // namespace harmoni::hal
