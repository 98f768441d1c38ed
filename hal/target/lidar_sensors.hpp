#pragma once
// The robot's sensor source (hal/target/sensors.hpp) with the YDLidar X4 on the robot file's
// devices.lidar_serial: revolutions from the driver's mailbox become the core's scans (none
// while the lidar is stale, so the core's scan age grows: near-obstacle speed, then a stop).
// The eye-in-hand camera's marker detections from a MarkerFeed (hal/vision/marker_camera.hpp in
// a vision build; none without it: "no camera: built without vision"); the base pose fixed once
// at the start, then the Hunter's odometry.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hal/target/sensors.hpp"
#include "hal/ydlidar/ydlidar_driver.hpp"

namespace harmoni::hal {

class LidarSensors : public SensorSource {
 public:
  LidarSensors(const std::string& serial, const app::BasePose& start,
               std::function<void(const std::string&)> say,
               std::unique_ptr<MarkerFeed> camera = nullptr);
  // Opens the lidar, then the camera: a clear error if either is missing or silent.
  std::string open() override;
  void read(std::uint64_t frame, app::CycleInput& in) override;
  std::string describe() const override;
  std::vector<std::string> status_lines() const override;
  const ydlidar::Driver& driver() const { return *driver_; }

 private:
  std::unique_ptr<ydlidar::Driver> driver_;
  app::BasePose start_;
  std::unique_ptr<MarkerFeed> camera_;
};

}  // namespace harmoni::hal
