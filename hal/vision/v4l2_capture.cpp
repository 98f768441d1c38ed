#include "hal/vision/v4l2_capture.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "hal/vision/jpeg_grey.hpp"

namespace harmoni::hal::vision {
namespace {

int xioctl(int fd, unsigned long req, void* arg) {
  int r;
  do {
    r = ioctl(fd, req, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

std::string fourcc_text(std::uint32_t f) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i)
    s[static_cast<std::size_t>(i)] = static_cast<char>((f >> (8 * i)) & 0xFF);
  return s;
}

}  // namespace

V4l2Capture::~V4l2Capture() { close(); }

std::string V4l2Capture::fail(const std::string& what) {
  const std::string e = device_ + ": " + what;
  close();
  return e;
}

std::string V4l2Capture::open(const std::string& device, int width_px, int height_px) {
  close();
  device_ = device;
  struct stat st {};
  if (stat(device.c_str(), &st) != 0) {
    return device + ": " + std::strerror(errno) + " (is the camera plugged in?)";
  }
  if (!S_ISCHR(st.st_mode)) return device + ": not a device (a V4L2 camera is /dev/videoN)";
  fd_ = ::open(device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail(std::string("cannot open: ") + std::strerror(errno));
  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) {
    return fail("not a V4L2 device (VIDIOC_QUERYCAP: " + std::string(std::strerror(errno)) + ")");
  }
  card_.assign(reinterpret_cast<const char*>(cap.card),
               strnlen(reinterpret_cast<const char*>(cap.card), sizeof cap.card));
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
    return fail("'" + card_ + "' is not a video capture device (a metadata or output node?)");
  }
  if ((caps & V4L2_CAP_STREAMING) == 0) return fail("'" + card_ + "' cannot stream (no mmap I/O)");
  // YUYV first (no decoding, Y is the grey image), MJPG when the camera offers only that at
  // this size.
  for (std::uint32_t want : {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG}) {
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = static_cast<std::uint32_t>(width_px);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(height_px);
    fmt.fmt.pix.pixelformat = want;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) continue;
    if (fmt.fmt.pix.pixelformat != want) continue;
    if (fmt.fmt.pix.width != static_cast<std::uint32_t>(width_px) ||
        fmt.fmt.pix.height != static_cast<std::uint32_t>(height_px)) {
      return fail("the camera offers " + std::to_string(fmt.fmt.pix.width) + "x" +
                  std::to_string(fmt.fmt.pix.height) + " " + fourcc_text(want) +
                  ", not the robot file's " + std::to_string(width_px) + "x" +
                  std::to_string(height_px));
    }
    fourcc_ = want;
    bytes_per_line_ = fmt.fmt.pix.bytesperline;
    break;
  }
  if (fourcc_ == 0) return fail("neither YUYV nor MJPG at this size (VIDIOC_S_FMT refused both)");
  width_px_ = width_px;
  height_px_ = height_px;
  v4l2_requestbuffers req{};
  req.count = 4;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0 || req.count < 2) {
    return fail("cannot get mmap buffers (VIDIOC_REQBUFS)");
  }
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) return fail("VIDIOC_QUERYBUF failed");
    void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail(std::string("mmap: ") + std::strerror(errno));
    buffers_.push_back(Buffer{p, b.length});
    if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) return fail("VIDIOC_QBUF failed");
  }
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) {
    return fail(std::string("VIDIOC_STREAMON: ") + std::strerror(errno));
  }
  streaming_ = true;
  return {};
}

std::string V4l2Capture::to_grey(std::uint32_t fourcc, const std::uint8_t* data, std::size_t bytes,
                                 std::uint32_t bytes_per_line, int width_px, int height_px,
                                 V4l2Frame& out) {
  out.width_px = width_px;
  out.height_px = height_px;
  out.bytes_used = bytes;
  const std::size_t pixels =
      static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px);
  out.grey.resize(pixels);
  if (fourcc == V4L2_PIX_FMT_YUYV) {
    const std::size_t need =
        static_cast<std::size_t>(bytes_per_line) * static_cast<std::size_t>(height_px);
    if (bytes < need || bytes_per_line < 2u * static_cast<std::uint32_t>(width_px)) {
      return "a short or damaged frame (" + std::to_string(bytes) + " of " + std::to_string(need) +
             " bytes)";
    }
    for (int y = 0; y < height_px; ++y) {
      const std::uint8_t* row = data + static_cast<std::size_t>(y) * bytes_per_line;
      std::uint8_t* o = out.grey.data() + static_cast<std::size_t>(y) * width_px;
      for (int x = 0; x < width_px; ++x) o[x] = row[2 * x];  // Y0 U Y1 V
    }
    return {};
  }
  if (fourcc == V4L2_PIX_FMT_MJPEG) {
    return decode_jpeg_grey(data, bytes, width_px, height_px, out.grey.data());
  }
  return "a frame in " + fourcc_text(fourcc) + ", neither YUYV nor MJPG";
}

std::string V4l2Capture::grab(V4l2Frame& out, int timeout_ms) {
  last_failure_ = GrabFailure::kDevice;
  if (fd_ < 0) return "the camera is not open";
  pollfd pfd{fd_, POLLIN, 0};
  const int n = poll(&pfd, 1, timeout_ms);
  if (n == 0) {
    last_failure_ = GrabFailure::kTimeout;
    return device_ + ": no frame within " + std::to_string(timeout_ms) + " ms";
  }
  if (n < 0) {
    if (errno == EINTR) last_failure_ = GrabFailure::kTimeout;
    return device_ + ": poll: " + std::strerror(errno);
  }
  if ((pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0 && (pfd.revents & POLLIN) == 0) {
    return device_ + ": the device reports an error (unplugged?)";
  }
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
    if (errno == EAGAIN) {
      last_failure_ = GrabFailure::kTimeout;
      return device_ + ": no frame ready";
    }
    return device_ + ": VIDIOC_DQBUF: " + std::strerror(errno) + " (unplugged?)";
  }
  const auto* data = static_cast<const std::uint8_t*>(buffers_[b.index].start);
  out.sequence = b.sequence;
  out.capture_ns = static_cast<std::uint64_t>(b.timestamp.tv_sec) * 1000000000u +
                   static_cast<std::uint64_t>(b.timestamp.tv_usec) * 1000u;
  std::string err;
  if ((b.flags & V4L2_BUF_FLAG_ERROR) != 0) {
    out.bytes_used = b.bytesused;
    err = device_ + ": the driver marked the frame damaged (V4L2_BUF_FLAG_ERROR)";
  } else {
    err = to_grey(fourcc_, data, std::min<std::size_t>(b.bytesused, buffers_[b.index].length),
                  bytes_per_line_, width_px_, height_px_, out);
    if (!err.empty()) err = device_ + ": " + err;
  }
  last_failure_ = err.empty() ? GrabFailure::kNone : GrabFailure::kBadFrame;
  if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) {
    last_failure_ = GrabFailure::kDevice;
    if (err.empty()) err = device_ + ": VIDIOC_QBUF: " + std::strerror(errno);
  }
  return err;
}

void V4l2Capture::close() {
  if (fd_ >= 0 && streaming_) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  streaming_ = false;
  for (const Buffer& b : buffers_) munmap(b.start, b.length);
  buffers_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  fourcc_ = 0;
}

}  // namespace harmoni::hal::vision
