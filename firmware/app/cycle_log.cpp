#include "firmware/app/cycle_log.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace harmoni::app {
namespace {

using core::FieldDesc;
using core::FieldType;

// clang-format off
#define HARMONI_JOINT_FIELDS(prefix, unit)                                     \
  {prefix "_0", unit, FieldType::F64}, {prefix "_1", unit, FieldType::F64},    \
  {prefix "_2", unit, FieldType::F64}, {prefix "_3", unit, FieldType::F64},    \
  {prefix "_4", unit, FieldType::F64}, {prefix "_5", unit, FieldType::F64},    \
  {prefix "_6", unit, FieldType::F64}
// clang-format on

constexpr FieldDesc kCycleFields[] = {
    {"t", "s", FieldType::F64},
    {"mode", "", FieldType::U8},
    {"phi", "", FieldType::F64},
    {"base_x", "m", FieldType::F64},
    {"base_y", "m", FieldType::F64},
    {"base_yaw", "rad", FieldType::F64},
    {"ref_x", "m", FieldType::F64},
    {"ref_y", "m", FieldType::F64},
    {"ref_yaw", "rad", FieldType::F64},
    {"ref_valid", "", FieldType::U8},
    {"v_x_cmd", "mps", FieldType::F64},
    {"v_gamma_cmd", "radps", FieldType::F64},
    {"steer_inner_cmd", "rad", FieldType::F64},
    {"x_lra", "m", FieldType::F64},
    {"gamma_lra", "rad", FieldType::F64},
    {"F_fmr_x", "N", FieldType::F64},
    {"M_fmr_z", "Nm", FieldType::F64},
    HARMONI_JOINT_FIELDS("q_lra", "rad"),
    HARMONI_JOINT_FIELDS("q_fra", "rad"),
    HARMONI_JOINT_FIELDS("tau_lra", "Nm"),
    HARMONI_JOINT_FIELDS("tau_fra", "Nm"),
    {"obstacle_near", "", FieldType::U8},
    {"marker_visible", "", FieldType::U8},
    {"gripper_closed", "", FieldType::U8},
    {"fault_flags", "", FieldType::U32},
};
#undef HARMONI_JOINT_FIELDS

constexpr core::LogFormat kCycleFormat{kLogCycle, "cycle", kCycleFields,
                                       sizeof(kCycleFields) / sizeof(kCycleFields[0])};

constexpr FieldDesc kParamChangeFields[] = {
    {"param_id", "", FieldType::U32},
    {"value", "", FieldType::F64},
};
constexpr core::LogFormat kParamChangeFormat{kLogParamChange, "param_change", kParamChangeFields,
                                             2};

constexpr FieldDesc kEventFields[] = {
    {"notification", "", FieldType::U8},
    {"fault_flags", "", FieldType::U32},
};
constexpr core::LogFormat kEventFormat{kLogEvent, "event", kEventFields, 2};

constexpr FieldDesc kModeFields[] = {
    {"from", "", FieldType::U8},
    {"to", "", FieldType::U8},
    {"reason", "", FieldType::U8},
};
constexpr core::LogFormat kModeFormat{kLogMode, "mode_change", kModeFields, 3};

constexpr FieldDesc kMapInfoFields[] = {
    {"width", "cells", FieldType::U32},  {"height", "cells", FieldType::U32},
    {"resolution", "m", FieldType::F64}, {"origin_x", "m", FieldType::F64},
    {"origin_y", "m", FieldType::F64},   {"goal_x", "m", FieldType::F64},
    {"goal_y", "m", FieldType::F64},     {"goal_yaw", "rad", FieldType::F64},
};
constexpr core::LogFormat kMapInfoFormat{kLogMapInfo, "map_info", kMapInfoFields,
                                         sizeof(kMapInfoFields) / sizeof(kMapInfoFields[0])};

constexpr FieldDesc kMapRunFields[] = {
    {"cy", "cell", FieldType::U32},
    {"cx0", "cell", FieldType::U32},
    {"length", "cells", FieldType::U32},
    {"value", "", FieldType::U8},
};
constexpr core::LogFormat kMapRunFormat{kLogMapRun, "map_run", kMapRunFields,
                                        sizeof(kMapRunFields) / sizeof(kMapRunFields[0])};

constexpr FieldDesc kObstacleRunFields[] = {
    {"pass", "", FieldType::U32},
    {"cy", "cell", FieldType::U32},
    {"cx0", "cell", FieldType::U32},
    {"length", "cells", FieldType::U32},
};
constexpr core::LogFormat kObstacleRunFormat{
    kLogObstacleRun, "obstacle_run", kObstacleRunFields,
    sizeof(kObstacleRunFields) / sizeof(kObstacleRunFields[0])};

// A data record's size from its fields, so the record sizes in the header cannot drift.
constexpr std::size_t field_bytes(FieldType t) {
  switch (t) {
    case FieldType::U8:
      return 1;
    case FieldType::U64:
    case FieldType::F64:
      return 8;
    default:
      return 4;
  }
}
template <std::size_t N>
constexpr std::size_t data_record_bytes(const FieldDesc (&fields)[N]) {
  std::size_t n = core::kRecordHeaderSize + 8;  // the frame number
  for (const FieldDesc& f : fields) n += field_bytes(f.type);
  return n;
}
static_assert(data_record_bytes(kMapInfoFields) == kMapInfoRecordBytes, "map_info size drifted");
static_assert(data_record_bytes(kMapRunFields) == kMapRunRecordBytes, "map_run size drifted");
static_assert(data_record_bytes(kObstacleRunFields) == kObstacleRunRecordBytes,
              "obstacle_run size drifted");

}  // namespace

