// The robot's camera marker feed (hal/vision/marker_camera) without a camera: a FrameSource fed
// rendered frames of the marker at a known pose (the simulator's renderer), through the worker
// thread and the mailbox into the CycleInput the robot's sensor source fills; a device that
// fails and comes back; frames that do not decode; a missing device at the start.
#include "hal/vision/marker_camera.hpp"

#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>
#include <vector>

#include "hal/target/lidar_sensors.hpp"
#include "hal/target/robot_camera.hpp"
#include "hal/vision/camera_calibration.hpp"
#include "hal/vision/sim_camera.hpp"
#include "hal/ydlidar/ydlidar_emulator.hpp"
#include "tests/vision/render_fixture.hpp"

namespace harmoni::hal::vision {
namespace {

template <typename Cond>
bool eventually(Cond c, double seconds = 20.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (c()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return c();
}

struct Said {
  std::mutex mu;
  std::vector<std::string> lines;
  std::function<void(const std::string&)> fn() {
    return [this](const std::string& m) {
      std::lock_guard<std::mutex> lk(mu);
      lines.push_back(m);
    };
  }
  int count(const std::string& part) {
    std::lock_guard<std::mutex> lk(mu);
    int n = 0;
    for (const std::string& l : lines) n += l.find(part) != std::string::npos ? 1 : 0;
    return n;
  }
};

// What the test's camera does on each grab; the test changes it while the worker runs.
struct Script {
  std::mutex mu;
  bool present = true;              // open() succeeds
  bool failing = false;             // grab() is a device error
  bool bad_frames = false;          // grab() is a frame that does not decode
  bool mjpg = false;                // frames are delivered as MJPG and decoded like the camera's
  std::uint64_t stamp_back_ns = 0;  // frames are stamped this long before they are grabbed
  int opens = 0;
};

class RenderedSource : public FrameSource {
 public:
  RenderedSource(Script& s, const std::vector<std::uint8_t>& grey, int w, int h)
      : s_(s), grey_(grey), w_(w), h_(h) {
    const cv::Mat m(h, w, CV_8U, const_cast<std::uint8_t*>(grey.data()));
    cv::imencode(".jpg", m, jpeg_, {cv::IMWRITE_JPEG_QUALITY, 95});
  }
  std::string open() override {
    std::lock_guard<std::mutex> lk(s_.mu);
    ++s_.opens;
    return s_.present ? ""
                      : "/dev/video-test: No such file or directory (is the camera plugged in?)";
  }
  std::string grab(V4l2Frame& out, int timeout_ms, GrabFailure& failure) override {
    (void)timeout_ms;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a camera's frame period, short
    std::lock_guard<std::mutex> lk(s_.mu);
    if (s_.failing) {
      failure = GrabFailure::kDevice;
      return "/dev/video-test: VIDIOC_DQBUF: No such device (unplugged?)";
    }
    std::string e;
    if (s_.bad_frames) {
      const std::vector<std::uint8_t> junk(100, 0x11);
      e = V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, junk.data(), junk.size(), 0, w_, h_, out);
    } else if (s_.mjpg) {
      e = V4l2Capture::to_grey(V4L2_PIX_FMT_MJPEG, jpeg_.data(), jpeg_.size(), 0, w_, h_, out);
    } else {
      out.grey = grey_;
      out.width_px = w_;
      out.height_px = h_;
    }
    out.capture_ns = MarkerCamera::now_ns() - s_.stamp_back_ns;
    failure = e.empty() ? GrabFailure::kNone : GrabFailure::kBadFrame;
    return e.empty() ? e : "/dev/video-test: " + e;
  }
  void close() override {}
  std::string name() const override { return "/dev/video-test"; }

 private:
  Script& s_;
  std::vector<std::uint8_t> grey_, jpeg_;
  int w_, h_;
};

struct Rig {
  Script script;
  Said said;
  testing::View view = testing::view(0.5, 0.3, testing::marker7(), 0.04, 0.03, -0.02);
  Intrinsics cam = testing::camera(640, 480);
  std::unique_ptr<MarkerCamera> camera;
  double want_m[3] = {0, 0, 0};  // the object's centre in the camera frame, from the truth

