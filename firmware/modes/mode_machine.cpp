#include "firmware/modes/mode_machine.hpp"

#include <cmath>

namespace harmoni::modes {
namespace {

double max_abs_diff(const std::array<double, 7>& a, const std::array<double, 7>& b) {
  double m = 0.0;
  for (int i = 0; i < 7; ++i) {
    const double d = std::fabs(a[i] - b[i]);
    if (!(d <= m)) m = d;  // NaN propagates as "far"
  }
  return m;
}

double max_abs(const std::array<double, 7>& a) {
  double m = 0.0;
  for (double v : a) {
    if (!(std::fabs(v) <= m)) m = std::fabs(v);
  }
  return m;
}

}  // namespace

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Nav:
      return "NAV";
    case Mode::Align:
      return "ALIGN";
    case Mode::Manip:
      return "MANIP";
    case Mode::Drop:
      return "DROP";
    case Mode::Return:
      return "RETURN";
  }
  return "?";
}

const char* reason_name(TransitionReason r) {
  switch (r) {
    case TransitionReason::kNone:
      return "none";
    case TransitionReason::kObjectGraspable:
      return "object graspable (expected marker seen, object in reach)";
    case TransitionReason::kAligned:
      return "leader aligned with follower and still";
    case TransitionReason::kDropKey:
      return "operator pressed o";
    case TransitionReason::kDropDone:
      return "drop sequence finished";
    case TransitionReason::kLeaderHome:
      return "leader back at home pose";
    case TransitionReason::kForcedNav:
      return "maintenance switch to navigation";
    case TransitionReason::kForcedManip:
      return "maintenance switch to manipulation";
  }
  return "?";
}

Transition ModeMachine::go(Mode to, TransitionReason why) {
  Transition t{mode_, to, why};
  mode_ = to;
  frames_in_mode_ = 0;
  detections_ = 0;
  return t;
}

bool ModeMachine::graspable(const ModeInputs& in, const ModeConfig& cfg) const {
  return in.marker_id == cfg.expected_marker_id && in.object_ahead_m >= cfg.grasp_min_m &&
         in.object_ahead_m <= cfg.grasp_max_m &&
         std::fabs(in.object_lateral_m) <= cfg.grasp_lateral_max_m;
}

Transition ModeMachine::step(const ModeInputs& in, const ModeConfig& cfg) {
  ++frames_in_mode_;
  // A forced switch takes the same way as the automatic one (DESIGN §1): into manipulation
  // through ALIGN, into navigation through RETURN; a request already on its way (or there) is
  // ignored, so a request held for several frames starts one switch.
  if (in.force == ForceRequest::kNav && mode_ != Mode::Nav && mode_ != Mode::Return) {
    return go(Mode::Return, TransitionReason::kForcedNav);
  }
  if (in.force == ForceRequest::kManip && mode_ != Mode::Manip && mode_ != Mode::Align) {
    return go(Mode::Align, TransitionReason::kForcedManip);
  }
  switch (mode_) {
    case Mode::Nav:
      if (in.marker_fresh) {
        // Only the expected marker, in reach, counts; anything else restarts the count.
        detections_ = graspable(in, cfg) ? detections_ + 1 : 0;
        frames_since_detection_ = 0;
        if (detections_ >= cfg.detections_needed) {
          return go(Mode::Align, TransitionReason::kObjectGraspable);
        }
      } else if (++frames_since_detection_ > cfg.detection_gap_frames) {
        detections_ = 0;
      }
      break;
    case Mode::Align:
      if (max_abs_diff(in.q_lra, in.q_fra) < cfg.align_tol_rad &&
          max_abs(in.dq_lra) < cfg.still_radps) {
        return go(Mode::Manip, TransitionReason::kAligned);
      }
      break;
    case Mode::Manip:
      if (in.key_drop) return go(Mode::Drop, TransitionReason::kDropKey);
      break;
    case Mode::Drop:
      if (in.drop_done) return go(Mode::Return, TransitionReason::kDropDone);
      break;
    case Mode::Return:
      if (max_abs_diff(in.q_lra, in.q_lra_home) < cfg.home_tol_rad &&
          max_abs(in.dq_lra) < cfg.still_radps) {
        return go(Mode::Nav, TransitionReason::kLeaderHome);
      }
      break;
  }
  return Transition{mode_, mode_, TransitionReason::kNone};
}

}  // namespace harmoni::modes
