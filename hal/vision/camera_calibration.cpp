#include "hal/vision/camera_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>

#include "hal/common/atomic_file.hpp"

namespace harmoni::hal::vision {
namespace {

// A positive integer field.
bool read_size(const cv::FileNode& n, const char* key, int& out, std::string& err) {
  if (n.empty() || n.isNone()) {
    err = std::string(key) + ": missing (expected the image size in pixels, a positive integer)";
    return false;
  }
  if (!n.isInt() || static_cast<int>(n) <= 0) {
    err = std::string(key) + ": expected a positive integer (pixels)";
    return false;
  }
  out = static_cast<int>(n);
  return true;
}

bool read_matrix(const cv::FileNode& n, const char* key, cv::Mat& out, std::string& err) {
  if (n.empty() || n.isNone()) {
    err = std::string(key) + ": missing";
    return false;
  }
  if (!n.isMap() || n["rows"].empty() || n["data"].empty()) {
    err = std::string(key) +
          ": expected an OpenCV matrix (!!opencv-matrix with rows, cols, dt "
          "and data)";
    return false;
  }
  try {
    n >> out;
  } catch (const cv::Exception&) {
    out.release();
  }
  if (out.empty()) {
    err = std::string(key) + ": the matrix has no data (or its data does not match rows x cols)";
    return false;
  }
  out.convertTo(out, CV_64F);
  for (int i = 0; i < static_cast<int>(out.total()); ++i) {
    if (!std::isfinite(out.at<double>(i))) {
      err = std::string(key) + ": holds a number that is not finite";
      return false;
    }
  }
  return true;
}

}  // namespace

CalibrationLoad load_calibration(const std::string& path) {
  CalibrationLoad r;
  std::ifstream probe(path);
  if (!probe) {
    r.error = path + ": cannot open the calibration file";
    return r;
  }
  probe.close();
  std::string err;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_AUTO);
    if (!fs.isOpened()) {
      r.error = path + ": not an OpenCV calibration file (cv::FileStorage cannot read it)";
      return r;
    }
    Intrinsics c;
    cv::Mat K, D;
    if (!read_size(fs["image_width"], "image_width", c.width_px, err) ||
        !read_size(fs["image_height"], "image_height", c.height_px, err) ||
        !read_matrix(fs["camera_matrix"], "camera_matrix", K, err) ||
        !read_matrix(fs["distortion_coefficients"], "distortion_coefficients", D, err)) {
      r.error = path + ": " + err;
      return r;
    }
    if (K.rows != 3 || K.cols != 3) {
      r.error = path + ": camera_matrix: expected 3x3, got " + std::to_string(K.rows) + "x" +
                std::to_string(K.cols);
      return r;
    }
    c.fx_px = K.at<double>(0, 0);
    c.fy_px = K.at<double>(1, 1);
    c.cx_px = K.at<double>(0, 2);
    c.cy_px = K.at<double>(1, 2);
    if (!(c.fx_px > 0) || !(c.fy_px > 0) || K.at<double>(2, 2) != 1.0 || K.at<double>(1, 0) != 0 ||
        K.at<double>(2, 0) != 0 || K.at<double>(2, 1) != 0) {
      r.error = path + ": camera_matrix: expected [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0";
      return r;
    }
    if (c.cx_px < 0 || c.cx_px > c.width_px || c.cy_px < 0 || c.cy_px > c.height_px) {
      r.error = path + ": camera_matrix: the principal point (cx, cy) lies outside the " +
                std::to_string(c.width_px) + "x" + std::to_string(c.height_px) + " image";
      return r;
    }
    const int n = static_cast<int>(D.total());
    if ((D.rows != 1 && D.cols != 1) || (n != 4 && n != 5)) {
      r.error = path + ": distortion_coefficients: expected 4 or 5 coefficients (k1 k2 p1 p2 " +
                "[k3]) in one row or column, got " + std::to_string(D.rows) + "x" +
                std::to_string(D.cols);
      return r;
    }
    for (int i = 0; i < n; ++i) c.distortion[static_cast<std::size_t>(i)] = D.at<double>(i);
    r.cam = c;
    r.ok = true;
  } catch (const cv::Exception& e) {
    r.error = path + ": not a readable OpenCV calibration file (" + e.msg + ")";
  }
  return r;
}

std::string save_calibration(const std::string& path, const Intrinsics& c,
                             double rms_reprojection_px) {
  std::string text;
  try {
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "image_width" << c.width_px << "image_height" << c.height_px;
    fs << "camera_matrix"
       << (cv::Mat_<double>(3, 3) << c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
    cv::Mat D(1, 5, CV_64F);
    for (int i = 0; i < 5; ++i) D.at<double>(0, i) = c.distortion[static_cast<std::size_t>(i)];
    fs << "distortion_coefficients" << D;
    fs << "avg_reprojection_error" << rms_reprojection_px;
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return "cannot format the calibration: " + e.msg;
  }
  AtomicFile f;
  if (std::string e = f.open(path); !e.empty()) return e;
  if (std::fwrite(text.data(), 1, text.size(), f.file()) != text.size()) {
    return path + ": write failed";
  }
  return f.commit();
}

}  // namespace harmoni::hal::vision
