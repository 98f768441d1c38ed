#include "hal/vision/sim_camera.hpp"

#include <cmath>
#include <opencv2/aruco.hpp>

namespace harmoni::hal::vision {
namespace {

constexpr double kStickerLift_m = 0.0005;  // the sticker's thickness: it is drawn over the face

RenderBox box(double x0, double y0, double z0, double x1, double y1, double z1, double grey) {
  RenderBox b;
  b.lo_m[0] = x0;
  b.lo_m[1] = y0;
  b.lo_m[2] = z0;
  b.hi_m[0] = x1;
  b.hi_m[1] = y1;
  b.hi_m[2] = z1;
  b.grey = grey;
  return b;
}

void mul(const double A[9], const double B[9], double out[9]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out[3 * r + c] = A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c];
    }
  }
}

}  // namespace

std::string SimCamera::check(const SimCameraConfig& cfg) {
  if (cfg.marker.dictionary < 0 || cfg.marker.dictionary > cv::aruco::DICT_APRILTAG_36h11) {
    return "unknown ArUco dictionary " + std::to_string(cfg.marker.dictionary);
  }
  const int n = cv::aruco::getPredefinedDictionary(cfg.marker.dictionary)->bytesList.rows;
  for (int id : {cfg.marker.id, cfg.printed_id < 0 ? cfg.marker.id : cfg.printed_id}) {
    if (id < 0 || id >= n) {
      return "marker id " + std::to_string(id) + " is not in the robot's dictionary (ids 0 to " +
             std::to_string(n - 1) + ")";
    }
  }
  if (cfg.cam.width_px <= 0 || cfg.cam.height_px <= 0) return "the camera has no image size";
  return {};
}

SimCamera::SimCamera(const Scenario& sc, const SimCameraConfig& cfg)
    : cfg_(cfg), renderer_(cfg.cam), detector_(cfg.cam, cfg.marker) {
  scene_.marker = cfg.marker;
  if (cfg.printed_id >= 0) scene_.marker.id = cfg.printed_id;
  scene_.sticker_size_m = cfg.object_size_m;
  // The room's walls (2.5 m high, 0.1 m thick), the boxes, the stand; the object is added per
  // capture where it is.
  constexpr double kWallH = 2.5, kT = 0.1;
  scene_.boxes.push_back(box(-kT, -kT, 0, sc.room_x_m + kT, 0, kWallH, 170));
  scene_.boxes.push_back(box(-kT, sc.room_y_m, 0, sc.room_x_m + kT, sc.room_y_m + kT, kWallH, 170));
  scene_.boxes.push_back(box(-kT, 0, 0, 0, sc.room_y_m, kWallH, 160));
  scene_.boxes.push_back(box(sc.room_x_m, 0, 0, sc.room_x_m + kT, sc.room_y_m, kWallH, 160));
  for (const Obstacle& o : sc.obstacles) {
    scene_.boxes.push_back(box(o.x_m - o.size_x_m / 2, o.y_m - o.size_y_m / 2, 0,
                               o.x_m + o.size_x_m / 2, o.y_m + o.size_y_m / 2, o.height_m, 120));
  }
  const double s = cfg.stand_half_m;
  scene_.boxes.push_back(box(sc.object_x_m - s, sc.object_y_m - s, 0, sc.object_x_m + s,
                             sc.object_y_m + s, sc.object_z_m, 100));
  scene_.boxes.push_back(RenderBox{});  // the object, placed per capture
  worker_ = std::thread([this] { run(); });
}

