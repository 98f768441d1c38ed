#pragma once
// What crosses into and out of the core once per frame (DESIGN §3). Plain data, fixed size:
// the HAL fills a CycleInput, Controller::step fills a CycleOutput, the replay backend records
// both. Nothing else reaches the core.
#include <array>
#include <cstdint>

#include "firmware/core/can_frame.hpp"
#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/params.hpp"
#include "firmware/nav/nav_types.hpp"

namespace harmoni::app {

inline constexpr int kArmDof = 7;
using Joints = std::array<double, kArmDof>;

struct ArmState {
  Joints q_rad{};
  Joints dq_radps{};
  Joints tau_measured_Nm{};
  bool fresh = false;  // a new sample arrived this frame
};

struct GripperState {
  double width_m = 0.0;
  bool grasped = false;
  bool fresh = false;
};

inline constexpr std::size_t kLidarBeams = 360;
struct LidarScan {
  std::array<float, kLidarBeams> range_m{};  // beam i at angle i degrees, 0 = no return
};

struct MarkerDetection {
  std::uint32_t marker_id = 0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  // marker position in the FRA camera frame
  // RMS reprojection error of the detection's four corners (px); 0 from the geometric model.
  double reproj_err_px = 0.0;
  // Frames between the image's capture and the frame the core receives the detection: the HAL
  // computes it from the capture time against its own frame clock (the core stays clock-free).
  std::uint32_t age_frames = 0;
};

// Base pose in the map frame (rear-axle midpoint; x forward at yaw 0, yaw counter-clockwise).
using BasePose = nav::Pose2;

// Operator keys pressed since the last frame.
enum OperatorKey : std::uint8_t { kKeyGrasp = 0x1, kKeyDrop = 0x2 };

struct ParamCommit {
  std::uint32_t commit_id = 0;  // 0 = no commit this frame
  core::FixedVector<core::ParamAssignment, core::kMaxParamBatch> items;
};

inline constexpr std::size_t kMaxCanRx = 32;
inline constexpr std::size_t kMaxCanTx = 8;

struct CycleInput {
  ArmState lra;
  ArmState fra;
  GripperState gripper;
  core::FixedVector<core::CanFrame, kMaxCanRx> can_rx;
  bool has_scan = false;
  LidarScan scan;
  bool has_marker = false;
  MarkerDetection marker;
  // A pose fix. With loc.enabled and a map: the initial pose (the particle filter restarts
  // around it, as amcl's /initialpose); otherwise the pose itself, dead-reckoned until the next.
  bool has_base_pose = false;
  BasePose base_pose;
  std::uint8_t keys = 0;
  std::uint8_t force_mode = 0;  // maintenance switch from the host link: 0 none, 1 nav, 2 manip
  ParamCommit params;
};

struct GripperCommand {
  bool close = false;
  double width_m = 0.08;
};

enum class Notification : std::uint8_t {
  kNone = 0,
  kArmStateLost,
  kArmStateRestored,
  kTorqueFault,
  kParamsApplied,
  kParamsRejected,
  kModeAlign,   // "object graspable: aligning the leader, hold still"
  kModeManip,   // "aligned: manipulation"
  kModeDrop,    // "dropping the object into the bin"
  kModeReturn,  // "returning the leader home"
  kModeNav,     // "navigation"
  kModeForced,  // a maintenance switch started: sent with kModeAlign or kModeReturn
  kGripperClose,
  kGripperOpen,
  kBaseStopped,  // the haptic stop cue: the base supervisor stopped the base
  kBaseRunning,
  kLocLost,       // the particle filter no longer explains the scans: the base is stopped
  kLocRecovered,  // it explains them again
};

// A short text for a notification ("arm state lost"); nullptr for a value outside the enum.
const char* notification_name(Notification n);

struct ParamAck {
  std::uint32_t commit_id = 0;  // echoes the commit this frame answered, 0 if none
  core::ParamResult result;
};

inline constexpr std::size_t kMaxLogBytes = 1024;
inline constexpr std::size_t kMaxNotifications = 4;

// Deterministic telemetry: derived from inputs only (timing lives in the executive's stats).
struct Telemetry {
  std::uint8_t mode = 0;  // modes::Mode
  double phi = 0.0;
  BasePose base;  // the core's estimate
  BasePose ref;   // the trajectory pose the haptic cue pulls towards
  bool ref_valid = false;
  double v_x_cmd_mps = 0.0;
  double v_gamma_cmd_radps = 0.0;
  double steer_inner_cmd_rad = 0.0;
  double x_lra_m = 0.0;        // leader displacement from home along x (eq. 7)
  double gamma_lra_rad = 0.0;  // leader rotation from home about z (eq. 8)
  double F_fmr_x_N = 0.0;      // eq. 9
  double M_fmr_z_Nm = 0.0;
  bool obstacle_near = false;
  bool marker_visible = false;  // an accepted detection arrived this frame
  // Detections refused so far for modes.marker_max_reproj_px or modes.marker_max_age_frames.
  std::uint32_t markers_rejected = 0;
  std::uint32_t fault_flags = 0;
  std::uint32_t log_records_dropped = 0;
  std::uint32_t param_changes = 0;
};

enum FaultFlag : std::uint32_t {
  kFaultLraStateLost = 1u << 0,
  kFaultFraStateLost = 1u << 1,
  kFaultLraTorqueNonFinite = 1u << 2,
  kFaultFraTorqueNonFinite = 1u << 3,
  kFaultBaseStopped = 1u << 4,  // the base supervisor latched a stop (see its stop reasons)
  kFaultScanStale = 1u << 5,    // no scan for nav.scan_stale_frames: slow, then stop
  kFaultLocLost = 1u << 6,      // localisation lost (loc.lost_updates bad updates): base stopped
};

// The name of one fault bit ("LRA state lost"); nullptr for a bit no FaultFlag defines.
const char* fault_flag_name(std::uint32_t bit);
// Every set bit by name, comma-separated ("bit N" for unnamed ones), "none" for 0. Truncates to
// fit; returns buf.
const char* format_fault_flags(std::uint32_t flags, char* buf, std::size_t cap);

struct CycleOutput {
  std::uint64_t frame = 0;
  Joints tau_lra_Nm{};
  Joints tau_fra_Nm{};
  GripperCommand gripper;
  core::FixedVector<core::CanFrame, kMaxCanTx> can_tx;
  core::FixedVector<Notification, kMaxNotifications> notifications;
  ParamAck param_ack;
  core::FixedVector<std::uint8_t, kMaxLogBytes> log;  // whole log records, see log_format.hpp
  Telemetry telemetry;
};

}  // namespace harmoni::app
