#pragma once
// The φ state machine (DESIGN §1, issue 4):
//
//   NAV --marker id seen N times, object 0.20-0.45 m ahead--> ALIGN
//   ALIGN (LRA stiff, driven to q_fra) --|q_lra - q_fra| < tol and LRA still--> MANIP (φ = 1)
//   MANIP --key o--> DROP (LRA locked, FRA to the bin, open, to carry pose) --done--> RETURN
//   RETURN (LRA driven home) --home and still--> NAV (φ = 0)
//
// plus a maintenance force-switch from the host link, which takes the same way as the automatic
// one: "manip" from NAV, DROP or RETURN goes to ALIGN (then MANIP once aligned), "nav" from
// ALIGN, MANIP or DROP goes to RETURN (then NAV once the leader is home), so a forced switch
// never makes the follower jump to the leader nor starts the base. Every transition carries its
// reason; a marker with another id never counts.
#include <array>
#include <cstdint>

#include "firmware/core/params.hpp"

namespace harmoni::modes {

enum class Mode : std::uint8_t { Nav = 0, Align = 1, Manip = 2, Drop = 3, Return = 4 };

enum class TransitionReason : std::uint8_t {
  kNone = 0,
  kObjectGraspable,  // NAV -> ALIGN
  kAligned,          // ALIGN -> MANIP
  kDropKey,          // MANIP -> DROP
  kDropDone,         // DROP -> RETURN
  kLeaderHome,       // RETURN -> NAV
  kForcedNav,        // maintenance switch: ALIGN, MANIP or DROP -> RETURN
  kForcedManip,      // maintenance switch: NAV, DROP or RETURN -> ALIGN
};

const char* mode_name(Mode m);
const char* reason_name(TransitionReason r);

enum class ForceRequest : std::uint8_t { kNone = 0, kNav = 1, kManip = 2 };

// The modes.* parameters, defaults from the table; mode_config_from_params (in
// modes_config.cpp) fills it from the store.
struct ModeConfig {
  std::uint32_t expected_marker_id =
      static_cast<std::uint32_t>(core::kParamDefault<core::ParamId::kModesMarkerId>);
  std::uint32_t detections_needed =  // N consecutive detections
      static_cast<std::uint32_t>(core::kParamDefault<core::ParamId::kModesDetections>);
  std::uint32_t detection_gap_frames =  // a longer gap restarts the count
      static_cast<std::uint32_t>(core::kParamDefault<core::ParamId::kModesDetectionGap>);
  double grasp_min_m = core::kParamDefault<core::ParamId::kModesGraspMin>;
  double grasp_max_m = core::kParamDefault<core::ParamId::kModesGraspMax>;
  double grasp_lateral_max_m = core::kParamDefault<core::ParamId::kModesGraspLateralMax>;
  // max |q_lra - q_fra| to enter MANIP
  double align_tol_rad = core::kParamDefault<core::ParamId::kModesAlignTol>;
  double still_radps = core::kParamDefault<core::ParamId::kModesStill>;  // max |dq_lra|, still
  // RETURN is done within this of home (the same tolerance as ALIGN)
  double home_tol_rad = core::kParamDefault<core::ParamId::kModesAlignTol>;
};

ModeConfig mode_config_from_params(const core::ParamStore& p);

struct ModeInputs {
  bool marker_fresh = false;  // a detection arrived this frame
  std::uint32_t marker_id = 0;
  double object_ahead_m = 0.0;    // object distance in front of the FRA
  double object_lateral_m = 0.0;  // and to its side
  std::array<double, 7> q_lra{};
  std::array<double, 7> dq_lra{};
  std::array<double, 7> q_fra{};
  std::array<double, 7> q_lra_home{};
  bool key_drop = false;
  bool drop_done = false;
  ForceRequest force = ForceRequest::kNone;
};

struct Transition {
  Mode from = Mode::Nav;
  Mode to = Mode::Nav;
  TransitionReason reason = TransitionReason::kNone;
  bool happened() const { return reason != TransitionReason::kNone; }
};

class ModeMachine {
 public:
  // One frame; returns the transition taken (at most one per frame).
  Transition step(const ModeInputs& in, const ModeConfig& cfg);
  Mode mode() const { return mode_; }
  double phi() const { return (mode_ == Mode::Manip || mode_ == Mode::Drop) ? 1.0 : 0.0; }
  std::uint32_t detections() const { return detections_; }
  std::uint32_t frames_in_mode() const { return frames_in_mode_; }

 private:
  Transition go(Mode to, TransitionReason why);
  bool graspable(const ModeInputs& in, const ModeConfig& cfg) const;

  Mode mode_ = Mode::Nav;
  std::uint32_t detections_ = 0;
  std::uint32_t frames_since_detection_ = 0;
  std::uint32_t frames_in_mode_ = 0;
};

}  // namespace harmoni::modes
