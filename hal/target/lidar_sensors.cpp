#include "hal/target/lidar_sensors.hpp"

#include <utility>

namespace harmoni::hal {

LidarSensors::LidarSensors(const std::string& serial, const app::BasePose& start,
                           std::function<void(const std::string&)> say)
    : start_(start) {
  ydlidar::DriverConfig c;
  c.path = serial;
  c.say = std::move(say);
  driver_ = std::make_unique<ydlidar::Driver>(c);
}

std::string LidarSensors::open() {
  if (std::string e = driver_->start(); !e.empty()) return "lidar: " + e;
  return {};
}

void LidarSensors::read(std::uint64_t frame, app::CycleInput& in) {
  if (frame == 0) {
    in.has_base_pose = true;
    in.base_pose = start_;
  }
  in.has_scan = driver_->take(ydlidar::Driver::now_ns(), in.scan);
}

std::string LidarSensors::describe() const {
  return "sensors: the YDLidar X4 (hal/ydlidar); no camera yet; the base pose fixed once at the "
         "scenario's start, then the Hunter's odometry";
}

std::vector<std::string> LidarSensors::status_lines() const {
  return {describe(), driver_->status_line(), driver_->device_line()};
}

}  // namespace harmoni::hal