  Rig() {
    SceneRenderer r(cam);
    std::vector<std::uint8_t> px;
    r.render(view.scene, view.cam_p, view.cam_R, RenderEffects{}, px);
    MarkerCameraConfig c;
    c.cam = cam;
    c.marker = testing::marker7();
    c.intrinsics_from = "the test";
    c.reopen_ns = 20000000u;  // fast retries for the test
    c.say = said.fn();
    camera =
        std::make_unique<MarkerCamera>(std::make_unique<RenderedSource>(script, px, 640, 480), c);
    MarkerPose truth;
    testing::truth(view, truth.t_m, truth.R);
    SimCamera::object_in_camera(truth, 0.02, want_m);
  }
  // Reads until a marker arrives.
  bool marker(app::MarkerDetection& m) {
    return eventually([&] { return camera->take(m); });
  }
};

// The tolerance: 1 cm at 0.5 m (the detector's accuracy at 640x480, tests/vision
// marker_detector_test: under 1 % of the distance), on each axis of the object's centre.
constexpr double kTol_m = 0.01;

TEST(MarkerCamera, RenderedFramesBecomeTheCoresMarkerInTheCameraFrame) {
  Rig r;
  ASSERT_EQ(r.camera->open(), "");
  app::MarkerDetection m;
  ASSERT_TRUE(r.marker(m));
  EXPECT_EQ(m.marker_id, 7u);
  EXPECT_NEAR(m.x_m, r.want_m[0], kTol_m);
  EXPECT_NEAR(m.y_m, r.want_m[1], kTol_m);
  EXPECT_NEAR(m.z_m, r.want_m[2], kTol_m);
  // The object's centre, not the sticker's: half the 4 cm cube behind it (along the view here).
  EXPECT_GT(m.z_m, 0.5);
  // Taken once: after the worker stops, the one possibly in flight is taken, then nothing.
  r.camera->stop();
  app::MarkerDetection again;
  (void)r.camera->take(again);
  EXPECT_FALSE(r.camera->take(again));
  const MarkerCameraCounters c = r.camera->counters();
  EXPECT_GT(c.frames, 0u);
  EXPECT_GT(c.detections, 0u);
  EXPECT_EQ(c.decode_errors, 0u);
  EXPECT_EQ(c.device_errors, 0u);
}

// The detection carries the detector's reprojection error and its age in the core's frames
// (1 ms), from the capture stamp to the take: at least the 250 ms the frames are stamped back.
TEST(MarkerCamera, DetectionsCarryTheReprojectionErrorAndTheirAgeInFrames) {
  Rig r;
  r.script.stamp_back_ns = 250000000u;
  ASSERT_EQ(r.camera->open(), "");
  app::MarkerDetection m;
  ASSERT_TRUE(r.marker(m));
  EXPECT_GT(m.reproj_err_px, 0.0);  // a real fit of four detected corners is never exact
  EXPECT_LE(m.reproj_err_px, DetectorLimits{}.max_reprojection_px);
  EXPECT_GE(m.age_frames, 250u);
}

TEST(MarkerCamera, MjpgFramesDecodedWithLibjpegGiveTheSamePose) {
  Rig r;
  r.script.mjpg = true;
  ASSERT_EQ(r.camera->open(), "");
  app::MarkerDetection m;
  ASSERT_TRUE(r.marker(m));
  EXPECT_EQ(m.marker_id, 7u);
  EXPECT_NEAR(m.x_m, r.want_m[0], kTol_m);
  EXPECT_NEAR(m.y_m, r.want_m[1], kTol_m);
  EXPECT_NEAR(m.z_m, r.want_m[2], kTol_m);
}

TEST(MarkerCamera, StatusLinesCarryTheCounters) {
  Rig r;
  ASSERT_EQ(r.camera->open(), "");
  app::MarkerDetection m;
  ASSERT_TRUE(r.marker(m));
  const std::vector<std::string> lines = r.camera->status_lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "camera: '/dev/video-test' 640x480, marker id 7 (0.030 m, dictionary 0), intrinsics "
            "from the test");
  EXPECT_EQ(lines[1].rfind("camera: '/dev/video-test' capturing; frames ", 0), 0u) << lines[1];
  for (const char* part : {", detections ", ", decode errors 0", ", device errors 0", ", reopens 0",
                           ", last capture "}) {
    EXPECT_NE(lines[1].find(part), std::string::npos) << part << " in " << lines[1];
  }
  EXPECT_NE(lines[1].find(" ms ago"), std::string::npos) << lines[1];
}

TEST(MarkerCamera, AFailingDeviceIsSaidOnceReopenedAndTheMarkersComeBack) {
  Rig r;
  ASSERT_EQ(r.camera->open(), "");
  app::MarkerDetection m;
  ASSERT_TRUE(r.marker(m));
  {
    std::lock_guard<std::mutex> lk(r.script.mu);
    r.script.failing = true;
    r.script.present = false;  // unplugged: reopening fails too
  }
  ASSERT_TRUE(eventually([&] { return r.script.opens >= 4; }));  // retried, not given up
  // No markers while it is gone (drain the one that may have been in flight).
  (void)r.camera->take(m);
  EXPECT_FALSE(r.camera->take(m));
  EXPECT_EQ(r.said.count("lost (/dev/video-test: VIDIOC_DQBUF: No such device (unplugged?)): "
                         "no markers; reopening once a second"),
            1);
  MarkerCameraCounters c = r.camera->counters();
  EXPECT_FALSE(c.connected);
  EXPECT_EQ(c.device_errors, 1u);
  const std::vector<std::string> lines = r.camera->status_lines();
  EXPECT_NE(lines[1].find("not connected"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("No such file or directory (is the camera plugged in?)"),
            std::string::npos)
      << lines[1];
  {
    std::lock_guard<std::mutex> lk(r.script.mu);
    r.script.failing = false;
    r.script.present = true;
  }
  ASSERT_TRUE(r.marker(m));
  EXPECT_EQ(m.marker_id, 7u);
  EXPECT_EQ(r.said.count("camera: '/dev/video-test' reopened, capturing again"), 1);
  c = r.camera->counters();
  EXPECT_TRUE(c.connected);
  EXPECT_EQ(c.reopens, 1u);
  EXPECT_EQ(r.said.count("lost"), 1);  // said once for all the failed reopens
}

TEST(MarkerCamera, FramesThatDoNotDecodeAreCountedAndSaidOnce) {
  Rig r;
  r.script.bad_frames = true;
  ASSERT_EQ(r.camera->open(), "");
  ASSERT_TRUE(eventually([&] { return r.camera->counters().decode_errors >= 5; }));
  app::MarkerDetection m;
  EXPECT_FALSE(r.camera->take(m));
  EXPECT_EQ(r.said.count("/dev/video-test: an MJPG frame that does not decode (libjpeg: "), 1);
  EXPECT_EQ(r.camera->counters().device_errors, 0u);  // the device itself is fine
  {
    std::lock_guard<std::mutex> lk(r.script.mu);
    r.script.bad_frames = false;
  }
  ASSERT_TRUE(r.marker(m));
}

TEST(MarkerCamera, AMissingDeviceAtTheStartIsAClearError) {
  MarkerCameraConfig c;
  c.cam = testing::camera(640, 480);
  c.marker = testing::marker7();
  MarkerCamera cam(std::make_unique<V4l2FrameSource>("/dev/video-harmoni-none", 640, 480), c);
  EXPECT_EQ(cam.open(),
            "camera: /dev/video-harmoni-none: No such file or directory (is the camera plugged "
            "in?)");
}

// The robot's sensor source (harmoni-fw --robot): the lidar from its emulator, the camera from
// rendered frames; read() sets has_marker when a detection arrived since the last read.
TEST(MarkerCamera, TheRobotsSensorSourceHandsTheMarkerToTheCycleInput) {
  ydlidar::EmulatorConfig ec;
  ec.range_m = [](double) { return 2.0; };
  ydlidar::Emulator emu(ec);
  ASSERT_EQ(emu.start(), "");
  Rig r;
  const double want[3] = {r.want_m[0], r.want_m[1], r.want_m[2]};
  LidarSensors s(emu.path(), app::BasePose{}, nullptr, std::move(r.camera));
  ASSERT_EQ(s.open(), "");
  app::CycleInput in;
  std::uint64_t frame = 0;
  ASSERT_TRUE(eventually([&] {
    in = app::CycleInput{};
    s.read(frame++, in);
    return in.has_marker;
  }));
  EXPECT_EQ(in.marker.marker_id, 7u);
  EXPECT_NEAR(in.marker.x_m, want[0], kTol_m);
  EXPECT_NEAR(in.marker.y_m, want[1], kTol_m);
  EXPECT_NEAR(in.marker.z_m, want[2], kTol_m);
  const std::vector<std::string> lines = s.status_lines();
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_NE(lines[0].find("the eye-in-hand camera's markers"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[4].rfind("camera: '/dev/video-test' capturing; frames ", 0), 0u) << lines[4];
}

TEST(MarkerCamera, AMissingCameraRefusesTheRunAsAMissingLidarDoes) {
  ydlidar::EmulatorConfig ec;
  ec.range_m = [](double) { return 2.0; };
  ydlidar::Emulator emu(ec);
  ASSERT_EQ(emu.start(), "");
  MarkerCameraConfig c;
  c.cam = testing::camera(640, 480);
  c.marker = testing::marker7();
  LidarSensors s(emu.path(), app::BasePose{}, nullptr,
                 std::make_unique<MarkerCamera>(
                     std::make_unique<V4l2FrameSource>("/dev/video-harmoni-none", 640, 480), c));
  EXPECT_EQ(s.open(),
            "camera: /dev/video-harmoni-none: No such file or directory (is the camera plugged "
            "in?)");
}

// harmoni-fw --robot's camera from the robot file: devices.cameras[0], [camera], [marker].
TEST(MarkerCamera, TheRobotFilesCameraIsTheFirstDeviceWithItsIntrinsicsAndMarker) {
  RobotDescription robot = builtin_robot();
  robot.devices.cameras = {"/dev/video-harmoni-none", "/dev/video9"};
  std::string e;
  std::unique_ptr<MarkerFeed> cam = make_robot_camera(robot, nullptr, e);
  ASSERT_EQ(e, "");
  ASSERT_NE(cam, nullptr);
  EXPECT_EQ(cam->describe(),
            "camera: '/dev/video-harmoni-none' 1280x720, marker id 7 (0.030 m, dictionary 0), "
            "intrinsics from the robot file's [camera], no distortion");
  EXPECT_EQ(cam->open(),
            "camera: /dev/video-harmoni-none: No such file or directory (is the camera plugged "
            "in?)");
}

TEST(MarkerCamera, ACalibrationFileForAnotherSizeOrMissingOrNoCameraIsRefused) {
  RobotDescription robot = builtin_robot();
  std::string e;
  robot.devices.cameras.clear();
  EXPECT_EQ(make_robot_camera(robot, nullptr, e), nullptr);
  EXPECT_EQ(e, "camera: the robot file lists no camera (devices.cameras)");
  robot.devices.cameras = {"/dev/video0"};
  robot.camera.calibration_file = "/nonexistent-harmoni/cam.yaml";
  EXPECT_EQ(make_robot_camera(robot, nullptr, e), nullptr);
  EXPECT_EQ(e.rfind("camera: /nonexistent-harmoni/cam.yaml", 0), 0u) << e;
  char dir[] = "/tmp/harmoni-cam-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/cam.yaml";
  Intrinsics small = testing::camera(640, 480);
  small.distortion = {0.1, -0.05, 0, 0, 0};
  ASSERT_EQ(save_calibration(path, small, 0.3), "");
  robot.camera.calibration_file = path;
  EXPECT_EQ(make_robot_camera(robot, nullptr, e), nullptr);
  EXPECT_EQ(e, "camera: " + path + " is for 640x480 images, the robot file's camera is 1280x720");
  robot.camera.width_px = 640;
  robot.camera.height_px = 480;
  std::unique_ptr<MarkerFeed> cam = make_robot_camera(robot, nullptr, e);
  ASSERT_NE(cam, nullptr) << e;
  EXPECT_NE(
      cam->describe().find("640x480, marker id 7 (0.030 m, dictionary 0), intrinsics from " + path),
      std::string::npos)
      << cam->describe();
  std::remove(path.c_str());
  ::rmdir(dir);
}

}  // namespace
}  // namespace harmoni::hal::vision
