// V4L2 capture without a camera (none on the build machines): a missing device and a device
// that is not a capture device get a sentence naming them; streaming itself is untested here.
#include "hal/vision/v4l2_capture.hpp"

#include <gtest/gtest.h>

namespace harmoni::hal::vision {
namespace {

TEST(V4l2Capture, AMissingDeviceSaysSo) {
  V4l2Capture c;
  const std::string e = c.open("/dev/video-harmoni-none", 640, 480);
  EXPECT_NE(
      e.find("/dev/video-harmoni-none: No such file or directory (is the camera plugged in?)"),
      std::string::npos)
      << e;
  EXPECT_FALSE(c.is_open());
  V4l2Frame f;
  EXPECT_EQ(c.grab(f, 1), "the camera is not open");
}

TEST(V4l2Capture, DevNullIsNotACaptureDevice) {
  V4l2Capture c;
  const std::string e = c.open("/dev/null", 640, 480);
  EXPECT_NE(e.find("/dev/null: not a V4L2 device (VIDIOC_QUERYCAP"), std::string::npos) << e;
  EXPECT_FALSE(c.is_open());
}

TEST(V4l2Capture, ARegularFileIsNotADevice) {
  V4l2Capture c;
  const std::string e = c.open(HARMONI_SOURCE_DIR "/README.md", 640, 480);
  EXPECT_NE(e.find("not a device"), std::string::npos) << e;
}

}  // namespace
}  // namespace harmoni::hal::vision
