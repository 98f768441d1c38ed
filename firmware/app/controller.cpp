#include "firmware/app/controller.hpp"

#include <cmath>

#include "firmware/app/cycle_log.hpp"
#include "firmware/arm/damped_pinv.hpp"
#include "firmware/loc/loc_config.hpp"
#include "firmware/modes/poses.hpp"
#include "generated/panda_kinematics.hpp"

namespace harmoni::app {
namespace {

using core::ParamId;
using modes::Mode;

// The static task table (DESIGN §3): name, divider, offset, budget.
constexpr core::TaskSpec kTasks[] = {
    {"control", 1, 0, 300},
    {"base", 1, 0, 50},       // the supervisor counts its timeouts in frames; 0x111 every 20th
    {"loc", 1, 0, 150},       // the particle filter, one fixed-work slice per frame
    {"nav_plan", 1, 0, 100},  // costmap, Dijkstra and DWA in fixed-work slices
    {"nav_cue", 10, 3, 50},   // eq. 9 at 100 Hz
    {"log", 1, 0, 50},
};
static_assert(sizeof(kTasks) / sizeof(kTasks[0]) == 6, "task table and Task enum disagree");

bool any_faster_than(const Joints& dq, double threshold) {
  for (double v : dq) {
    if (!(std::fabs(v) <= threshold)) return true;  // NaN counts as moving
  }
  return false;
}

arm::Pose to_pose(const gen::panda::Pose& p) {
  arm::Pose out;
  out.p_m = p.p;
  out.R = p.R;
  return out;
}

}  // namespace

Controller::Controller() {
  // The table is a compile-time constant; a bad table is a programming error.
  if (!exec_.init(kTasks, kTaskCount)) core::panic(exec_.error());
  gen::panda::Pose home;
  gen::panda::Jacobian J;
  gen::panda::pose_jacobian_flange(arm::to_vec7(modes::kLraHome_rad), home, J);
  lra_home_ = to_pose(home);
}

const char* Controller::set_map(const nav::OccupancyGrid& map) {
  const char* err = planner_.configure(nav::nav_config_from_params(params_));
  if (err != nullptr) return err;
  nav_config_changes_ = params_.change_count();
  err = loc_.configure(loc::loc_config_from_params(params_));
  if (err != nullptr) return err;
  err = planner_.set_map(map);
  if (err == nullptr) err = loc_.set_map(map);  // the likelihood field, computed once here
  if (err == nullptr) map_log_.set_map(map);
  return err;
}

void Controller::set_goal(const nav::Pose2& pregrasp_base_pose) {
  planner_.set_goal(pregrasp_base_pose);
  map_log_.set_goal(pregrasp_base_pose);
}

bool Controller::describe_log(core::LogRecordWriter& w) const {
  if (!(w.write_format(cycle_format()) && w.write_format(param_change_format()) &&
        w.write_format(event_format()) && w.write_format(mode_format()) &&
        w.write_format(map_info_format()) && w.write_format(map_run_format()) &&
        w.write_format(obstacle_run_format()))) {
    return false;
  }
  // The snapshot in records of kSnapshotParamsPerRecord parameters: each fits a block.
  for (std::size_t i = 0; i < core::kParamCount; i += kSnapshotParamsPerRecord) {
    if (!w.write_param_snapshot(params_, i, kSnapshotParamsPerRecord)) return false;
  }
  return true;
}

bool Controller::moving(const CycleInput& in) const {
  const double thr = params_.get(ParamId::kArmMovingThreshold);
  return any_faster_than(in.lra.dq_radps, thr) || any_faster_than(in.fra.dq_radps, thr) ||
         nav_cmd_.v_x_mps != 0.0 || base_.status().measured.v_x_mps != 0.0;
}

void Controller::notify(CycleOutput& out, Notification n) {
  // Notifications are few per frame by construction; a full list drops the newest.
  (void)out.notifications.try_push_back(n);
}

void Controller::step(const CycleInput& in, CycleOutput& out) {
  out.frame = exec_.frame();
  out.can_tx.clear();
  out.notifications.clear();
  out.param_ack = ParamAck{};
  out.log.clear();
  core::LogRecordWriter log(out.log.data(), kMaxLogBytes);

  // Parameter changes land at the frame boundary, before any task reads them.
  apply_params(in, out, log);
  if (config_changes_ != params_.change_count()) refresh_configs();
  track_arm_freshness(in, out);
  // The scan's age: a lidar that stalls or goes away makes navigation slow, then stop
  // (update_navigation); the fault bit says so in telemetry and `harmoni ctl status`.
  if (in.has_scan) {
    scan_age_frames_ = 0;
  } else if (scan_age_frames_ < scan_lost_frames_ + 1) {
    ++scan_age_frames_;
  }
  fault_flags_ = scan_age_frames_ > scan_stale_frames_ ? (fault_flags_ | kFaultScanStale)
                                                       : (fault_flags_ & ~kFaultScanStale);
  if (in.has_base_pose) {
    pose_ = in.base_pose;
    // With the filter on, a fix is the initial pose (the lab's, or a re-localisation).
    if (params_.get_bool(ParamId::kLocEnabled) && loc_.has_map()) loc_.set_initial_pose(pose_);
  }

  exec_.run_frame([&](std::size_t task) {
    switch (task) {
      case kTaskControl:
        run_control(in, out, log);
        break;
      case kTaskBase:
        run_base(in, out);
        break;
      case kTaskLoc:
        run_loc(in, out);
        break;
      case kTaskNavPlan:
        run_nav_plan(in);
        break;
      case kTaskNavCue:
        run_nav_cue(out);
        break;
      case kTaskLog:
        run_log(in, out, log);
        break;
      default:
        break;
    }
  });

  log_dropped_ += log.dropped();
  out.log.set_size(log.size());
  fill_telemetry(out);
}

void Controller::fill_telemetry(CycleOutput& out) const {
  Telemetry& t = out.telemetry;
  t.mode = static_cast<std::uint8_t>(modes_.mode());
  t.phi = modes_.phi();
  t.base = pose_;
  t.steer_inner_cmd_rad = base_.status().command.steer_inner_rad;
  t.ref = ref_;
  t.ref_valid = ref_valid_;
  t.v_x_cmd_mps = nav_cmd_.v_x_mps;
  t.v_gamma_cmd_radps = nav_cmd_.v_gamma_radps;
  t.x_lra_m = x_lra_m_;
  t.gamma_lra_rad = gamma_lra_rad_;
  t.F_fmr_x_N = cue_.F_x_N;
  t.M_fmr_z_Nm = cue_.M_z_Nm;
  t.obstacle_near = obstacle_near_;
  t.marker_visible = marker_visible_;
  t.markers_rejected = markers_rejected_;
  t.fault_flags = fault_flags_;
  t.log_records_dropped = log_dropped_;
  t.param_changes = params_.change_count();
}

void Controller::apply_params(const CycleInput& in, CycleOutput& out, core::LogRecordWriter& log) {
  if (in.params.commit_id == 0) return;
  out.param_ack.commit_id = in.params.commit_id;
  out.param_ack.result =
      params_.apply_batch(in.params.items.data(), in.params.items.size(), moving(in));
  if (!out.param_ack.result.ok()) {
    notify(out, Notification::kParamsRejected);
    return;
  }
  notify(out, Notification::kParamsApplied);
  for (const auto& item : in.params.items) {
    log_param_change(log, exec_.frame(), item.id, item.value.value);
  }
}

void Controller::refresh_configs() {
  base_.set_config(base::base_config_from_params(params_));
  mode_cfg_ = modes::mode_config_from_params(params_);
  nav_map_cfg_ = modes::nav_mapping_config_from_params(params_);
  cue_cfg_ = modes::haptic_cue_config_from_params(params_);
  ns_damping_ = arm::nullspace_damping_from_params(params_);
  scan_stale_frames_ = static_cast<std::uint32_t>(params_.get_int(ParamId::kNavScanStaleFrames));
  scan_lost_frames_ = static_cast<std::uint32_t>(params_.get_int(ParamId::kNavScanLostFrames));
  marker_max_reproj_px_ = params_.get(ParamId::kModesMarkerMaxReproj);
  marker_max_age_frames_ = static_cast<std::uint32_t>(params_.get_int(ParamId::kModesMarkerMaxAge));
  // A refused filter configuration keeps the previous one (the table's ranges make it rare).
  if (loc_.has_map()) (void)loc_.configure(loc::loc_config_from_params(params_));
  drop_cfg_ = drop_config();
  config_changes_ = params_.change_count();
}

void Controller::track_arm_freshness(const CycleInput& in, CycleOutput& out) {
  const auto timeout = static_cast<std::uint32_t>(params_.get_int(ParamId::kArmStateTimeout));
  const std::uint32_t before = fault_flags_;
  lra_age_frames_ = in.lra.fresh ? 0 : lra_age_frames_ + 1;
  fra_age_frames_ = in.fra.fresh ? 0 : fra_age_frames_ + 1;
  auto set = [&](bool on, std::uint32_t flag) {
    fault_flags_ = on ? (fault_flags_ | flag) : (fault_flags_ & ~flag);
  };
  set(lra_age_frames_ > timeout, kFaultLraStateLost);
  set(fra_age_frames_ > timeout, kFaultFraStateLost);
  const std::uint32_t lost = kFaultLraStateLost | kFaultFraStateLost;
  if ((fault_flags_ & lost) != 0 && (before & lost) != (fault_flags_ & lost)) {
    notify(out, Notification::kArmStateLost);
  } else if ((before & lost) != 0 && (fault_flags_ & lost) == 0) {
    notify(out, Notification::kArmStateRestored);
  }
}

void Controller::run_base(const CycleInput& in, CycleOutput& out) {
  base_.step(in.can_rx.data(), in.can_rx.size(), nav_cmd_.v_x_mps, nav_cmd_.v_gamma_radps,
             out.can_tx);
  const base::BaseStatus& st = base_.status();
  const std::uint32_t before = fault_flags_;
  fault_flags_ = st.stop_reasons != 0 ? (fault_flags_ | kFaultBaseStopped)
                                      : (fault_flags_ & ~kFaultBaseStopped);
  if (st.stop_cue) notify(out, Notification::kBaseStopped);
  if ((before & kFaultBaseStopped) != 0 && (fault_flags_ & kFaultBaseStopped) == 0) {
    notify(out, Notification::kBaseRunning);
  }
  if (loc_active()) {
    loc_.on_odometry(st.measured.v_x_mps, st.measured.v_yaw_radps, core::kFramePeriod_s);
    return;
  }
  // Without the filter: dead reckoning from the base's own feedback between pose fixes.
  if (!in.has_base_pose) {
    const double dt = core::kFramePeriod_s;
    pose_.x_m += st.measured.v_x_mps * std::cos(pose_.yaw_rad) * dt;
    pose_.y_m += st.measured.v_x_mps * std::sin(pose_.yaw_rad) * dt;
    pose_.yaw_rad = modes::wrap_angle(pose_.yaw_rad + st.measured.v_yaw_radps * dt);
  }
}

bool Controller::loc_active() const {
  return params_.get_bool(ParamId::kLocEnabled) && loc_.has_map() && loc_.initialised();
}

void Controller::run_loc(const CycleInput& in, CycleOutput& out) {
  if (!loc_active()) return;
  if (in.has_scan) loc_.on_scan(in.scan.range_m);
  (void)loc_.step_slice();
  pose_ = loc_.pose();
  const bool was_lost = (fault_flags_ & kFaultLocLost) != 0;
  if (loc_.lost() && !was_lost) {
    fault_flags_ |= kFaultLocLost;
    notify(out, Notification::kLocLost);
  } else if (!loc_.lost() && was_lost) {
    fault_flags_ &= ~kFaultLocLost;
    notify(out, Notification::kLocRecovered);
  }
}

void Controller::run_nav_plan(const CycleInput& in) {
  if (nav_config_changes_ != params_.change_count() && nav_config_changes_ != ~0u &&
      planner_.idle()) {
    // Changed nav parameters reach the planner once it has finished its pending work.
    (void)planner_.configure(nav::nav_config_from_params(params_));
    nav_config_changes_ = params_.change_count();
  }
  const base::BaseStatus& st = base_.status();
  planner_.set_pose(pose_, st.measured.v_x_mps,
                    base::inner_to_central(st.motion.steer_inner_rad, base_.config().kin));
  if (in.has_scan) planner_.on_scan(in.scan.range_m, pose_);
  planner_.step_slice(params_.get_int(ParamId::kNavSliceUnits));
  obstacle_near_ = planner_.obstacle_near();
}

void Controller::run_nav_cue(CycleOutput& out) {
  (void)out;
  // The reference is the planned trajectory's pose `lookahead` steps ahead (t+40), while the
  // planner follows a path; unreachable goal or no trajectory: no reference, no cue.
  const nav::Trajectory& traj = planner_.trajectory();
  ref_valid_ = traj.valid && planner_.status() == nav::NavStatus::kFollowing;
  if (ref_valid_) {
    ref_ = traj.at(params_.get_int(ParamId::kHapticLookahead));
  }
  cue_ = modes::compute_haptic_cue(pose_, ref_, ref_valid_, cue_cfg_);  // eq. 9
}

void Controller::run_log(const CycleInput& in, CycleOutput& out, core::LogRecordWriter& log) {
  for (const Notification n : out.notifications) log_event(log, exec_.frame(), n, fault_flags_);
  if (!params_.get_bool(ParamId::kLogEnabled)) return;
  const auto divider = static_cast<std::uint64_t>(params_.get_int(ParamId::kLogCycleDivider));
  if (exec_.frame() % divider == 0) {
    fill_telemetry(out);  // the cycle record reads this frame's telemetry
    log_cycle(log, exec_.frame(), in, out);
  }
  // The log task runs last (table order), so the map takes only the room the frame's other
  // records left and never crowds one out.
  static_assert(kTaskLog + 1 == kTaskCount, "the log task must be the last in the table");
  map_log_.write(log, exec_.frame(), kMaxLogBytes - log.size());
  obstacle_log_.write(log, exec_.frame(), kMaxLogBytes - log.size(), planner_.costmap());
}

}  // namespace harmoni::app
