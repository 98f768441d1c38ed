// harmoni camera calibrate (hal/vision/calibrate): rendered chessboard images of known
// intrinsics give them back (focal length within 1 %); files that are not images, or show no
// board, get a sentence naming the file, exit 2, and nothing is written.
#include "hal/vision/calibrate.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace harmoni::hal::vision {
namespace {

constexpr int kW = 640, kH = 480, kSs = 4;  // supersampling
constexpr double kFx = 610.0, kFy = 612.0, kCx = 322.0, kCy = 237.0;

std::string dir() {
  static const std::string d = "/tmp/harmoni_calib_test_" + std::to_string(getpid());
  mkdir(d.c_str(), 0700);
  return d;
}

// A 10 x 7 squares board (9 x 6 inner corners, 2.5 cm) seen from pose (rvec, tvec): drawn
// kSs times larger with the intrinsics scaled to match, then averaged down.
cv::Mat board_image(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  const double s = 0.025;
  const cv::Matx33d K(kFx * kSs, 0, kCx * kSs + (kSs - 1) / 2.0, 0, kFy * kSs,
                      kCy * kSs + (kSs - 1) / 2.0, 0, 0, 1);
  cv::Mat big(kH * kSs, kW * kSs, CV_8U, cv::Scalar(200));
  // A white margin of one square around the board.
  std::vector<cv::Point3f> margin = {{static_cast<float>(-2 * s), static_cast<float>(-2 * s), 0},
                                     {static_cast<float>(10 * s), static_cast<float>(-2 * s), 0},
                                     {static_cast<float>(10 * s), static_cast<float>(7 * s), 0},
                                     {static_cast<float>(-2 * s), static_cast<float>(7 * s), 0}};
  std::vector<cv::Point2f> mp;
  cv::projectPoints(margin, rvec, tvec, K, cv::noArray(), mp);
  std::vector<cv::Point> mpi(mp.begin(), mp.end());
  cv::fillConvexPoly(big, mpi, cv::Scalar(245), cv::LINE_8);
  for (int y = -1; y < 6; ++y) {
    for (int x = -1; x < 9; ++x) {
      if (((x + y) & 1) != 0) continue;
      std::vector<cv::Point3f> q = {
          {static_cast<float>(x * s), static_cast<float>(y * s), 0},
          {static_cast<float>((x + 1) * s), static_cast<float>(y * s), 0},
          {static_cast<float>((x + 1) * s), static_cast<float>((y + 1) * s), 0},
          {static_cast<float>(x * s), static_cast<float>((y + 1) * s), 0}};
      std::vector<cv::Point2f> p;
      cv::projectPoints(q, rvec, tvec, K, cv::noArray(), p);
      std::vector<cv::Point> pi;
      for (const auto& v : p) pi.emplace_back(cvRound(v.x * 16), cvRound(v.y * 16));
      cv::fillConvexPoly(big, pi, cv::Scalar(20), cv::LINE_8, 4);
    }
  }
  cv::Mat small;
  cv::resize(big, small, cv::Size(kW, kH), 0, 0, cv::INTER_AREA);
  return small;
}

std::vector<std::string> rendered_boards() {
  std::vector<std::string> out;
  const cv::Vec3d poses[][2] = {
      {{0.0, 0.0, 0.0}, {-0.11, -0.07, 0.45}},   {{0.3, 0.0, 0.0}, {-0.12, -0.06, 0.45}},
      {{-0.3, 0.1, 0.0}, {-0.10, -0.08, 0.5}},   {{0.0, 0.35, 0.1}, {-0.13, -0.07, 0.45}},
      {{0.1, -0.35, -0.1}, {-0.08, -0.06, 0.5}}, {{0.25, 0.25, 0.2}, {-0.12, -0.09, 0.55}},
      {{-0.2, -0.3, 0.3}, {-0.09, -0.05, 0.5}},  {{0.35, -0.2, -0.2}, {-0.11, -0.06, 0.48}},
  };
  int i = 0;
  for (const auto& p : poses) {
    const std::string path = dir() + "/board" + std::to_string(i++) + ".png";
    cv::imwrite(path, board_image(p[0], p[1]));
    out.push_back(path);
  }
  return out;
}

TEST(CameraCalibrate, RecoversTheFocalLengthOfRenderedBoards) {
  const CalibrationResult r = calibrate_chessboard(rendered_boards(), BoardSpec{9, 6, 0.025});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.images, 8);
  EXPECT_EQ(r.cam.width_px, kW);
  EXPECT_NEAR(r.cam.fx_px, kFx, 0.01 * kFx);
  EXPECT_NEAR(r.cam.fy_px, kFy, 0.01 * kFy);
  EXPECT_NEAR(r.cam.cx_px, kCx, 5.0);
  EXPECT_NEAR(r.cam.cy_px, kCy, 5.0);
  EXPECT_LT(r.rms_px, 0.5);
}

int run(const std::string& args) {
  const int rc = std::system(
      (std::string(HARMONI_BIN) + " camera " + args + " 2>" + dir() + "/err.txt >/dev/null")
          .c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string err_text() {
  std::ifstream f(dir() + "/err.txt");
  return std::string(std::istreambuf_iterator<char>(f), {});
}

bool exists(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0;
}

TEST(CameraCalibrate, TheCommandWritesTheFile) {
  const std::vector<std::string> imgs = rendered_boards();
  std::string args = "calibrate";
  for (const auto& p : imgs) args += " " + p;
  const std::string out = dir() + "/cam.yaml";
  ASSERT_EQ(run(args + " -o " + out + " --cols 9 --rows 6 --square-m 0.025"), 0) << err_text();
  ASSERT_TRUE(exists(out));
  std::remove(out.c_str());
}

TEST(CameraCalibrate, NotAnImageOrNoBoardExitsTwoAndWritesNothing) {
  const std::vector<std::string> imgs = rendered_boards();
  const std::string junk = dir() + "/junk.png";
  std::ofstream(junk) << "not an image";
  const std::string blank = dir() + "/blank.png";
  cv::imwrite(blank, cv::Mat(kH, kW, CV_8U, cv::Scalar(128)));
  const std::string out = dir() + "/never.yaml";
  EXPECT_EQ(run("calibrate " + imgs[0] + " " + junk + " " + imgs[1] + " -o " + out), 2);
  EXPECT_NE(err_text().find(junk + ": not an image"), std::string::npos) << err_text();
  EXPECT_NE(err_text().find("nothing written"), std::string::npos) << err_text();
  EXPECT_EQ(run("calibrate " + imgs[0] + " " + imgs[1] + " " + blank + " -o " + out), 2);
  EXPECT_NE(err_text().find(blank + ": no chessboard with 9x6 inner corners found"),
            std::string::npos)
      << err_text();
  EXPECT_EQ(
      run("calibrate " + imgs[0] + " " + imgs[1] + " " + imgs[2] + " -o " + out + " --cols 7"),
      2);  // the wrong board size finds no board
  // The chessboard given as a ChArUco board (tests/vision/charuco_calibrate_test.cpp has more).
  EXPECT_EQ(run("calibrate " + imgs[0] + " " + imgs[1] + " " + imgs[2] + " -o " + out +
                " --board charuco --marker-m 0.018"),
            2);
  EXPECT_NE(err_text().find(imgs[0] + ": no DICT_4X4_50 markers found"), std::string::npos)
      << err_text();
  EXPECT_FALSE(exists(out));
}

}  // namespace
}  // namespace harmoni::hal::vision
