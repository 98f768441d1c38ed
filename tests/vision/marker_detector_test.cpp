// Marker detection and pose on rendered images (hal/vision): the pose of a marker at a known
// pose, a wrong id, and bad images (occlusion, blur, exposure, a truncated frame) that must never
// become a detection of the expected id.
#include "hal/vision/marker_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/vision/render_fixture.hpp"

namespace harmoni::hal::vision {
namespace {

using testing::camera;
using testing::marker7;
using testing::view;

struct Shot {
  std::vector<std::uint8_t> pixels;
  MarkerPose pose;
};

Shot shoot(const testing::View& v, const Intrinsics& cam, const RenderEffects& fx = {},
           const MarkerSpec& expected = marker7()) {
  SceneRenderer r(cam);
  Shot s;
  r.render(v.scene, v.cam_p, v.cam_R, fx, s.pixels);
  MarkerDetector d(cam, expected);
  s.pose = d.detect(
      ImageView{s.pixels.data(), s.pixels.size(), cam.width_px, cam.height_px, PixelFormat::kGrey8},
      12345);
  return s;
}

RenderEffects noisy() {
  RenderEffects fx;
  fx.noise_sigma = 2.0;
  fx.blur_sigma_px = 0.6;
  fx.seed = 3;
  return fx;
}

TEST(MarkerDetector, PoseOfARenderedMarkerAtKnownPoses) {
  // The grasp window (0.20-0.45 m) and a little beyond; farther the 3 cm marker's orientation
  // degrades (README: accuracy table).
  const Intrinsics cam = camera(1280, 720);
  for (double dist : {0.2, 0.3, 0.45}) {
    for (double yaw_deg : {0.0, 30.0, 50.0}) {
      const testing::View v = view(dist, yaw_deg * M_PI / 180, marker7(), 0.04, 0.02, -0.01);
      const Shot s = shoot(v, cam, noisy());
      ASSERT_EQ(s.pose.status, DetectStatus::kDetected)
          << dist << " m, " << yaw_deg << " deg: " << s.pose.why;
      double t[3], R[9];
      testing::truth(v, t, R);
      const double err =
          std::hypot(s.pose.t_m[0] - t[0], s.pose.t_m[1] - t[1], s.pose.t_m[2] - t[2]);
      EXPECT_LT(err, 0.01 * dist) << dist << " m, " << yaw_deg << " deg";
      EXPECT_LT(testing::rotation_error_deg(s.pose.R, R), 5.0) << dist << " m, " << yaw_deg;
      EXPECT_LT(s.pose.reprojection_px, 1.0);
      EXPECT_EQ(s.pose.id, 7);
      EXPECT_EQ(s.pose.capture_ns, 12345u);  // passed through
    }
  }
}

TEST(MarkerDetector, AColourFrameGivesTheSamePose) {
  const Intrinsics cam = camera(640, 480);
  const testing::View v = view(0.4, 0.3, marker7(), 0.04);
  const Shot grey = shoot(v, cam, noisy());
  ASSERT_EQ(grey.pose.status, DetectStatus::kDetected) << grey.pose.why;
  std::vector<std::uint8_t> bgr(grey.pixels.size() * 3);
  for (std::size_t i = 0; i < grey.pixels.size(); ++i) {
    bgr[3 * i] = bgr[3 * i + 1] = bgr[3 * i + 2] = grey.pixels[i];
  }
  MarkerDetector d(cam, marker7());
  const MarkerPose p = d.detect(ImageView{bgr.data(), bgr.size(), 640, 480, PixelFormat::kBgr8}, 0);
  ASSERT_EQ(p.status, DetectStatus::kDetected) << p.why;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.t_m[i], grey.pose.t_m[i], 1e-6);
}

TEST(MarkerDetector, AWrongIdIsNeverTheExpectedOne) {
  const Intrinsics cam = camera(1280, 720);
  for (int printed : {3, 8, 21, 49}) {
    for (double dist : {0.25, 0.6}) {
      const testing::View v = view(dist, 0.4, MarkerSpec{0, printed, 0.03}, 0.04);
      const Shot s = shoot(v, cam, noisy());
      EXPECT_EQ(s.pose.status, DetectStatus::kOtherIdOnly) << printed << ": " << s.pose.why;
      EXPECT_GE(s.pose.ids_seen, 1);
      EXPECT_NE(s.pose.why.find("none with id 7"), std::string::npos) << s.pose.why;
    }
  }
}

// Whatever a bad image gives, it is never a detection of id 7 with a wrong pose, and anything
// but a detection says why.
void expect_no_false_detection(const Shot& s, const testing::View& v, const char* what) {
  if (s.pose.status == DetectStatus::kDetected) {
    double t[3], R[9];
    testing::truth(v, t, R);
    const double err = std::hypot(s.pose.t_m[0] - t[0], s.pose.t_m[1] - t[1], s.pose.t_m[2] - t[2]);
    EXPECT_LT(err, 0.02) << what << ": detected with a position " << err << " m off";
  } else {
    EXPECT_FALSE(s.pose.why.empty()) << what;
  }
}

TEST(MarkerDetector, AHalfOccludedMarkerIsNotDetected) {
  const Intrinsics cam = camera(1280, 720);
  for (double dist : {0.3, 0.5}) {
    testing::View v = view(dist, 0.0, marker7(), 0.04, 0, 0, 0.0);
    // A box just in front of the marker covering its left half (world +y is the image's left).
    RenderBox b;
    b.lo_m[0] = dist - 0.05;
    b.hi_m[0] = dist - 0.03;
    b.lo_m[1] = 0.0;
    b.hi_m[1] = 0.2;
    b.lo_m[2] = 0.8;
    b.hi_m[2] = 1.2;
    b.grey = 180;
    v.scene.boxes.push_back(b);
    const Shot s = shoot(v, cam, noisy());
    EXPECT_NE(s.pose.status, DetectStatus::kDetected) << dist;
    expect_no_false_detection(s, v, "half occluded");
  }
}

TEST(MarkerDetector, StrongMotionBlurIsNotDetected) {
  const Intrinsics cam = camera(1280, 720);
  const testing::View v = view(0.4, 0.2, marker7(), 0.04);
  RenderEffects fx = noisy();
  fx.motion_blur_px = 40;
  fx.motion_angle_rad = 0.3;
  const Shot s = shoot(v, cam, fx);
  EXPECT_NE(s.pose.status, DetectStatus::kDetected);
  expect_no_false_detection(s, v, "motion blur");
}

TEST(MarkerDetector, OverAndUnderExposureAreNotDetected) {
  const Intrinsics cam = camera(1280, 720);
  const testing::View v = view(0.4, 0.2, marker7(), 0.04);
  for (double exposure : {12.0, 0.02}) {
    RenderEffects fx = noisy();
    fx.exposure = exposure;
    const Shot s = shoot(v, cam, fx);
    EXPECT_NE(s.pose.status, DetectStatus::kDetected) << exposure;
    expect_no_false_detection(s, v, "exposure");
  }
}

TEST(MarkerDetector, MildBlurAndExposureStillGiveTheRightPose) {
  // The bad-image cases above are bad because of the image, not because any blur or gain fails.
  const Intrinsics cam = camera(1280, 720);
  const testing::View v = view(0.4, 0.2, marker7(), 0.04);
  RenderEffects fx = noisy();
  fx.motion_blur_px = 3;
  fx.exposure = 1.3;
  const Shot s = shoot(v, cam, fx);
  ASSERT_EQ(s.pose.status, DetectStatus::kDetected) << s.pose.why;
  expect_no_false_detection(s, v, "mild");
}

TEST(MarkerDetector, ATruncatedFrameIsABadImageNotACrash) {
  const Intrinsics cam = camera(640, 480);
  const testing::View v = view(0.3, 0.2, marker7(), 0.04);
  const Shot good = shoot(v, cam);
  ASSERT_EQ(good.pose.status, DetectStatus::kDetected) << good.pose.why;
  MarkerDetector d(cam, marker7());
  for (std::size_t bytes :
       {std::size_t{0}, std::size_t{1}, good.pixels.size() / 2, good.pixels.size() - 1}) {
    const MarkerPose p =
        d.detect(ImageView{good.pixels.data(), bytes, 640, 480, PixelFormat::kGrey8}, 0);
    EXPECT_EQ(p.status, DetectStatus::kBadImage) << bytes;
    EXPECT_NE(p.why.find("truncated frame: " + std::to_string(bytes) + " bytes"), std::string::npos)
        << p.why;
  }
  // A grey frame's bytes are a third of a colour frame.
  const MarkerPose c =
      d.detect(ImageView{good.pixels.data(), good.pixels.size(), 640, 480, PixelFormat::kBgr8}, 0);
  EXPECT_EQ(c.status, DetectStatus::kBadImage);
  const MarkerPose sized =
      d.detect(ImageView{good.pixels.data(), good.pixels.size(), 480, 640, PixelFormat::kGrey8}, 0);
  EXPECT_EQ(sized.status, DetectStatus::kBadImage);
  EXPECT_NE(sized.why.find("calibration is for 640x480"), std::string::npos) << sized.why;
  const MarkerPose none = d.detect(ImageView{nullptr, 0, 640, 480, PixelFormat::kGrey8}, 0);
  EXPECT_EQ(none.status, DetectStatus::kBadImage);
}

TEST(MarkerDetector, AnEmptySceneHasNoMarker) {
  const Intrinsics cam = camera(640, 480);
  testing::View v = view(0.3, 0.0, marker7(), 0.0);
  v.scene.marker_p_m[0] = -1;  // behind the camera
  const Shot s = shoot(v, cam, noisy());
  EXPECT_EQ(s.pose.status, DetectStatus::kNoMarker);
  EXPECT_EQ(s.pose.why, "no marker in the image");
}

TEST(SceneRenderer, TheSameSeedGivesTheSameImage) {
  const Intrinsics cam = camera(640, 480);
  const testing::View v = view(0.4, 0.2, marker7(), 0.04);
  const Shot a = shoot(v, cam, noisy()), b = shoot(v, cam, noisy());
  EXPECT_EQ(a.pixels, b.pixels);
  RenderEffects other = noisy();
  other.seed = 4;
  EXPECT_NE(shoot(v, cam, other).pixels, a.pixels);
}

}  // namespace
}  // namespace harmoni::hal::vision
