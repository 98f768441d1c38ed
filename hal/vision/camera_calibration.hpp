#pragma once
// Camera intrinsics in OpenCV's calibration file format (cv::FileStorage YAML, as OpenCV's
// calibration sample writes it): image_width, image_height, camera_matrix (3x3) and
// distortion_coefficients (1x5 or 5x1: k1 k2 p1 p2 k3; 4 coefficients are taken with k3 = 0).
#include <string>

#include "hal/vision/camera_model.hpp"

namespace harmoni::hal::vision {

struct CalibrationLoad {
  bool ok = false;
  std::string error;  // "FILE: field: what was wrong"
  Intrinsics cam;
};

CalibrationLoad load_calibration(const std::string& path);

// Writes the file atomically (a temporary beside it, then a rename); "" or why not.
std::string save_calibration(const std::string& path, const Intrinsics& cam,
                             double rms_reprojection_px);

}  // namespace harmoni::hal::vision
