#pragma once
// Camera calibration from images of a chessboard (`harmoni camera calibrate`): inner corners
// found and refined per image, then OpenCV's calibrateCamera (Zhang's method, 5 distortion
// coefficients). Every image must be readable and show the board: otherwise the error names the
// file and nothing is calibrated.
#include <string>
#include <vector>

#include "hal/vision/camera_model.hpp"

namespace harmoni::hal::vision {

struct BoardSpec {
  int cols = 9, rows = 6;  // inner corners per row and per column
  double square_m = 0.025;
};

struct CalibrationResult {
  bool ok = false;
  std::string error;  // "FILE: what was wrong"
  Intrinsics cam;
  double rms_px = 0.0;  // RMS reprojection error over every corner
  int images = 0;
};

CalibrationResult calibrate_chessboard(const std::vector<std::string>& image_paths,
                                       const BoardSpec& board);

}  // namespace harmoni::hal::vision
