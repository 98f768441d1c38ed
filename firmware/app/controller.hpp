#pragma once
// The composition root of the firmware: Controller::step is the one pure function the HAL
// calls every 1 ms (DESIGN §3). It owns every module's state, the parameter store and the
// executive; all memory is inside this object, sized at compile time.
#include <cstdint>

#include "firmware/app/cycle_io.hpp"
#include "firmware/app/cycle_log.hpp"
#include "firmware/arm/damped_pinv.hpp"
#include "firmware/arm/drop_sequence.hpp"
#include "firmware/arm/haptic_laws.hpp"
#include "firmware/arm/joint_trajectory.hpp"
#include "firmware/arm/torque_shaping.hpp"
#include "firmware/base/base_supervisor.hpp"
#include "firmware/core/executive.hpp"
#include "firmware/core/log_format.hpp"
#include "firmware/core/params.hpp"
#include "firmware/loc/particle_filter.hpp"
#include "firmware/modes/haptic_cue.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "firmware/modes/nav_mapping.hpp"
#include "firmware/nav/nav_planner.hpp"

namespace harmoni::app {

class Controller {
 public:
  Controller();

  // One frame: inputs in, outputs out. `out` is overwritten completely.
  void step(const CycleInput& in, CycleOutput& out);

  // Init time, before the first step: the room's map and the pre-grasp base pose the global
  // plan leads to. set_map returns nullptr or a sentence saying what was refused. Either one
  // (re)starts writing the map and goal into the log (map_info, map_run) over the next frames.
  const char* set_map(const nav::OccupancyGrid& map);
  void set_goal(const nav::Pose2& pregrasp_base_pose);

  // Writes the format records and the parameter snapshot that open a log file.
  bool describe_log(core::LogRecordWriter& w) const;
  // Room describe_log needs: several blocks' worth (the writer spreads its records over blocks).
  static constexpr std::size_t kLogDescriptionBytes = 8 * core::kMaxBlockPayload;
  static constexpr std::size_t kSnapshotParamsPerRecord = 32;

  core::Executive& executive() { return exec_; }
  const core::Executive& executive() const { return exec_; }
  const core::ParamStore& params() const { return params_; }
  std::uint64_t frame() const { return exec_.frame(); }
  modes::Mode mode() const { return modes_.mode(); }
  std::uint32_t fault_flags() const { return fault_flags_; }  // FaultFlag bits
  const base::BaseStatus& base_status() const { return base_.status(); }
  const base::DecodeCounters& base_rx_counters() const { return base_.rx_counters(); }
  const nav::NavPlanner& planner() const { return planner_; }
  const MapLog& map_log() const { return map_log_; }
  const loc::ParticleFilter& localisation() const { return loc_; }

 private:
  enum Task : std::size_t {
    kTaskControl = 0,
    kTaskBase,
    kTaskLoc,
    kTaskNavPlan,
    kTaskNavCue,
    kTaskLog,
    kTaskCount
  };

  struct ArmKin {
    arm::Pose flange;
    arm::Mat67 J = arm::Mat67::Zero();
  };

  void apply_params(const CycleInput& in, CycleOutput& out, core::LogRecordWriter& log);
  void track_arm_freshness(const CycleInput& in, CycleOutput& out);
  void run_control(const CycleInput& in, CycleOutput& out, core::LogRecordWriter& log);
  void run_base(const CycleInput& in, CycleOutput& out);
  void run_loc(const CycleInput& in, CycleOutput& out);
  bool loc_active() const;
  void run_nav_plan(const CycleInput& in);
  void run_nav_cue(CycleOutput& out);
  void run_log(const CycleInput& in, CycleOutput& out, core::LogRecordWriter& log);
  void fill_telemetry(CycleOutput& out) const;

  void update_modes(const CycleInput& in, const ArmKin& fra, CycleOutput& out,
                    core::LogRecordWriter& log);
  void enter_mode(modes::Mode m, bool forced, const CycleInput& in);
  // The leader torque of the mode: eq. 1 (arm::leader_torque) in NAV and MANIP, joint impedance
  // along a trajectory in ALIGN and RETURN, a lock in DROP.
  void lra_torque(const CycleInput& in, const ArmKin& lra, const ArmKin& fra, arm::Vec7& tau) const;
  void fra_torque(const CycleInput& in, arm::Vec7& tau);
  void update_navigation(const ArmKin& lra, CycleOutput& out);
  arm::DropConfig drop_config() const;
  void refresh_configs();
  bool moving(const CycleInput& in) const;
  static void notify(CycleOutput& out, Notification n);

  core::Executive exec_;
  core::ParamStore params_;
  arm::TorqueShaper shaper_lra_;
  arm::TorqueShaper shaper_fra_;
  modes::ModeMachine modes_;
  modes::NavMapping nav_map_;
  modes::NavCommand nav_cmd_;
  modes::HapticCue cue_;
  arm::Pose lra_home_;

  // Mode-specific state, set when a mode is entered.
  arm::JointTrajectory lra_traj_;  // ALIGN: to q_fra; RETURN: to home
  arm::DropSequence drop_;         // DROP: to the bin, open, to the carry pose
  std::uint32_t traj_frame_ = 0;
  Joints lra_lock_q_{};
  Joints fra_hold_q_{};
  bool fra_hold_set_ = false;
  bool lra_seen_ = false;  // a fresh state has arrived at least once
  bool fra_seen_ = false;
  bool gripper_closed_ = false;

  base::BaseSupervisor base_;
  nav::NavPlanner planner_;
  loc::ParticleFilter loc_;   // the base pose in the planner's map (loc.enabled)
  ObstacleLog obstacle_log_;  // the costmap's lidar layer, a pass every kObstaclePassFrames
  MapLog map_log_;  // the map and goal as given, written into the log after set_map/set_goal
  std::uint32_t nav_config_changes_ = ~0u;
  // The modules' configurations from the parameter table, rebuilt together by refresh_configs()
  // whenever the parameters change (the planner's waits until it is idle: run_nav_plan).
  modes::ModeConfig mode_cfg_;
  arm::DropConfig drop_cfg_;  // the drop's poses and limits, and ALIGN/RETURN's limits
  modes::NavMappingConfig nav_map_cfg_;
  modes::HapticCueConfig cue_cfg_;
  arm::NullspaceDamping ns_damping_;
  // Sensor limits: nav.scan_stale_frames < nav.scan_lost_frames (a pair rule in params.hpp);
  // a marker detection above modes.marker_max_reproj_px or older than modes.marker_max_age_frames
  // is not counted.
  std::uint32_t scan_stale_frames_ = 0;
  std::uint32_t scan_lost_frames_ = 0;
  double marker_max_reproj_px_ = 0.0;
  std::uint32_t marker_max_age_frames_ = 0;
  std::uint32_t config_changes_ = ~0u;  // param change count the configs were built at
  BasePose pose_{};
  BasePose ref_{};
  bool ref_valid_ = false;
  bool marker_visible_ = false;
  std::uint32_t markers_rejected_ = 0;  // detections refused (reprojection error or age)
  bool obstacle_near_ = false;
  double x_lra_m_ = 0.0;
  double gamma_lra_rad_ = 0.0;

  std::uint32_t lra_age_frames_ = 0;
  std::uint32_t fra_age_frames_ = 0;
  std::uint32_t scan_age_frames_ = 0;  // frames since the last lidar scan
  std::uint32_t fault_flags_ = 0;
  std::uint32_t log_dropped_ = 0;
};

}  // namespace harmoni::app
