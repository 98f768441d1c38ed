#include "hal/vision/calibrate.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace harmoni::hal::vision {

CalibrationResult calibrate_chessboard(const std::vector<std::string>& paths,
                                       const BoardSpec& board) {
  CalibrationResult r;
  if (paths.size() < 3) {
    r.error = "give at least 3 images of the board (got " + std::to_string(paths.size()) + ")";
    return r;
  }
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
      const cv::Mat grey = cv::imread(p, cv::IMREAD_GRAYSCALE);
      if (grey.empty()) {
        r.error = p + ": not an image OpenCV can read (PNG, JPEG, PGM, ...)";
        return r;
      }
      if (size.area() == 0) {
        size = grey.size();
      } else if (grey.size() != size) {
        r.error = p + ": " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                  ", but the first image is " + std::to_string(size.width) + "x" +
                  std::to_string(size.height) + " (one camera, one size)";
        return r;
      }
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
    r.cam.width_px = size.width;
    r.cam.height_px = size.height;
    r.cam.fx_px = K.at<double>(0, 0);
    r.cam.fy_px = K.at<double>(1, 1);
    r.cam.cx_px = K.at<double>(0, 2);
    r.cam.cy_px = K.at<double>(1, 2);
    for (int i = 0; i < 5 && i < static_cast<int>(D.total()); ++i) {
      r.cam.distortion[static_cast<std::size_t>(i)] = D.at<double>(i);
    }
  } catch (const cv::Exception& e) {
    r.error = "calibration failed: " + e.msg;
    return r;
  }
  r.images = static_cast<int>(images.size());
  r.ok = true;
  return r;
}

}  // namespace harmoni::hal::vision
