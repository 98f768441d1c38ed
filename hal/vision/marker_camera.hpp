#pragma once
// The robot's eye-in-hand camera as a marker feed (issue 14; hal/target/sensors.hpp MarkerFeed):
// a worker thread at normal priority (SCHED_OTHER, set explicitly: never the executive's
// SCHED_FIFO) grabs grey frames from a FrameSource (the V4L2 camera on devices.cameras[0], or
// rendered frames in the tests), runs the MarkerDetector and publishes the newest detection
// through a wait-free Mailbox (hal/franka/mailbox.hpp). The executive takes it in read().
//
// What the core gets matches the simulator's rendered camera (hal/sim/runner/sim_world.cpp):
// marker_id, and the object's centre in the camera frame (x right, y down, z out of the lens,
// metres), half the object's side behind the sticker (SimCamera::object_in_camera).
//
// A device that fails (unplugged, a grab error, no frame for a second) is said once, closed and
// reopened once a second; the run goes on without markers. A frame that does not decode is
// counted and skipped (the first one said). The camera missing at the start refuses the run, as
// a missing lidar does (open()).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hal/franka/mailbox.hpp"
#include "hal/target/sensors.hpp"
#include "hal/vision/marker_detector.hpp"
#include "hal/vision/v4l2_capture.hpp"

namespace harmoni::hal::vision {

// Grey frames from somewhere. Used by the camera's worker thread only.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::string open() = 0;  // "" or why the device cannot stream
  // Waits up to timeout_ms: "" and a frame, or why not and `failure` says which kind.
  virtual std::string grab(V4l2Frame& out, int timeout_ms, GrabFailure& failure) = 0;
  virtual void close() = 0;
  virtual std::string name() const = 0;  // "/dev/video0"
};

// The V4L2 device at the robot file's size.
class V4l2FrameSource : public FrameSource {
 public:
  V4l2FrameSource(std::string device, int width_px, int height_px)
      : device_(std::move(device)), width_px_(width_px), height_px_(height_px) {}
  std::string open() override { return cap_.open(device_, width_px_, height_px_); }
  std::string grab(V4l2Frame& out, int timeout_ms, GrabFailure& failure) override {
    std::string e = cap_.grab(out, timeout_ms);
    failure = cap_.last_failure();
    return e;
  }
  void close() override { cap_.close(); }
  std::string name() const override { return device_; }

 private:
  std::string device_;
  int width_px_, height_px_;
  V4l2Capture cap_;
};

struct MarkerCameraConfig {
  Intrinsics cam;     // the calibration file's, or the robot file's [camera] without distortion
  MarkerSpec marker;  // the robot file's [marker]
  std::string intrinsics_from;  // for describe(): "cam.yaml" or "the robot file's [camera]"
  double object_half_m = 0.02;  // half the object's side (DESIGN §6: the 4 cm object)
  int grab_timeout_ms = 100;    // one wait for a frame
  std::uint64_t stall_ns = 1000000000u;         // no frame this long: the device is failing
  std::uint64_t reopen_ns = 1000000000u;        // retry opening this often
  std::uint64_t frame_period_ns = 1000000u;     // the core's frame (1 kHz): age_frames' unit
  std::function<void(const std::string&)> say;  // from the worker thread; may be empty
};

struct MarkerCameraCounters {
  bool connected = false;
  std::uint64_t frames = 0, detections = 0, no_marker = 0, other_id = 0, rejected = 0;
  std::uint64_t decode_errors = 0, device_errors = 0, reopens = 0;
  std::uint64_t last_capture_ns = 0;  // CLOCK_MONOTONIC; 0 before the first frame
};

class MarkerCamera : public MarkerFeed {
 public:
  MarkerCamera(std::unique_ptr<FrameSource> source, const MarkerCameraConfig& cfg);
  ~MarkerCamera() override;
  MarkerCamera(const MarkerCamera&) = delete;
  MarkerCamera& operator=(const MarkerCamera&) = delete;

  std::string open() override;  // "camera: /dev/video0: ..." when it cannot stream
  void stop();
  bool take(app::MarkerDetection& out) override;  // executive side, wait-free
  std::string describe() const override;
  std::vector<std::string> status_lines() const override;
  MarkerCameraCounters counters() const;

  static std::uint64_t now_ns();  // CLOCK_MONOTONIC (the clock of UVC timestamps)

 private:
  struct Published {
    std::uint64_t seq = 0;
    std::uint64_t capture_ns = 0;
    app::MarkerDetection marker;
  };
  void run();
  void on_frame(const V4l2Frame& f);
  void lost(const std::string& why);
  void say(const std::string& m) const;
  bool wait_ns(std::uint64_t ns);  // false when stopping

  std::unique_ptr<FrameSource> source_;
  MarkerCameraConfig cfg_;
  MarkerDetector detector_;
  Mailbox<Published> box_;
  std::uint64_t published_seq_ = 0;  // the worker's
  std::uint64_t taken_seq_ = 0;      // the executive's

  std::atomic<bool> connected_{false};
  std::atomic<std::uint64_t> frames_{0}, detections_{0}, no_marker_{0}, other_id_{0}, rejected_{0},
      decode_errors_{0}, device_errors_{0}, reopens_{0}, last_capture_ns_{0};
  bool bad_frame_said_ = false;  // the worker's
  mutable std::mutex text_mu_;
  std::string last_error_;  // under text_mu_

  std::mutex stop_mu_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace harmoni::hal::vision
