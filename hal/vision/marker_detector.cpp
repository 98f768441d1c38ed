#include "hal/vision/marker_detector.hpp"

#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace harmoni::hal::vision {

struct MarkerDetector::Impl {
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  cv::Ptr<cv::aruco::DetectorParameters> params;
  cv::Mat K, dist;
};

const char* detect_status_name(DetectStatus s) {
  switch (s) {
    case DetectStatus::kDetected:
      return "detected";
    case DetectStatus::kNoMarker:
      return "no marker";
    case DetectStatus::kOtherIdOnly:
      return "other id only";
    case DetectStatus::kPoseRejected:
      return "pose rejected";
    case DetectStatus::kBadImage:
      return "bad image";
  }
  return "?";
}

MarkerDetector::MarkerDetector(const Intrinsics& cam, const MarkerSpec& marker,
                               const DetectorLimits& lim)
    : cam_(cam), marker_(marker), lim_(lim), impl_(std::make_unique<Impl>()) {
  impl_->dictionary = cv::aruco::getPredefinedDictionary(marker.dictionary);
  impl_->params = cv::aruco::DetectorParameters::create();
  // Sub-pixel corners for pose work (the 4.6 default is none).
  impl_->params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  impl_->params->cornerRefinementWinSize = 2;
  // Fewer threshold windows than the default sweep (3, 13, 23): the detection time budget.
  impl_->params->adaptiveThreshWinSizeMin = 5;
  impl_->params->adaptiveThreshWinSizeMax = 25;
  impl_->params->adaptiveThreshWinSizeStep = 10;
  impl_->K = (cv::Mat_<double>(3, 3) << cam.fx_px, 0, cam.cx_px, 0, cam.fy_px, cam.cy_px, 0, 0, 1);
  impl_->dist = cv::Mat(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) impl_->dist.at<double>(0, i) = cam.distortion[i];
}

MarkerDetector::~MarkerDetector() = default;

namespace {

MarkerPose fail(DetectStatus s, std::string why, std::uint64_t t, int seen = 0) {
  MarkerPose p;
  p.status = s;
  p.why = std::move(why);
  p.capture_ns = t;
  p.ids_seen = seen;
  return p;
}

}  // namespace

MarkerPose MarkerDetector::detect(const ImageView& im, std::uint64_t capture_ns) const {
  // OpenCV reports trouble by exception; a frame must never take the caller down.
  try {
    return detect_checked(im, capture_ns);
  } catch (const cv::Exception& e) {
    return fail(DetectStatus::kBadImage, "OpenCV could not process the frame: " + e.msg,
                capture_ns);
  }
}

MarkerPose MarkerDetector::detect_checked(const ImageView& im, std::uint64_t capture_ns) const {
  const int channels = im.format == PixelFormat::kBgr8 ? 3 : 1;
  if (im.data == nullptr || im.width_px <= 0 || im.height_px <= 0) {
    return fail(DetectStatus::kBadImage, "the frame has no pixels", capture_ns);
  }
  if (im.width_px != cam_.width_px || im.height_px != cam_.height_px) {
    return fail(DetectStatus::kBadImage,
                "the frame is " + std::to_string(im.width_px) + "x" + std::to_string(im.height_px) +
                    " but the calibration is for " + std::to_string(cam_.width_px) + "x" +
                    std::to_string(cam_.height_px),
                capture_ns);
  }
  const std::size_t need = static_cast<std::size_t>(im.width_px) *
                           static_cast<std::size_t>(im.height_px) *
                           static_cast<std::size_t>(channels);
  if (im.bytes < need) {
    return fail(DetectStatus::kBadImage,
                "truncated frame: " + std::to_string(im.bytes) + " bytes, a " +
                    std::to_string(im.width_px) + "x" + std::to_string(im.height_px) +
                    (channels == 3 ? " BGR" : " grey") + " frame needs " + std::to_string(need),
                capture_ns);
  }
  // A view, no copy (OpenCV does not write through it: detectMarkers takes an InputArray).
  const cv::Mat raw(im.height_px, im.width_px, channels == 3 ? CV_8UC3 : CV_8UC1,
                    const_cast<std::uint8_t*>(im.data));
  cv::Mat grey;
  if (channels == 3) {
    cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = raw;
  }
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, impl_->dictionary, corners, ids, impl_->params);
  const int seen = static_cast<int>(ids.size());
  if (ids.empty()) return fail(DetectStatus::kNoMarker, "no marker in the image", capture_ns);
  int k = -1;
  int hits = 0;
  for (int i = 0; i < seen; ++i) {
    if (ids[static_cast<std::size_t>(i)] == marker_.id) {
      if (k < 0) k = i;
      ++hits;
    }
  }
  if (k < 0) {
    return fail(
        DetectStatus::kOtherIdOnly,
        std::to_string(seen) + " marker(s) seen, none with id " + std::to_string(marker_.id),
        capture_ns, seen);
  }
  if (hits > 1) {
    // One marker on the object: two copies of its id mean one of them is not it.
    return fail(DetectStatus::kPoseRejected,
                "id " + std::to_string(marker_.id) + " seen " + std::to_string(hits) +
                    " times; cannot tell which is the object's",
                capture_ns, seen);
  }
  const std::vector<cv::Point2f>& c = corners[static_cast<std::size_t>(k)];
  double side = 0;
  for (int i = 0; i < 4; ++i) {
    side += cv::norm(c[static_cast<std::size_t>(i)] - c[static_cast<std::size_t>((i + 1) % 4)]);
  }
  side /= 4;
  // The marker's corners in its own frame (centre origin, z out of the face), as OpenCV orders
  // them: top-left, top-right, bottom-right, bottom-left.
  const float h = static_cast<float>(marker_.size_m / 2);
  const std::vector<cv::Point3f> obj = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  cv::Vec3d rvec, tvec;
  if (!cv::solvePnP(obj, c, impl_->K, impl_->dist, rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE)) {
    return fail(DetectStatus::kPoseRejected, "no pose fits the marker's corners", capture_ns, seen);
  }
  std::vector<cv::Point2f> back;
  cv::projectPoints(obj, rvec, tvec, impl_->K, impl_->dist, back);
  double ss = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f d = back[static_cast<std::size_t>(i)] - c[static_cast<std::size_t>(i)];
    ss += d.x * d.x + d.y * d.y;
  }
  MarkerPose p;
  p.capture_ns = capture_ns;
  p.ids_seen = seen;
  p.reprojection_px = std::sqrt(ss / 4);
  p.side_px = side;
  p.id = marker_.id;
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  for (int i = 0; i < 9; ++i) p.R[i] = R.val[i];
  for (int i = 0; i < 3; ++i) p.t_m[i] = tvec[i];
  if (!std::isfinite(p.reprojection_px) || p.reprojection_px > lim_.max_reprojection_px) {
    p.status = DetectStatus::kPoseRejected;
    p.why = "reprojection error " + std::to_string(p.reprojection_px) + " px exceeds " +
            std::to_string(lim_.max_reprojection_px) + " px";
  } else if (side < lim_.min_side_px) {
    p.status = DetectStatus::kPoseRejected;
    p.why = "the marker is " + std::to_string(side) + " px across, below " +
            std::to_string(lim_.min_side_px) + " px";
  } else if (!(p.t_m[2] > 0) || !std::isfinite(p.t_m[0] + p.t_m[1] + p.t_m[2])) {
    p.status = DetectStatus::kPoseRejected;
    p.why = "the pose puts the marker behind the camera";
  } else {
    p.status = DetectStatus::kDetected;
  }
  return p;
}

}  // namespace harmoni::hal::vision
