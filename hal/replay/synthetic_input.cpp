#include "hal/replay/synthetic_input.hpp"

#include <cmath>
#include <limits>

namespace harmoni::hal {

std::uint64_t SyntheticInput::rand_u64() {
  // splitmix64
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double SyntheticInput::rand_unit() {
  return static_cast<double>(rand_u64() >> 11) * (1.0 / 9007199254740992.0);
}

void SyntheticInput::next(app::CycleInput& in) {
  in = app::CycleInput{};
  const double t = static_cast<double>(frame_) * 0.001;
  for (int i = 0; i < app::kArmDof; ++i) {
    const double w = 0.5 + 0.17 * i;
    const double a = 0.3 / (1.0 + i);
    in.lra.q_rad[i] = a * std::sin(w * t);
    in.lra.dq_radps[i] = a * w * std::cos(w * t) + 0.002 * (rand_unit() - 0.5);
    in.fra.q_rad[i] = 0.9 * in.lra.q_rad[i];
    in.fra.dq_radps[i] = 0.9 * in.lra.dq_radps[i] + 0.002 * (rand_unit() - 0.5);
  }
  // Arm samples go missing now and then; one long gap exceeds the state timeout.
  const std::uint64_t f = frame_ % 5000;
  in.lra.fresh = !(f >= 3000 && f < 3030) && rand_unit() > 0.01;
  in.fra.fresh = rand_unit() > 0.01;
  // A burst of NaN velocities on the follower, as a broken sensor would give.
  if (frame_ == 4200) in.fra.dq_radps[3] = std::numeric_limits<double>::quiet_NaN();
  in.gripper.width_m = 0.08;
  in.gripper.fresh = true;
  if (frame_ % 143 == 0) {
    in.has_scan = true;
    for (std::size_t b = 0; b < app::kLidarBeams; ++b) {
      in.scan.range_m[b] = static_cast<float>(2.0 + std::sin(0.1 * static_cast<double>(b) + t));
    }
  }
  // Localisation at 10 Hz while the base creeps forward; marker detections at 30 Hz, mostly of
  // a wrong id; now and then a key press.
  if (frame_ % 100 == 0) {
    in.has_base_pose = true;
    in.base_pose = {1.0 + 0.1 * t, 2.5, 0.01 * std::sin(t)};
  }
  if (frame_ % 33 == 0) {
    in.has_marker = true;
    in.marker.marker_id = (frame_ / 33) % 5 == 0 ? 7u : 3u;
    in.marker.x_m = 0.02 * (rand_unit() - 0.5);
    in.marker.y_m = 0.02 * (rand_unit() - 0.5);
    in.marker.z_m = 0.4 + 0.1 * rand_unit();
    // Now and then a poor fit or an old image, which the core rejects.
    in.marker.reproj_err_px = (frame_ / 33) % 7 == 0 ? 3.0 : 0.4;
    in.marker.age_frames = (frame_ / 33) % 11 == 0 ? 250u : 3u;
  }
  if (frame_ % 1700 == 850) in.keys = app::kKeyGrasp;
  if (frame_ % 2900 == 1450) in.keys = app::kKeyDrop;
  // Parameter commits: a valid one, one out of range, one non-live while moving.
  if (param_commits_ && frame_ % 1000 == 500) {
    in.params.commit_id = ++commit_id_;
    core::ParamAssignment a;
    const int kind = static_cast<int>((frame_ / 1000) % 3);
    if (kind == 0) {
      a.id = static_cast<std::uint16_t>(core::ParamId::kArmFraKdWrist);
      a.value = {core::ParamType::Float, 1.0 + 2.0 * rand_unit()};
    } else if (kind == 1) {
      a.id = static_cast<std::uint16_t>(core::ParamId::kArmFraKdShoulder);
      a.value = {core::ParamType::Float, 999.0};
    } else {
      a.id = static_cast<std::uint16_t>(core::ParamId::kLogCycleDivider);
      a.value = {core::ParamType::Int, 5.0};
    }
    in.params.items.push_back(a);
  }
  ++frame_;
}

}  // namespace harmoni::hal
