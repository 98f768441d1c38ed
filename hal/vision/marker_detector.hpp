#pragma once
// Marker detection and pose (issue 14): one ArUco marker of a known dictionary, id and size in
// an image from a calibrated camera. The OpenCV 4.6 API (cv::aruco free functions, cv::Ptr
// dictionary and parameters, ../shared/reference/aruco-opencv46.md) stays inside
// marker_detector.cpp, so a later OpenCV (ArucoDetector) changes one file.
#include <cstdint>
#include <memory>
#include <string>

#include "hal/vision/camera_model.hpp"

namespace harmoni::hal::vision {

enum class DetectStatus : std::uint8_t {
  kDetected,      // the expected id, pose estimated and plausible
  kNoMarker,      // no marker of the dictionary in the image
  kOtherIdOnly,   // markers seen, none with the expected id
  kPoseRejected,  // the expected id, but its pose fails the checks (reprojection, size, depth)
  kBadImage,      // the frame itself is unusable (truncated, wrong size, no data)
};
const char* detect_status_name(DetectStatus s);

struct MarkerPose {
  DetectStatus status = DetectStatus::kNoMarker;
  std::string why;  // for everything but kDetected: one sentence saying what was wrong
  int id = -1;      // the expected id when detected
  // Marker frame in the camera frame (OpenCV: x right, y down, z out of the lens): marker centre
  // and rotation (row-major; columns are the marker's x, y and z = out of its face).
  double t_m[3] = {0, 0, 0};
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double reprojection_px = 0.0;  // RMS distance of the four corners from the pose's projection
  double side_px = 0.0;          // mean side length in the image
  std::uint64_t capture_ns = 0;  // the frame's capture time, passed through
  int ids_seen = 0;              // markers of the dictionary in the image (any id)
};

struct DetectorLimits {
  double max_reprojection_px = 1.5;  // above: the quad is not the planar square it claims to be
  double min_side_px = 8.0;          // below: the bits cannot have been read reliably
};

class MarkerDetector {
 public:
  MarkerDetector(const Intrinsics& cam, const MarkerSpec& marker, const DetectorLimits& lim = {});
  ~MarkerDetector();
  MarkerDetector(const MarkerDetector&) = delete;
  MarkerDetector& operator=(const MarkerDetector&) = delete;

  // Never throws on a bad image: the status and `why` say what was wrong.
  MarkerPose detect(const ImageView& image, std::uint64_t capture_ns) const;

  const Intrinsics& intrinsics() const { return cam_; }
  const MarkerSpec& marker() const { return marker_; }

 private:
  MarkerPose detect_checked(const ImageView& image, std::uint64_t capture_ns) const;

  struct Impl;
  Intrinsics cam_;
  MarkerSpec marker_;
  DetectorLimits lim_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace harmoni::hal::vision
