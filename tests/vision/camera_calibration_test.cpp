// The calibration file (hal/vision/camera_calibration): what save writes, load reads back, and
// a bad or missing field gets a sentence naming it.
#include "hal/vision/camera_calibration.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace harmoni::hal::vision {
namespace {

std::string temp_path(const char* name) {
  return "/tmp/harmoni_calib_" + std::to_string(getpid()) + "_" + name;
}

std::string write(const char* name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

const char* kGood =
    "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
    "   data: [ 600., 0., 320., 0., 601., 240., 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
    "   data: [ 0.1, -0.2, 0.001, 0.002, 0.05 ]\n";

TEST(CameraCalibration, ReadsOpenCvsFormat) {
  const std::string p = write("good.yaml", kGood);
  const CalibrationLoad r = load_calibration(p);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.cam.width_px, 640);
  EXPECT_EQ(r.cam.height_px, 480);
  EXPECT_EQ(r.cam.fx_px, 600.0);
  EXPECT_EQ(r.cam.fy_px, 601.0);
  EXPECT_EQ(r.cam.cx_px, 320.0);
  EXPECT_EQ(r.cam.cy_px, 240.0);
  EXPECT_EQ(r.cam.distortion[4], 0.05);
  std::remove(p.c_str());
}

TEST(CameraCalibration, SaveThenLoadIsTheSame) {
  Intrinsics c;
  c.width_px = 1280;
  c.height_px = 720;
  c.fx_px = 921.5;
  c.fy_px = 919.25;
  c.cx_px = 641.0;
  c.cy_px = 359.5;
  c.distortion = {0.01, -0.02, 0.0, 0.0, 0.003};
  const std::string p = temp_path("saved.yaml");
  ASSERT_EQ(save_calibration(p, c, 0.12), "");
  const CalibrationLoad r = load_calibration(p);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.cam.fx_px, c.fx_px);
  EXPECT_EQ(r.cam.cy_px, c.cy_px);
  EXPECT_EQ(r.cam.distortion, c.distortion);
  std::remove(p.c_str());
}

TEST(CameraCalibration, ABadOrMissingFieldIsNamed) {
  const std::string good = kGood;
  struct Case {
    std::string from, to, want;
  };
  const Case cases[] = {
      {"image_width: 640\n", "", "image_width: missing"},
      {"image_height: 480\n", "image_height: -3\n", "image_height: expected a positive integer"},
      {"rows: 3\n   cols: 3", "rows: 2\n   cols: 3", "camera_matrix"},
      {"data: [ 600., 0., 320., 0., 601., 240., 0., 0., 1. ]",
       "data: [ -600., 0., 320., 0., 601., 240., 0., 0., 1. ]", "fx, fy > 0"},
      {"data: [ 600., 0., 320., 0., 601., 240., 0., 0., 1. ]",
       "data: [ 600., 0., 920., 0., 601., 240., 0., 0., 1. ]", "principal point"},
      {"rows: 1\n   cols: 5\n   dt: d\n   data: [ 0.1, -0.2, 0.001, 0.002, 0.05 ]",
       "rows: 1\n   cols: 3\n   dt: d\n   data: [ 0.1, -0.2, 0.001 ]",
       "distortion_coefficients: expected 4 or 5"},
      {"distortion_coefficients", "distortion", "distortion_coefficients: missing"},
  };
  for (const Case& c : cases) {
    std::string text = good;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const std::string p = write("bad.yaml", text);
    const CalibrationLoad r = load_calibration(p);
    EXPECT_FALSE(r.ok) << c.want;
    EXPECT_NE(r.error.find(c.want), std::string::npos) << r.error;
    EXPECT_EQ(r.error.rfind(p + ": ", 0), 0u) << r.error;
    std::remove(p.c_str());
  }
}

TEST(CameraCalibration, MissingFileAndNotYamlSaySo) {
  const CalibrationLoad a = load_calibration("/nonexistent/cam.yaml");
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.error.find("cannot open the calibration file"), std::string::npos) << a.error;
  const std::string p = write("junk.yaml", "\x01\x02 not: [yaml\n");
  const CalibrationLoad b = load_calibration(p);
  EXPECT_FALSE(b.ok);
  EXPECT_FALSE(b.error.empty());
  std::remove(p.c_str());
}

}  // namespace
}  // namespace harmoni::hal::vision
