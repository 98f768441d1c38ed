#pragma once
// Frames from a V4L2 capture device (a UVC camera such as the RealSense colour stream):
// VIDIOC_QUERYCAP, S_FMT YUYV (else MJPG) at the robot file's size, mmap streaming with four
// buffers, DQBUF/QBUF, the driver's timestamps. Frames come out grey (YUYV's Y plane, or the
// MJPG decoded by libjpeg straight to grey: hal/vision/jpeg_grey.hpp, no OpenCV imgcodecs) for
// the marker detector. Every failure is a sentence naming the device.
//
// Tested without a camera only: a missing device, a device that is not a capture device
// (/dev/null), and the conversion of a delivered buffer (YUYV and MJPG) through to_grey().
// Streaming and the timestamps are untested on this machine.
#include <cstdint>
#include <string>
#include <vector>

namespace harmoni::hal::vision {

struct V4l2Frame {
  std::vector<std::uint8_t> grey;  // width * height, row-major
  int width_px = 0, height_px = 0;
  std::uint64_t capture_ns = 0;  // the driver's timestamp (CLOCK_MONOTONIC for UVC)
  std::uint32_t sequence = 0;
  std::size_t bytes_used = 0;  // what the driver delivered (a short YUYV frame is refused)
};

// What a failed grab() was: a frame that arrived but is unusable (the device is fine), or the
// device itself failing (reopen it).
enum class GrabFailure : std::uint8_t { kNone, kTimeout, kBadFrame, kDevice };

class V4l2Capture {
 public:
  V4l2Capture() = default;
  ~V4l2Capture();
  V4l2Capture(const V4l2Capture&) = delete;
  V4l2Capture& operator=(const V4l2Capture&) = delete;

  // "" or why the device cannot stream at width x height.
  std::string open(const std::string& device, int width_px, int height_px);
  // Waits up to timeout_ms for the next frame; "" or why there is none (last_failure() says
  // which kind).
  std::string grab(V4l2Frame& out, int timeout_ms);
  GrabFailure last_failure() const { return last_failure_; }
  void close();

  // A delivered buffer (fourcc V4L2_PIX_FMT_YUYV or V4L2_PIX_FMT_MJPEG, `bytes` used of it) to
  // out.grey at width x height: "" or why the frame is unusable (a short YUYV frame, an MJPG
  // that does not decode to that size). What grab() does with each buffer.
  static std::string to_grey(std::uint32_t fourcc, const std::uint8_t* data, std::size_t bytes,
                             std::uint32_t bytes_per_line, int width_px, int height_px,
                             V4l2Frame& out);

  bool is_open() const { return fd_ >= 0; }
  const std::string& card() const { return card_; }
  std::uint32_t fourcc() const { return fourcc_; }

 private:
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  std::string fail(const std::string& what);

  int fd_ = -1;
  std::string device_, card_;
  std::uint32_t fourcc_ = 0;
  int width_px_ = 0, height_px_ = 0;
  std::uint32_t bytes_per_line_ = 0;
  std::vector<Buffer> buffers_;
  bool streaming_ = false;
  GrabFailure last_failure_ = GrabFailure::kNone;
};

}  // namespace harmoni::hal::vision
