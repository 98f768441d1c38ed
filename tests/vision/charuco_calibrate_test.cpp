// ChArUco calibration (hal/vision/calibrate): rendered ChArUco boards of known intrinsics give
// them back (fx, fy within 1 %, cx, cy within 5 px), views with part of the board out of the
// image included; board layouts that cannot work are refused with a sentence.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "hal/vision/calibrate.hpp"
#include "tests/vision/board_render.hpp"

namespace harmoni::hal::vision {
namespace {

constexpr int kW = 640, kH = 480;
constexpr double kFx = 610.0, kFy = 612.0, kCx = 322.0, kCy = 237.0;
constexpr double kSquareM = 0.025, kMarkerM = 0.019;

std::string dir() {
  static const std::string d = "/tmp/harmoni_charuco_test_" + std::to_string(getpid());
  mkdir(d.c_str(), 0700);
  return d;
}

cv::Ptr<cv::aruco::CharucoBoard> board(int dictionary = cv::aruco::DICT_4X4_50) {
  return cv::aruco::CharucoBoard::create(10, 7, static_cast<float>(kSquareM),
                                         static_cast<float>(kMarkerM),
                                         cv::aruco::getPredefinedDictionary(dictionary));
}

cv::Mat view(const cv::Vec3d& rvec, const cv::Vec3d& tvec,
             int dictionary = cv::aruco::DICT_4X4_50) {
  const cv::Matx33d K(kFx, 0, kCx, 0, kFy, kCy, 0, 0, 1);
  return testing::charuco_view(board(dictionary), K, cv::Size(kW, kH), rvec, tvec);
}

// Eight views, the last two with one or two columns of squares out of the image.
std::vector<std::string> rendered_boards(int dictionary = cv::aruco::DICT_4X4_50) {
  const cv::Vec3d poses[][2] = {
      {{0.0, 0.0, 0.0}, {-0.11, -0.07, 0.45}},   {{0.3, 0.0, 0.0}, {-0.12, -0.06, 0.45}},
      {{-0.3, 0.1, 0.0}, {-0.10, -0.08, 0.5}},   {{0.0, 0.35, 0.1}, {-0.13, -0.07, 0.45}},
      {{0.1, -0.35, -0.1}, {-0.08, -0.06, 0.5}}, {{0.25, 0.25, 0.2}, {-0.12, -0.09, 0.55}},
      {{-0.2, -0.3, 0.3}, {0.06, -0.05, 0.45}},  {{0.35, -0.2, -0.2}, {-0.24, -0.06, 0.42}},
  };
  std::vector<std::string> out;
  int i = 0;
  for (const auto& p : poses) {
    const std::string path =
        dir() + "/charuco" + std::to_string(dictionary) + "_" + std::to_string(i++) + ".png";
    cv::imwrite(path, view(p[0], p[1], dictionary));
    out.push_back(path);
  }
  return out;
}

BoardSpec charuco_spec() {
  BoardSpec b;
  b.kind = BoardKind::kCharuco;
  b.cols = 10;
  b.rows = 7;
  b.square_m = kSquareM;
  b.marker_m = kMarkerM;
  return b;
}

TEST(CharucoCalibrate, RecoversTheIntrinsicsOfRenderedBoards) {
  const CalibrationResult r = calibrate(rendered_boards(), charuco_spec());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.images, 8);
  EXPECT_EQ(r.cam.width_px, kW);
  EXPECT_EQ(r.cam.height_px, kH);
  EXPECT_NEAR(r.cam.fx_px, kFx, 0.01 * kFx);
  EXPECT_NEAR(r.cam.fy_px, kFy, 0.01 * kFy);
  EXPECT_NEAR(r.cam.cx_px, kCx, 5.0);
  EXPECT_NEAR(r.cam.cy_px, kCy, 5.0);
  EXPECT_LT(r.rms_px, 0.5);
}

TEST(CharucoCalibrate, BoardLayoutsThatCannotWorkAreRefused) {
  BoardSpec b = charuco_spec();
  EXPECT_EQ(charuco_board_error(b), "");
  b.marker_m = kSquareM;
  EXPECT_NE(charuco_board_error(b).find("--marker-m 0.025"), std::string::npos);
  b = charuco_spec();
  b.cols = 3;
  b.rows = 3;
  EXPECT_NE(charuco_board_error(b).find("3x3 squares"), std::string::npos);
  b = charuco_spec();
  b.cols = 12;
  b.rows = 10;  // 60 markers, DICT_4X4_50 holds 50
  EXPECT_NE(charuco_board_error(b).find("DICT_4X4_50 has only 50 ids"), std::string::npos);
  b = charuco_spec();
  b.dictionary = 21;
  EXPECT_NE(charuco_board_error(b).find("unknown ArUco dictionary"), std::string::npos);
  b.dictionary = 0;
  b.marker_m = 0.03;  // and calibrate refuses it before reading any image
  const CalibrationResult r = calibrate({"/nonexistent.png"}, b);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("must be smaller than the squares"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace harmoni::hal::vision