SimCamera::~SimCamera() {
  {
    std::lock_guard<std::mutex> l(mu_);
    quit_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

WorldPose SimCamera::marker_pose(const WorldPose& obj) const {
  const double* n = cfg_.face;
  const bool top = std::fabs(n[2]) > 0.5;
  const double up[3] = {top ? 1.0 : 0.0, 0.0, top ? 0.0 : 1.0};
  // Marker axes in the object frame: x = up x n, y = up, z = n.
  const double x[3] = {up[1] * n[2] - up[2] * n[1], up[2] * n[0] - up[0] * n[2],
                       up[0] * n[1] - up[1] * n[0]};
  const double Rom[9] = {x[0], up[0], n[0], x[1], up[1], n[1], x[2], up[2], n[2]};
  WorldPose m;
  mul(obj.R, Rom, m.R);
  const double d = cfg_.object_size_m / 2 + kStickerLift_m;
  for (int r = 0; r < 3; ++r) {
    m.p_m[r] =
        obj.p_m[r] + d * (obj.R[3 * r] * n[0] + obj.R[3 * r + 1] * n[1] + obj.R[3 * r + 2] * n[2]);
  }
  return m;
}

void SimCamera::object_in_camera(const MarkerPose& m, double half_size_m, double out[3]) {
  const double d = half_size_m + kStickerLift_m;
  for (int r = 0; r < 3; ++r) out[r] = m.t_m[r] - d * m.R[3 * r + 2];
}

app::MarkerDetection SimCamera::core_detection(const MarkerPose& m, double half_size_m) {
  double obj_m[3];
  object_in_camera(m, half_size_m, obj_m);
  app::MarkerDetection d;
  d.marker_id = static_cast<std::uint32_t>(m.id);
  d.x_m = obj_m[0];
  d.y_m = obj_m[1];
  d.z_m = obj_m[2];
  d.reproj_err_px = m.reprojection_px;
  return d;
}

MarkerPose SimCamera::process(std::uint64_t capture_ns, const WorldPose& camera,
                              const WorldPose& object) {
  const WorldPose mk = marker_pose(object);
  for (int i = 0; i < 3; ++i) scene_.marker_p_m[i] = mk.p_m[i];
  for (int i = 0; i < 9; ++i) scene_.marker_R[i] = mk.R[i];
  // The object as an axis-aligned cube around its centre (it stands upright until grasped;
  // once in the hand only the sticker's pose matters).
  const double h = cfg_.object_size_m / 2;
  scene_.boxes.back() = box(object.p_m[0] - h, object.p_m[1] - h, object.p_m[2] - h,
                            object.p_m[0] + h, object.p_m[1] + h, object.p_m[2] + h, 200);
  if (!renderer_.marker_in_view(scene_, camera.p_m, camera.R)) {
    MarkerPose p;
    p.status = DetectStatus::kNoMarker;
    p.why = "the marker is outside the image (not rendered)";
    p.capture_ns = capture_ns;
    return p;
  }
  RenderEffects fx = cfg_.effects;
  fx.seed = cfg_.seed * 1000003u + job_index_;
  renderer_.render(scene_, camera.p_m, camera.R, fx, image_);
  ImageView im{image_.data(), image_.size(), cfg_.cam.width_px, cfg_.cam.height_px,
               PixelFormat::kGrey8};
  rendered_ = true;
  return detector_.detect(im, capture_ns);
}

void SimCamera::run() {
  std::unique_lock<std::mutex> l(mu_);
  for (;;) {
    cv_.wait(l, [this] { return quit_ || pending_; });
    if (quit_) return;
    pending_ = false;
    const std::uint64_t t = job_ns_;
    const WorldPose cam = job_camera_, obj = job_object_;
    l.unlock();
    rendered_ = false;
    MarkerPose p = process(t, cam, obj);
    l.lock();
    if (rendered_) ++stats_.rendered;
    result_ = std::move(p);
    done_ = true;
    cv_.notify_all();
  }
}

void SimCamera::capture(std::uint64_t capture_ns, const WorldPose& camera,
                        const WorldPose& object) {
  std::unique_lock<std::mutex> l(mu_);
  cv_.wait(l, [this] { return done_; });
  job_ns_ = capture_ns;
  job_camera_ = camera;
  job_object_ = object;
  ++job_index_;
  ++stats_.captures;
  pending_ = true;
  done_ = false;
  cv_.notify_all();
}

bool SimCamera::idle() {
  std::lock_guard<std::mutex> l(mu_);
  return done_;
}

bool SimCamera::try_collect(MarkerPose& out) {
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!done_) {
      ++stats_.late;
      return false;
    }
  }
  out = collect();
  return true;
}

MarkerPose SimCamera::collect() {
  std::unique_lock<std::mutex> l(mu_);
  cv_.wait(l, [this] { return done_; });
  switch (result_.status) {
    case DetectStatus::kDetected:
      ++stats_.detected;
      break;
    case DetectStatus::kPoseRejected:
      ++stats_.rejected;
      break;
    case DetectStatus::kOtherIdOnly:
      ++stats_.other_id;
      break;
    default:
      break;
  }
  return result_;
}

}  // namespace harmoni::hal::vision
