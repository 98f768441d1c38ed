#pragma once
// The simulator's eye-in-hand camera as images (issue 14): each capture renders what the camera
// sees (scene_render.hpp: the room's walls, the boxes, the stand, the object with its ArUco
// sticker, noise, blur and exposure per seed) and runs the same MarkerDetector the robot runs,
// on a worker thread of its own, outside the 1 kHz core. The world hands the result to the core
// at a fixed frame after the capture (the next capture), so what the core sees never depends on
// how fast the worker was: the run is deterministic, and the trace records what it consumed.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "hal/sim/scenario.hpp"
#include "hal/vision/marker_detector.hpp"
#include "hal/vision/scene_render.hpp"

namespace harmoni::hal::vision {

struct WorldPose {
  double p_m[3] = {0, 0, 0};
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, columns are the frame's axes
};

struct SimCameraConfig {
  Intrinsics cam;
  MarkerSpec marker;            // what the detector looks for (the robot file's)
  int printed_id = -1;          // the id on the object (the scenario's); -1: marker.id
  double object_size_m = 0.04;  // the cube the sticker covers one face of
  double stand_half_m = 0.05;   // the stand's half width (its top is the scenario's object_z_m)
  // The face the sticker is on, in the object's frame (a unit axis: {-1, 0, 0} is its -x face);
  // the sticker's up (its printed image's y) is the object's +z, or +x on the top face.
  double face[3] = {-1, 0, 0};
  RenderEffects effects{1.0, 0.6, 0.0, 0.0, 2.0, 0};
  std::uint64_t seed = 1;
};

struct SimCameraStats {
  std::uint64_t captures = 0, rendered = 0, detected = 0, rejected = 0, other_id = 0, late = 0;
};

class SimCamera {
 public:
  // "" or why the configuration cannot be rendered (an id the dictionary does not have).
  static std::string check(const SimCameraConfig& cfg);
  SimCamera(const Scenario& sc, const SimCameraConfig& cfg);
  ~SimCamera();
  SimCamera(const SimCamera&) = delete;
  SimCamera& operator=(const SimCamera&) = delete;

  // A frame captured at `capture_ns` with the camera and the object at these world poses; the
  // worker renders and detects it. A capture while the previous one is pending waits for it.
  void capture(std::uint64_t capture_ns, const WorldPose& camera, const WorldPose& object);
  // The newest capture's result (waits for the worker); kNoMarker before any capture.
  MarkerPose collect();
  // Paced runs (real time): the result only if the worker has finished, never waiting. When it
  // has not (counted in stats().late) that camera frame gives the core nothing and starts no
  // capture; the result comes at the next camera frame, one period older.
  bool try_collect(MarkerPose& out);
  bool idle();  // no capture pending: capture() would not wait
  // The marker's centre in the world for an object pose, and its rotation (columns x, y, z).
  WorldPose marker_pose(const WorldPose& object) const;
  // The object's centre from a detected marker pose in the camera frame: the sticker's face
  // lies half the cube's side from it, along the marker's -z.
  static void object_in_camera(const MarkerPose& m, double half_size_m, double out_m[3]);
  // What the core is given for a detection (the rendered camera's and the robot's camera
  // feed's): the id, the object's centre in the camera frame, the reprojection error. The age
  // is the caller's (each has its own clock).
  static app::MarkerDetection core_detection(const MarkerPose& m, double half_size_m);

  const SimCameraStats& stats() const { return stats_; }

 private:
  void run();
  MarkerPose process(std::uint64_t capture_ns, const WorldPose& camera, const WorldPose& object);

  SimCameraConfig cfg_;
  RenderScene scene_;
  SceneRenderer renderer_;
  MarkerDetector detector_;
  std::vector<std::uint8_t> image_;
  SimCameraStats stats_;

  std::mutex mu_;
  std::condition_variable cv_;
  bool pending_ = false, done_ = true, quit_ = false;
  bool rendered_ = false;  // the worker's, read under mu_
  std::uint64_t job_ns_ = 0, job_index_ = 0;
  WorldPose job_camera_, job_object_;
  MarkerPose result_;
  std::thread worker_;
};

}  // namespace harmoni::hal::vision