const core::LogFormat& cycle_format() { return kCycleFormat; }
const core::LogFormat& param_change_format() { return kParamChangeFormat; }
const core::LogFormat& event_format() { return kEventFormat; }
const core::LogFormat& mode_format() { return kModeFormat; }
const core::LogFormat& map_info_format() { return kMapInfoFormat; }
const core::LogFormat& map_run_format() { return kMapRunFormat; }
const core::LogFormat& obstacle_run_format() { return kObstacleRunFormat; }

void log_cycle(core::LogRecordWriter& log, std::uint64_t frame, const CycleInput& in,
               const CycleOutput& out) {
  const Telemetry& t = out.telemetry;
  log.begin_data(kCycleFormat, frame);
  log.f64(static_cast<double>(frame) * 0.001);
  log.u8(t.mode);
  log.f64(t.phi);
  log.f64(t.base.x_m);
  log.f64(t.base.y_m);
  log.f64(t.base.yaw_rad);
  log.f64(t.ref.x_m);
  log.f64(t.ref.y_m);
  log.f64(t.ref.yaw_rad);
  log.u8(t.ref_valid ? 1 : 0);
  log.f64(t.v_x_cmd_mps);
  log.f64(t.v_gamma_cmd_radps);
  log.f64(t.steer_inner_cmd_rad);
  log.f64(t.x_lra_m);
  log.f64(t.gamma_lra_rad);
  log.f64(t.F_fmr_x_N);
  log.f64(t.M_fmr_z_Nm);
  for (double v : in.lra.q_rad) log.f64(v);
  for (double v : in.fra.q_rad) log.f64(v);
  for (double v : out.tau_lra_Nm) log.f64(v);
  for (double v : out.tau_fra_Nm) log.f64(v);
  log.u8(t.obstacle_near ? 1 : 0);
  log.u8(t.marker_visible ? 1 : 0);
  log.u8(out.gripper.close ? 1 : 0);
  log.u32(t.fault_flags);
  log.end();
}

void log_param_change(core::LogRecordWriter& log, std::uint64_t frame, std::uint16_t id,
                      double value) {
  log.begin_data(kParamChangeFormat, frame);
  log.u32(id);
  log.f64(value);
  log.end();
}

void log_event(core::LogRecordWriter& log, std::uint64_t frame, Notification n,
               std::uint32_t fault_flags) {
  log.begin_data(kEventFormat, frame);
  log.u8(static_cast<std::uint8_t>(n));
  log.u32(fault_flags);
  log.end();
}

void log_mode_change(core::LogRecordWriter& log, std::uint64_t frame, std::uint8_t from,
                     std::uint8_t to, std::uint8_t reason) {
  log.begin_data(kModeFormat, frame);
  log.u8(from);
  log.u8(to);
  log.u8(reason);
  log.end();
}

void log_map_info(core::LogRecordWriter& log, std::uint64_t frame, const nav::GridGeometry& g,
                  bool has_goal, const nav::Pose2& goal) {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  log.begin_data(kMapInfoFormat, frame);
  log.u32(static_cast<std::uint32_t>(g.width));
  log.u32(static_cast<std::uint32_t>(g.height));
  log.f64(g.resolution_m);
  log.f64(g.origin_x_m);
  log.f64(g.origin_y_m);
  log.f64(has_goal ? goal.x_m : kNone);
  log.f64(has_goal ? goal.y_m : kNone);
  log.f64(has_goal ? goal.yaw_rad : kNone);
  log.end();
}

void log_map_run(core::LogRecordWriter& log, std::uint64_t frame, int cy, int cx0, int length,
                 std::uint8_t value) {
  log.begin_data(kMapRunFormat, frame);
  log.u32(static_cast<std::uint32_t>(cy));
  log.u32(static_cast<std::uint32_t>(cx0));
  log.u32(static_cast<std::uint32_t>(length));
  log.u8(value);
  log.end();
}

void log_obstacle_run(core::LogRecordWriter& log, std::uint64_t frame, std::uint32_t pass, int cy,
                      int cx0, int length) {
  log.begin_data(kObstacleRunFormat, frame);
  log.u32(pass);
  log.u32(static_cast<std::uint32_t>(cy));
  log.u32(static_cast<std::uint32_t>(cx0));
  log.u32(static_cast<std::uint32_t>(length));
  log.end();
}

