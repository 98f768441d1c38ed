#include "hal/vision/marker_camera.hpp"

#include <pthread.h>
#include <sched.h>

#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <utility>

#include "hal/vision/sim_camera.hpp"

namespace harmoni::hal::vision {

MarkerCamera::MarkerCamera(std::unique_ptr<FrameSource> source, const MarkerCameraConfig& cfg)
    : source_(std::move(source)), cfg_(cfg), detector_(cfg.cam, cfg.marker) {}

MarkerCamera::~MarkerCamera() { stop(); }

std::uint64_t MarkerCamera::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

void MarkerCamera::say(const std::string& m) const {
  if (cfg_.say) cfg_.say(m);
}

std::string MarkerCamera::open() {
  if (thread_.joinable()) return {};
  if (std::string e = source_->open(); !e.empty()) return "camera: " + e;
  connected_ = true;
  {
    std::lock_guard<std::mutex> lk(stop_mu_);
    stopping_ = false;
  }
  thread_ = std::thread([this] { run(); });
  return {};
}

void MarkerCamera::stop() {
  {
    std::lock_guard<std::mutex> lk(stop_mu_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  source_->close();
  connected_ = false;
}

bool MarkerCamera::wait_ns(std::uint64_t ns) {
  std::unique_lock<std::mutex> lk(stop_mu_);
  return !stop_cv_.wait_for(lk, std::chrono::nanoseconds(ns), [this] { return stopping_; });
}

void MarkerCamera::lost(const std::string& why) {
  ++device_errors_;
  source_->close();
  connected_ = false;
  {
    std::lock_guard<std::mutex> lk(text_mu_);
    last_error_ = why;
  }
  say("camera: '" + source_->name() + "' lost (" + why + "): no markers; reopening once a second");
}

void MarkerCamera::on_frame(const V4l2Frame& f) {
  ++frames_;
  const std::uint64_t t = f.capture_ns != 0 ? f.capture_ns : now_ns();
  last_capture_ns_ = t;
  const MarkerPose p = detector_.detect(
      ImageView{f.grey.data(), f.grey.size(), f.width_px, f.height_px, PixelFormat::kGrey8}, t);
  switch (p.status) {
    case DetectStatus::kDetected: {
      ++detections_;
      Published out;
      out.seq = ++published_seq_;
      out.capture_ns = t;
      out.marker = SimCamera::core_detection(p, cfg_.object_half_m);
      box_.write(out);
      break;
    }
    case DetectStatus::kNoMarker:
      ++no_marker_;
      break;
    case DetectStatus::kOtherIdOnly:
      ++other_id_;
      break;
    case DetectStatus::kPoseRejected:
      ++rejected_;
      break;
    case DetectStatus::kBadImage:
      ++decode_errors_;
      break;
  }
}

void MarkerCamera::run() {
  // Normal priority whatever the starting thread had: the camera never competes with the
  // executive or the FCI threads.
  sched_param sp{};
  sp.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  (void)pthread_setname_np(pthread_self(), "harmoni-camera");
  V4l2Frame frame;
  std::uint64_t last_frame_ns = now_ns();
  std::uint64_t next_open_ns = 0;
  bool open = true;
  for (;;) {
    {
      std::lock_guard<std::mutex> lk(stop_mu_);
      if (stopping_) return;
    }
    if (!open) {
      const std::uint64_t now = now_ns();
      if (now >= next_open_ns) {
        const std::string e = source_->open();
        next_open_ns = now + cfg_.reopen_ns;
        if (e.empty()) {
          open = true;
          connected_ = true;
          ++reopens_;
          last_frame_ns = now;
          say("camera: '" + source_->name() + "' reopened, capturing again");
          continue;
        }
        std::lock_guard<std::mutex> lk(text_mu_);
        last_error_ = e;
      }
      if (!wait_ns(20000000u)) return;
      continue;
    }
    GrabFailure failure = GrabFailure::kNone;
    const std::string e = source_->grab(frame, cfg_.grab_timeout_ms, failure);
    const std::uint64_t now = now_ns();
    if (e.empty()) {
      last_frame_ns = now;
      on_frame(frame);
      continue;
    }
    switch (failure) {
      case GrabFailure::kBadFrame:
        ++decode_errors_;
        last_frame_ns = now;
        if (!bad_frame_said_) {
          bad_frame_said_ = true;
          say("camera: " + e + " (skipped; further ones are only counted)");
        }
        break;
      case GrabFailure::kTimeout:
        if (now > last_frame_ns + cfg_.stall_ns) {
          lost("no frame for " + std::to_string(cfg_.stall_ns / 1000000u) + " ms");
          open = false;
          next_open_ns = now + cfg_.reopen_ns;
        }
        break;
      default:
        lost(e);
        open = false;
        next_open_ns = now + cfg_.reopen_ns;
        break;
    }
  }
}

bool MarkerCamera::take(app::MarkerDetection& out) {
  Published p;
  if (!box_.read(p) || p.seq == taken_seq_) return false;
  taken_seq_ = p.seq;
  out = p.marker;
  // The age against the executive's clock (CLOCK_MONOTONIC, as the capture stamp) in frames.
  const std::uint64_t now = now_ns();
  const std::uint64_t age_ns = now > p.capture_ns ? now - p.capture_ns : 0;
  const std::uint64_t period_ns = cfg_.frame_period_ns > 0 ? cfg_.frame_period_ns : 1;
  const std::uint64_t age_frames = age_ns / period_ns;
  out.age_frames = age_frames > 0xffffffffu ? 0xffffffffu : static_cast<std::uint32_t>(age_frames);
  return true;
}

MarkerCameraCounters MarkerCamera::counters() const {
  MarkerCameraCounters c;
  c.connected = connected_;
  c.frames = frames_;
  c.detections = detections_;
  c.no_marker = no_marker_;
  c.other_id = other_id_;
  c.rejected = rejected_;
  c.decode_errors = decode_errors_;
  c.device_errors = device_errors_;
  c.reopens = reopens_;
  c.last_capture_ns = last_capture_ns_;
  return c;
}

std::string MarkerCamera::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%dx%d, marker id %d (%.3f m, dictionary %d), intrinsics from ",
                cfg_.cam.width_px, cfg_.cam.height_px, cfg_.marker.id, cfg_.marker.size_m,
                cfg_.marker.dictionary);
  return "camera: '" + source_->name() + "' " + buf + cfg_.intrinsics_from;
}

std::vector<std::string> MarkerCamera::status_lines() const {
  const MarkerCameraCounters c = counters();
  std::string age = "none yet";
  if (c.last_capture_ns != 0) {
    const std::uint64_t now = now_ns();
    char a[32];
    std::snprintf(
        a, sizeof a, "%.0f ms",
        now > c.last_capture_ns ? static_cast<double>(now - c.last_capture_ns) / 1e6 : 0.0);
    age = a;
  }
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "; frames %" PRIu64 ", detections %" PRIu64 ", no marker %" PRIu64
                ", other ids %" PRIu64 ", rejected %" PRIu64 ", decode errors %" PRIu64
                ", device errors %" PRIu64 ", reopens %" PRIu64 ", last capture ",
                c.frames, c.detections, c.no_marker, c.other_id, c.rejected, c.decode_errors,
                c.device_errors, c.reopens);
  std::string line = "camera: '" + source_->name() + "' " +
                     (c.connected ? "capturing" : "not connected") + buf + age;
  if (c.last_capture_ns != 0) line += " ago";
  if (!c.connected) {
    std::lock_guard<std::mutex> lk(text_mu_);
    if (!last_error_.empty()) line += "; " + last_error_;
  }
  return {describe(), line};
}

}  // namespace harmoni::hal::vision
