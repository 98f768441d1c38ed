// V4L2 capture without a camera (none on the build machines): a missing device and a device
// that is not a capture device get a sentence naming them; a delivered buffer's conversion to
// grey (YUYV, and MJPG through libjpeg on JPEGs made here with imencode); streaming itself is
// untested here.
#include "hal/vision/v4l2_capture.hpp"

#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "hal/vision/jpeg_grey.hpp"
#include "tests/vision/render_fixture.hpp"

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

// A rendered marker scene, 640 x 480 grey.
cv::Mat scene() {
  const Intrinsics cam = testing::camera(640, 480);
  SceneRenderer r(cam);
  const testing::View v = testing::view(0.5, 0.3, testing::marker7(), 0.04);
  std::vector<std::uint8_t> px;
  r.render(v.scene, v.cam_p, v.cam_R, RenderEffects{}, px);
  return cv::Mat(480, 640, CV_8U, px.data()).clone();
}

std::vector<std::uint8_t> jpeg(const cv::Mat& m, int quality = 95) {
  std::vector<std::uint8_t> out;
  EXPECT_TRUE(cv::imencode(".jpg", m, out, {cv::IMWRITE_JPEG_QUALITY, quality}));
  return out;
}

double mean_abs_diff(const std::vector<std::uint8_t>& a, const cv::Mat& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(int(a[i]) - int(b.data[i]));
  return sum / static_cast<double>(a.size());
}

TEST(V4l2Capture, AnMjpgFrameDecodesToGreyWithLibjpeg) {
  const cv::Mat grey = scene();
  const std::vector<std::uint8_t> j = jpeg(grey);
  V4l2Frame f;
  ASSERT_EQ(V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, j.data(), j.size(), 0, 640, 480, f), "");
  ASSERT_EQ(f.grey.size(), 640u * 480u);
  EXPECT_EQ(f.width_px, 640);
  EXPECT_EQ(f.bytes_used, j.size());
  EXPECT_LT(mean_abs_diff(f.grey, grey), 1.5);  // JPEG at quality 95 is not lossless
  // The same bytes as OpenCV's own decoder gives them (both are libjpeg-turbo underneath).
  const cv::Mat cv_grey = cv::imdecode(j, cv::IMREAD_GRAYSCALE);
  EXPECT_LT(mean_abs_diff(f.grey, cv_grey), 0.5);
}

TEST(V4l2Capture, AColourMjpgFrameComesOutAsItsLuma) {
  cv::Mat bgr;
  cv::cvtColor(scene(), bgr, cv::COLOR_GRAY2BGR);
  bgr(cv::Rect(0, 0, 100, 100)).setTo(cv::Scalar(200, 40, 10));  // a coloured corner
  const std::vector<std::uint8_t> j = jpeg(bgr);
  V4l2Frame f;
  ASSERT_EQ(V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, j.data(), j.size(), 0, 640, 480, f), "");
  EXPECT_LT(mean_abs_diff(f.grey, cv::imdecode(j, cv::IMREAD_GRAYSCALE)), 0.5);
}

TEST(V4l2Capture, AnMjpgFrameThatDoesNotDecodeIsAClearErrorNotACrash) {
  const std::vector<std::uint8_t> j = jpeg(scene());
  V4l2Frame f;
  // Not a JPEG at all: libjpeg's fatal error comes back as a sentence (error_exit longjmps).
  std::vector<std::uint8_t> junk(5000, 0x5A);
  std::string e =
      V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, junk.data(), junk.size(), 0, 640, 480, f);
  EXPECT_EQ(e.rfind("an MJPG frame that does not decode (libjpeg: Not a JPEG file", 0), 0u) << e;
  // Truncated to a third: libjpeg warns and pads; the frame is refused.
  e = V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, j.data(), j.size() / 3, 0, 640, 480, f);
  EXPECT_EQ(e.rfind("a damaged MJPG frame (libjpeg: Premature end of JPEG file", 0), 0u) << e;
  // Only the header's first bytes.
  e = V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, j.data(), 20, 0, 640, 480, f);
  EXPECT_EQ(e.rfind("an MJPG frame that does not decode (libjpeg: ", 0), 0u) << e;
  e = V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, j.data(), 0, 0, 640, 480, f);
  EXPECT_EQ(e, "an empty MJPG frame (no JPEG data)");
  // A good JPEG of another size.
  cv::Mat small;
  cv::resize(scene(), small, cv::Size(320, 240));
  const std::vector<std::uint8_t> js = jpeg(small);
  e = V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, js.data(), js.size(), 0, 640, 480, f);
  EXPECT_EQ(e, "an MJPG frame of 320x240, not 640x480");
  // Still decodes the next good frame after all that.
  EXPECT_EQ(V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, j.data(), j.size(), 0, 640, 480, f), "");
}

TEST(V4l2Capture, AYuyvFrameGivesItsYPlaneAndAShortOneIsRefused) {
  const int w = 8, h = 2;
  const std::uint32_t stride = 2 * w + 4;  // padded rows
  std::vector<std::uint8_t> yuyv(stride * h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      yuyv[y * stride + 2 * x] = static_cast<std::uint8_t>(10 * y + x);  // Y
      yuyv[y * stride + 2 * x + 1] = 0xEE;                               // U or V
    }
  }
  V4l2Frame f;
  ASSERT_EQ(V4l2Capture::to_grey(V4L2_PIX_FMT_YUYV, yuyv.data(), yuyv.size(), stride, w, h, f), "");
  ASSERT_EQ(f.grey.size(), 16u);
  EXPECT_EQ(f.grey[0], 0);
  EXPECT_EQ(f.grey[7], 7);
  EXPECT_EQ(f.grey[8], 10);
  EXPECT_EQ(f.grey[15], 17);
  EXPECT_EQ(V4l2Capture::to_grey(V4L2_PIX_FMT_YUYV, yuyv.data(), yuyv.size() - 1, stride, w, h, f),
            "a short or damaged frame (39 of 40 bytes)");
}

}  // namespace
}  // namespace harmoni::hal::vision