void ObstacleLog::write(core::LogRecordWriter& log, std::uint64_t frame, std::size_t room_bytes,
                        const nav::Costmap& costmap) {
  if (!costmap.has_map()) return;
  if (!active_) {
    if (frame < next_pass_frame_) return;
    active_ = true;
    ++pass_;
    scan_.restart();
    next_pass_frame_ = frame + kObstaclePassFrames;
  }
  const nav::GridGeometry& g = costmap.geometry();
  scan_.step(
      g.width, g.height, 0, kObstacleRunRecordBytes, room_bytes,
      [&](int cx, int cy) { return static_cast<std::uint8_t>(costmap.obstacle_marked(cx, cy)); },
      [&](int cy, int cx0, int length, std::uint8_t) {
        log_obstacle_run(log, frame, pass_, cy, cx0, length);
      });
  if (scan_.done(g.height)) active_ = false;
}

void MapLog::set_map(const nav::OccupancyGrid& map) {
  map_ = map;
  has_map_ = map.geometry.width > 0 && map.geometry.height > 0;
  restart();
}

void MapLog::set_goal(const nav::Pose2& goal) {
  goal_ = goal;
  has_goal_ = true;
  restart();
}

void MapLog::restart() {
  pending_ = has_map_;
  info_written_ = false;
  scan_.restart();
}

void MapLog::write(core::LogRecordWriter& log, std::uint64_t frame, std::size_t room_bytes) {
  if (!pending_) return;
  const nav::GridGeometry& g = map_.geometry;
  if (!info_written_) {
    if (room_bytes < kMapInfoRecordBytes) return;
    log_map_info(log, frame, g, has_goal_, goal_);
    room_bytes -= kMapInfoRecordBytes;
    info_written_ = true;
  }
  scan_.step(
      g.width, g.height, nav::kOccFree, kMapRunRecordBytes, room_bytes,
      [&](int cx, int cy) { return map_.at(cx, cy); },
      [&](int cy, int cx0, int length, std::uint8_t v) {
        log_map_run(log, frame, cy, cx0, length, v);
      });
  if (scan_.done(g.height)) pending_ = false;
}

const char* notification_name(Notification n) {
  switch (n) {
    case Notification::kNone:
      return "none";
    case Notification::kArmStateLost:
      return "arm state lost";
    case Notification::kArmStateRestored:
      return "arm state restored";
    case Notification::kTorqueFault:
      return "torque fault";
    case Notification::kParamsApplied:
      return "parameters applied";
    case Notification::kParamsRejected:
      return "parameters rejected";
    case Notification::kModeAlign:
      return "object graspable: aligning the leader";
    case Notification::kModeManip:
      return "aligned: manipulation";
    case Notification::kModeDrop:
      return "dropping the object into the bin";
    case Notification::kModeReturn:
      return "returning the leader home";
    case Notification::kModeNav:
      return "navigation";
    case Notification::kModeForced:
      return "maintenance mode switch";
    case Notification::kGripperClose:
      return "gripper close";
    case Notification::kGripperOpen:
      return "gripper open";
    case Notification::kBaseStopped:
      return "base stopped (haptic stop cue)";
    case Notification::kBaseRunning:
      return "base running again";
    case Notification::kLocLost:
      return "localisation lost: base stopped";
    case Notification::kLocRecovered:
      return "localisation recovered";
  }
  return nullptr;
}

const char* fault_flag_name(std::uint32_t bit) {
  switch (bit) {
    case kFaultLraStateLost:
      return "LRA state lost";
    case kFaultFraStateLost:
      return "FRA state lost";
    case kFaultLraTorqueNonFinite:
      return "LRA torque not finite";
    case kFaultFraTorqueNonFinite:
      return "FRA torque not finite";
    case kFaultBaseStopped:
      return "base stopped";
    case kFaultScanStale:
      return "lidar scan stale";
    case kFaultLocLost:
      return "localisation lost";
    default:
      return nullptr;
  }
}

const char* format_fault_flags(std::uint32_t flags, char* buf, std::size_t cap) {
  if (cap == 0) return buf;
  buf[0] = '\0';
  if (flags == 0) {
    std::snprintf(buf, cap, "none");
    return buf;
  }
  std::size_t len = 0;
  for (std::uint32_t b = 0; b < 32 && len + 1 < cap; ++b) {
    const std::uint32_t bit = 1u << b;
    if ((flags & bit) == 0) continue;
    const char* name = fault_flag_name(bit);
    const char* sep = len == 0 ? "" : ", ";
    const int n = name != nullptr ? std::snprintf(buf + len, cap - len, "%s%s", sep, name)
                                  : std::snprintf(buf + len, cap - len, "%sbit %u", sep,
                                                  static_cast<unsigned>(b));
    if (n < 0) break;
    len = std::min(cap - 1, len + static_cast<std::size_t>(n));
  }
  return buf;
}

}  // namespace harmoni::app
