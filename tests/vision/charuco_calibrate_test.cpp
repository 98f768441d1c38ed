// harmoni camera calibrate --board charuco (hal/vision/calibrate): rendered ChArUco boards of
// known intrinsics give them back (fx, fy within 1 %, cx, cy within 5 px), views with part of the
// board out of the image included; bad board flags, a chessboard given as ChArUco and an image
// showing too little of the board get a sentence naming the flag or file, exit 2, nothing written.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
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

// The rendered images go when the test program ends.
class RemoveDir : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(dir()); }
};
const ::testing::Environment* const kRemoveDir = ::testing::AddGlobalTestEnvironment(new RemoveDir);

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

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome run(const std::string& args) {
  const int rc = std::system((std::string(HARMONI_BIN) + " camera " + args + " >" + dir() +
                              "/out.txt 2>" + dir() + "/err.txt")
                                 .c_str());
  const auto text = [](const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text(dir() + "/out.txt"), text(dir() + "/err.txt")};
}

bool exists(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& p : v) s += " " + p;
  return s;
}

TEST(CharucoCalibrate, TheCommandWritesTheFileAndTheRmsLine) {
  const std::string out = dir() + "/cam.yaml";
  const Outcome r = run("calibrate" + joined(rendered_boards()) + " -o " + out +
                        " --board charuco --cols 10 --rows 7 --square-m 0.025 --marker-m 0.019");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("8 images, RMS reprojection error"), std::string::npos) << r.out;
  ASSERT_TRUE(exists(out));
  std::remove(out.c_str());
}

TEST(CharucoCalibrate, TheDictionaryFlagPicksTheMarkers) {
  const std::vector<std::string> imgs = rendered_boards(cv::aruco::DICT_5X5_100);
  const std::string out = dir() + "/cam5.yaml";
  const std::string args = "calibrate" + joined(imgs) + " -o " + out +
                           " --board charuco --square-m 0.025 --marker-m 0.019";
  Outcome r = run(args);  // the default DICT_4X4_50 finds none of these markers
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(imgs[0] + ": no DICT_4X4_50 markers found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("other markers --dictionary"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(out));
  r = run(args + " --dictionary DICT_5X5_100");
  ASSERT_EQ(r.rc, 0) << r.err;
  ASSERT_TRUE(exists(out));
  std::remove(out.c_str());
}

TEST(CharucoCalibrate, BadFlagsExitTwoNameTheFlagAndWriteNothing) {
  const std::vector<std::string> imgs = rendered_boards();
  const std::string out = dir() + "/never.yaml";
  const std::string base = "calibrate" + joined(imgs) + " -o " + out;
  const struct {
    std::string flags, says;
  } cases[] = {
      {" --board charuco --marker-m 0.025",
       "markers (--marker-m 0.025) must be smaller than the "
       "squares they sit in (--square-m 0.025)"},
      {" --board charuco --marker-m 0.019 --cols 3 --rows 3", "3x3 squares"},
      {" --board charuco --marker-m 0.019 --dictionary DICT_4X4_51",
       "--dictionary: 'DICT_4X4_51' is not an OpenCV predefined ArUco dictionary"},
      {" --board charuco", "--board charuco needs --marker-m"},
      {" --marker-m 0.019", "--marker-m is for --board charuco"},
      {" --dictionary DICT_4X4_50", "--dictionary is for --board charuco"},
      {" --board aruco", "--board is chessboard or charuco, not 'aruco'"},
  };
  for (const auto& c : cases) {
    const Outcome r = run(base + c.flags);
    EXPECT_EQ(r.rc, 2) << c.flags;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.flags << ": " << r.err;
  }
  EXPECT_FALSE(exists(out));
}

TEST(CharucoCalibrate, AChessboardOrTooLittleOfTheBoardIsRefusedByName) {
  const std::vector<std::string> imgs = rendered_boards();
  const std::string out = dir() + "/never.yaml";
  // A plain chessboard (no markers): the 10x7-square board of the chessboard tests.
  cv::Mat chess(kH, kW, CV_8U, cv::Scalar(245));
  for (int y = 0; y < 7; ++y) {
    for (int x = 0; x < 10; ++x) {
      if (((x + y) & 1) == 0) {
        cv::rectangle(chess, cv::Rect(70 + 50 * x, 65 + 50 * y, 50, 50), cv::Scalar(20),
                      cv::FILLED);
      }
    }
  }
  const std::string chessboard = dir() + "/chessboard.png";
  cv::imwrite(chessboard, chess);
  const std::string flags = " -o " + out + " --board charuco --marker-m 0.019";
  Outcome r = run("calibrate " + imgs[0] + " " + chessboard + " " + imgs[1] + flags);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(chessboard + ": no DICT_4X4_50 markers found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--board chessboard"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  // Only the board's top-left corner in view: a few markers, fewer than 6 corners.
  cv::Mat corner = view({0.0, 0.0, 0.0}, {-0.11, -0.07, 0.45});
  corner(cv::Rect(250, 0, kW - 250, kH)).setTo(cv::Scalar(150));
  corner(cv::Rect(0, 190, 250, kH - 190)).setTo(cv::Scalar(150));
  const std::string little = dir() + "/corner.png";
  cv::imwrite(little, corner);
  r = run("calibrate " + imgs[0] + " " + imgs[1] + " " + little + flags);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(little + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fewer than 6"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(out));
}

}  // namespace
}  // namespace harmoni::hal::vision
