#include "hal/vision/calibrate.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hal/robot/robot_fields.hpp"

namespace harmoni::hal::vision {
namespace {

std::string dictionary_name(int index) {
  std::size_t n = 0;
  const char* const* names = aruco_dictionary_names(n);
  return index >= 0 && static_cast<std::size_t>(index) < n ? names[index]
                                                           : "dictionary " + std::to_string(index);
}

std::string metres(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string too_few_images(std::size_t n) {
  return n < 3 ? "give at least 3 images of the board (got " + std::to_string(n) + ")" : "";
}

// The image at `path` in grey, of the same size as the ones before it (`size` is set by the
// first); empty with `error` set when it is not.
cv::Mat load_grey(const std::string& path, cv::Size& size, std::string& error) {
  cv::Mat grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    error = path + ": not an image OpenCV can read (PNG, JPEG, PGM, ...)";
  } else if (size.area() == 0) {
    size = grey.size();
  } else if (grey.size() != size) {
    error = path + ": " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
            ", but the first image is " + std::to_string(size.width) + "x" +
            std::to_string(size.height) + " (one camera, one size)";
    grey.release();
  }
  return grey;
}

void fill(CalibrationResult& r, const cv::Mat& K, const cv::Mat& D, cv::Size size, int images) {
  r.cam.width_px = size.width;
  r.cam.height_px = size.height;
  r.cam.fx_px = K.at<double>(0, 0);
  r.cam.fy_px = K.at<double>(1, 1);
  r.cam.cx_px = K.at<double>(0, 2);
  r.cam.cy_px = K.at<double>(1, 2);
  for (int i = 0; i < 5 && i < static_cast<int>(D.total()); ++i) {
    r.cam.distortion[static_cast<std::size_t>(i)] = D.at<double>(i);
  }
  r.images = images;
  r.ok = true;
}

}  // namespace

CalibrationResult calibrate_chessboard(const std::vector<std::string>& paths,
                                       const BoardSpec& board) {
  CalibrationResult r;
  if (r.error = too_few_images(paths.size()); !r.error.empty()) return r;
  const cv::Size pattern(board.cols, board.rows);
  std::vector<cv::Point3f> object;
  for (int y = 0; y < board.rows; ++y) {
    for (int x = 0; x < board.cols; ++x) {
      object.emplace_back(static_cast<float>(x * board.square_m),
                          static_cast<float>(y * board.square_m), 0.0f);
    }
  }
  std::vector<std::vector<cv::Point3f>> objects;
  std::vector<std::vector<cv::Point2f>> images;
  cv::Size size;
  try {
    for (const std::string& p : paths) {
      const cv::Mat grey = load_grey(p, size, r.error);
      if (grey.empty()) return r;
      std::vector<cv::Point2f> corners;
      if (!cv::findChessboardCorners(grey, pattern, corners,
                                     cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
        r.error = p + ": no chessboard with " + std::to_string(board.cols) + "x" +
                  std::to_string(board.rows) + " inner corners found";
        return r;
      }
      cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      images.push_back(std::move(corners));
      objects.push_back(object);
    }
    cv::Mat K, D;
    std::vector<cv::Mat> rv, tv;
    r.rms_px = cv::calibrateCamera(objects, images, size, K, D, rv, tv);
    fill(r, K, D, size, static_cast<int>(images.size()));
  } catch (const cv::Exception& e) {
    r.error = "calibration failed: " + e.msg;
  }
  return r;
}

std::string charuco_board_error(const BoardSpec& b) {
  if (aruco_dictionary_ids(b.dictionary) == 0) {
    return "unknown ArUco dictionary " + std::to_string(b.dictionary);
  }
  const std::string squares = std::to_string(b.cols) + "x" + std::to_string(b.rows);
  if (b.cols < 3 || b.rows < 3 || (b.cols - 1) * (b.rows - 1) < kMinCharucoCorners) {
    return "a ChArUco board of " + squares +
           " squares (--cols, --rows: squares, not inner corners) has " +
           std::to_string(std::max(0, (b.cols - 1) * (b.rows - 1))) +
           " inner corners; it needs at least 3 squares each way and " +
           std::to_string(kMinCharucoCorners) + " inner corners (3x4 squares)";
  }
  if (!(b.square_m > 0) || !(b.marker_m > 0) || b.marker_m >= b.square_m) {
    return "the ChArUco markers (--marker-m " + metres(b.marker_m) +
           ") must be smaller than the squares they sit in (--square-m " + metres(b.square_m) + ")";
  }
  const int markers = b.cols * b.rows / 2;
  if (markers > aruco_dictionary_ids(b.dictionary)) {
    return "a ChArUco board of " + squares + " squares holds " + std::to_string(markers) +
           " markers, but " + dictionary_name(b.dictionary) + " has only " +
           std::to_string(aruco_dictionary_ids(b.dictionary)) +
           " ids (a larger --dictionary, or fewer squares)";
  }
  return "";
}

CalibrationResult calibrate_charuco(const std::vector<std::string>& paths, const BoardSpec& b) {
  CalibrationResult r;
  if (r.error = charuco_board_error(b); !r.error.empty()) return r;
  if (r.error = too_few_images(paths.size()); !r.error.empty()) return r;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<std::vector<int>> ids;
  cv::Size size;
  try {
    const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(b.dictionary);
    const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
        b.cols, b.rows, static_cast<float>(b.square_m), static_cast<float>(b.marker_m), dict);
    const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
    for (const std::string& p : paths) {
      const cv::Mat grey = load_grey(p, size, r.error);
      if (grey.empty()) return r;
      std::vector<std::vector<cv::Point2f>> marker_corners;
      std::vector<int> marker_ids;
      cv::aruco::detectMarkers(grey, dict, marker_corners, marker_ids, params);
      const std::string board_text =
          std::to_string(b.cols) + "x" + std::to_string(b.rows) + "-square ChArUco board";
      if (marker_ids.empty()) {
        r.error = p + ": no " + dictionary_name(b.dictionary) + " markers found, so no " +
                  board_text +
                  " (a plain chessboard needs --board chessboard, other markers --dictionary)";
        return r;
      }
      std::vector<cv::Point2f> c;
      std::vector<int> i;
      const int n = marker_ids.size() < 2 ? 0
                                          : cv::aruco::interpolateCornersCharuco(
                                                marker_corners, marker_ids, grey, board, c, i);
      if (n < kMinCharucoCorners) {
        r.error = p + ": " + std::to_string(marker_ids.size()) +
                  (marker_ids.size() == 1 ? " marker" : " markers") + " gave " + std::to_string(n) +
                  " corners of the " + board_text + " (" + dictionary_name(b.dictionary) +
                  "), fewer than " + std::to_string(kMinCharucoCorners) +
                  " (is it the board given by --cols, --rows and --dictionary?)";
        return r;
      }
      corners.push_back(std::move(c));
      ids.push_back(std::move(i));
    }
    cv::Mat K, D;
    r.rms_px = cv::aruco::calibrateCameraCharuco(corners, ids, board, size, K, D);
    fill(r, K, D, size, static_cast<int>(corners.size()));
  } catch (const cv::Exception& e) {
    r.error = "calibration failed: " + e.msg;
  }
  return r;
}

CalibrationResult calibrate(const std::vector<std::string>& paths, const BoardSpec& board) {
  return board.kind == BoardKind::kCharuco ? calibrate_charuco(paths, board)
                                           : calibrate_chessboard(paths, board);
}

}  // namespace harmoni::hal::vision
