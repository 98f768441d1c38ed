#pragma once
// The robot backend's inputs besides the arms and the base (DESIGN §4): the lidar, the camera's
// marker detections and the base pose fix, and the operator's station. On the robot these are
// drivers (the sensors issue); until they land, the simulated world provides them through these
// same interfaces (hal/sim/bench), and the README says which inputs are real.
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"

namespace harmoni::hal {

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  // Before the first frame: opens the devices. "" or what failed.
  virtual std::string open() = 0;
  // Executive side, wait-free: puts what arrived since the last frame into `in` (has_scan and
  // scan, has_marker and marker, has_base_pose and base_pose).
  virtual void read(std::uint64_t frame, app::CycleInput& in) = 0;
  // Executive side, wait-free: the core's answer to the frame (a simulated world places its
  // base where the core's odometry puts it).
  virtual void observe(const app::CycleOutput& out) { (void)out; }
  // One line per input for the start-up banner and `harmoni ctl status`:
  // "lidar: simulated ray cast (scenario paper)".
  virtual std::string describe() const = 0;
  // Every line for `harmoni ctl status` (thread-safe: the host link's thread asks): describe()
  // and, for a real device, its counters.
  virtual std::vector<std::string> status_lines() const { return {describe()}; }
};

// The robot's marker detections from its eye-in-hand camera (hal/vision/marker_camera.hpp on
// the robot): a worker thread of its own captures and detects; the executive takes the newest.
class MarkerFeed {
 public:
  virtual ~MarkerFeed() = default;
  // Before the first frame: opens the camera and starts the worker. "" or what failed.
  virtual std::string open() = 0;
  // Executive side, wait-free: true and the detection when one arrived since the last call.
  virtual bool take(app::MarkerDetection& out) = 0;
  virtual std::string describe() const = 0;
  virtual std::vector<std::string> status_lines() const = 0;  // thread-safe
};

// Where the operator's keys and the visual flag live. On the robot the keys arrive over the host
// link (`harmoni ctl key o`) and the loop merges them; a station adds its own (the simulated
// operator of the hardware-in-the-loop run presses them here) and sees every frame's output.
class OperatorStation {
 public:
  virtual ~OperatorStation() = default;
  virtual std::uint8_t keys(std::uint64_t frame) = 0;  // executive side, wait-free
  virtual void show(const app::CycleOutput& out) = 0;  // executive side, wait-free
};

}  // namespace harmoni::hal
