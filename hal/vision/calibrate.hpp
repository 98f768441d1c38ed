#pragma once
// Camera calibration from images of a board (`harmoni camera calibrate`), then OpenCV's
// calibrateCamera (Zhang's method, 5 distortion coefficients):
//   - a chessboard: inner corners found and refined per image;
//   - a ChArUco board (a chessboard with ArUco markers in its white squares, OpenCV 4.6 contrib
//     aruco): markers detected, the chessboard corners between them interpolated and refined,
//     then calibrateCameraCharuco. The board may be partly out of view.
// Every image must be readable and show the board: otherwise the error names the file and
// nothing is calibrated.
#include <string>
#include <vector>

#include "hal/vision/camera_model.hpp"

namespace harmoni::hal::vision {

enum class BoardKind { kChessboard, kCharuco };

struct BoardSpec {
  int cols = 9, rows = 6;  // chessboard: inner corners per row and column; ChArUco: squares
  double square_m = 0.025;
  BoardKind kind = BoardKind::kChessboard;
  double marker_m = 0.0;  // ChArUco: the markers' side, less than square_m
  int dictionary = 0;     // ChArUco: PREDEFINED_DICTIONARY_NAME value (0 = DICT_4X4_50)
};

// Fewest ChArUco corners an image must give (calibrateCameraCharuco needs 4 per view; 6 keeps a
// view that barely shows the board from steering the fit).
constexpr int kMinCharucoCorners = 6;

struct CalibrationResult {
  bool ok = false;
  std::string error;  // "FILE: what was wrong"
  Intrinsics cam;
  double rms_px = 0.0;  // RMS reprojection error over every corner
  int images = 0;
};

// A sentence saying what is wrong with a ChArUco board's layout (marker not smaller than the
// square, too few squares, more markers than the dictionary holds, an unknown dictionary); ""
// when it can be calibrated with.
std::string charuco_board_error(const BoardSpec& board);

CalibrationResult calibrate_chessboard(const std::vector<std::string>& image_paths,
                                       const BoardSpec& board);
CalibrationResult calibrate_charuco(const std::vector<std::string>& image_paths,
                                    const BoardSpec& board);
// The one the spec's kind names.
CalibrationResult calibrate(const std::vector<std::string>& image_paths, const BoardSpec& board);

}  // namespace harmoni::hal::vision
