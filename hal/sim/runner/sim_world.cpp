#include "hal/sim/runner/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "firmware/base/hunter_frames.hpp"
#include "firmware/modes/poses.hpp"
#include "generated/panda_kinematics.hpp"
#include "hal/robot/robot_world.hpp"
#include "hal/sim/mujoco/arm_plant.hpp"
#include "hal/sim/runner/operator_view.hpp"
#include "hal/socketcan/socketcan_bus.hpp"
#include "hal/ydlidar/ydlidar_driver.hpp"
#include "hal/ydlidar/ydlidar_emulator.hpp"
#ifdef HARMONI_VISION
#include "hal/vision/sim_camera.hpp"
#else
namespace harmoni::hal::vision {
class SimCamera {};  // never made without vision; complete for the unique_ptr's deleter
}  // namespace harmoni::hal::vision
#endif

namespace harmoni::hal {
namespace {

using modes::Mode;

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint32_t kScanEveryFrames = 143;   // ~7 Hz
constexpr std::uint32_t kMarkerEveryFrames = 33;  // ~30 Hz
constexpr std::uint32_t kPoseEveryFrames = 100;   // localisation at 10 Hz
constexpr double kObjectHalf_m = 0.02;            // the 4 cm cube (scene_mjcf.hpp)

sim::HunterEmulatorConfig emulator_config(const SimOptions& opt) {
  sim::HunterEmulatorConfig c;
  c.geometry = hunter_geometry(opt.robot);
  if (opt.odometry_error) {
    // A base's odometry per seed: speed scale within about +-2 % (tyre radius, load), an
    // inner-wheel steering zero off by about 0.01 rad, 2 % slip along the track.
    loc::LocRng r(opt.seed * 2654435761u + 99u);
    c.odometry.speed_scale = 1.0 + r.gaussian(0.01);
    c.odometry.steer_bias_rad = r.gaussian(0.006);
    c.odometry.slip_sigma = 0.02;
    c.odometry.seed = opt.seed * 40503u + 7u;
  }
  return c;
}

OperatorConfig operator_config(const SimOptions& opt) {
  OperatorConfig c;
  c.distraction = opt.condition == SimCondition::kDistraction;
  return c;
}

// `harmoni ctl status` in a simulation with the emulated lidar: the driver's two lines.
class LidarLines : public Devices {
 public:
  explicit LidarLines(const ydlidar::Driver& d) : d_(d) {}
  std::vector<std::string> status_lines() const override {
    return {d_.status_line(), d_.device_line()};
  }
  std::string recover() override { return {}; }

 private:
  const ydlidar::Driver& d_;
};

}  // namespace

SimWorld::SimWorld(const SimOptions& opt)
    : opt_(opt),
      sc_(opt.scenario),
      plant_(std::make_unique<sim::ArmPlant>()),
      grid_(std::make_shared<nav::OccupancyGrid>()),
      emu_(emulator_config(opt)),
      lidar_rng_(opt.seed * 104729u + 3u),
      op_(opt.scenario, operator_config(opt), opt.seed),
      rng_(opt.seed * 7919u + 17u),
      lidar_(lidar_model(opt.robot)),
      camera_(camera_model(opt.robot)),
      footprint_(base_footprint(opt.robot)),
      home_(leader_home()),
      debug_(std::getenv("HARMONI_SIM_DEBUG") != nullptr) {
  bus_pose_ = sim::Pose2D{sc_.start_x_m, sc_.start_y_m, sc_.start_yaw_rad};
}

SimWorld::~SimWorld() {
  // The driver first (it stops the scan), then the device.
  if (lidar_drv_) lidar_drv_->stop();
  if (lidar_emu_) lidar_emu_->stop();
}

double SimWorld::emulated_range_m(double angle_cw_deg) {
  sim::Pose2D p;
  if (!lidar_pose_.read(p)) return 0.0;
  const LidarModel& m = lidar_;
  const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  const double sx = p.x_m + c * m.mount_x_m - s * m.mount_y_m;
  const double sy = p.y_m + s * m.mount_x_m + c * m.mount_y_m;
  // The X4 measures clockwise; the simulator's angles (and the core's beams) run
  // counter-clockwise.
  const double a = p.yaw_rad + m.mount_yaw_rad - angle_cw_deg * kPi / 180.0;
  const double r = cast_ray(sc_, sx, sy, a, m.range_max_m, m.height_m);
  std::normal_distribution<double> noise(0.0, m.noise_m);
  const double n = noise(lidar_rng_);
  return (std::isfinite(r) && r >= m.range_min_m) ? r + n : 0.0;
}

std::string SimWorld::start_lidar() {
  ydlidar::EmulatorConfig ec;
  ec.seed = opt_.seed;
  ec.range_m = [this](double cw_deg) { return emulated_range_m(cw_deg); };
  lidar_pose_.write(sim::Pose2D{sc_.start_x_m, sc_.start_y_m, sc_.start_yaw_rad});
  lidar_emu_ = std::make_unique<ydlidar::Emulator>(ec);
  if (std::string e = lidar_emu_->start(); !e.empty()) return e;
  ydlidar::DriverConfig dc;
  dc.path = lidar_emu_->path();
  dc.say = [p = opt_.progress](const std::string& line) {
    if (p) p(line);
  };
  lidar_drv_ = std::make_unique<ydlidar::Driver>(dc);
  if (std::string e = lidar_drv_->start(); !e.empty()) return "lidar: " + e;
  lidar_devices_ = std::make_unique<LidarLines>(*lidar_drv_);
  if (opt_.progress) opt_.progress(lidar_drv_->device_line());
  return {};
}

Devices* SimWorld::devices() { return lidar_devices_.get(); }

std::string SimWorld::lidar_status() const {
  return lidar_drv_ ? lidar_drv_->status_line() + "\n  " + lidar_drv_->device_line()
                    : std::string();
}

std::string SimWorld::setup() {
  if (std::string e = plant_->load("", scene_for(sc_, opt_.robot)); !e.empty()) return e;
  if (std::string e = scenario_map(sc_, *grid_); !e.empty()) return e;
  emu_.set_pose(sim::Pose2D{sc_.start_x_m, sc_.start_y_m, sc_.start_yaw_rad});
  if (!opt_.base_can.empty()) {
    // The base over a real CAN bus: frames go out and come in through SocketCAN.
    bus_ = std::make_unique<SocketCanBus>(
        opt_.base_can,
        std::vector<std::uint32_t>(base::kBaseToHostIds.begin(), base::kBaseToHostIds.end()));
    if (bus_->open() != CanOpenError::kNone) {
      return "cannot use CAN interface '" + opt_.base_can + "': " + bus_->last_error();
    }
  }
  if (opt_.lidar_pty) {
    if (std::string e = start_lidar(); !e.empty()) return e;
  }
  plant_->set_base_pose(sc_.start_x_m, sc_.start_y_m, sc_.start_yaw_rad);
  plant_->set_object_position(sc_.object_x_m, sc_.object_y_m, sc_.object_z_m + 0.02);
  if (opt_.marker == MarkerSource::kRendered) {
#ifdef HARMONI_VISION
    const RobotDescription& r = opt_.robot;
    vision::SimCameraConfig cc;
    cc.cam = {r.camera.fx_px,    r.camera.fy_px,    r.camera.cx_px, r.camera.cy_px, {},
              r.camera.width_px, r.camera.height_px};
    // The robot looks for its marker; the object carries the scenario's (they may differ).
    cc.marker = {r.marker.dictionary_index(), r.marker.id, r.marker.size_m};
    cc.printed_id = static_cast<int>(sc_.marker_id);
    // The sticker on the cube's top face: the eye-in-hand camera looks down on it.
    cc.face[0] = 0;
    cc.face[1] = 0;
    cc.face[2] = 1;
    cc.seed = opt_.seed;
    if (std::string e = vision::SimCamera::check(cc); !e.empty()) {
      return "the rendered camera: " + e;
    }
    camera_images_ = std::make_unique<vision::SimCamera>(sc_, cc);
#else
    return "the rendered camera needs the vision build (HARMONI_VISION); use --marker geometric";
#endif
  }
  return {};
}

std::string SimWorld::init(app::Controller& ctl, TraceInit& init) {
  if (const char* e = ctl.set_map(*grid_)) return std::string("the planner refused the map: ") + e;
  nav::Pose2 goal;
  pregrasp_pose(sc_, goal.x_m, goal.y_m, goal.yaw_rad, opt_.robot);
  if (std::string e = check_scenario_map(sc_, *grid_, goal.x_m, goal.y_m); !e.empty()) return e;
  ctl.set_goal(goal);
  init = TraceInit{grid_, true, goal};
  return {};
}

const CanStats* SimWorld::bus_stats() const { return bus_ ? &bus_->stats() : nullptr; }

std::uint64_t SimWorld::plant_collisions() const { return plant_->collision_count(); }

// The rendered camera: the core gets the previous capture's detection (one camera period of
// latency, fixed, so the run does not depend on the worker's speed), then this frame's image
// goes to the worker.
void SimWorld::read_camera(std::uint64_t f, const double cam_p[3], const double cam_R[9],
                           app::CycleInput& ci) {
#ifdef HARMONI_VISION
  // Fast runs wait for the worker (the same run for the same seed); paced runs never wait in
  // the frame: a late result is dropped and this camera frame captures nothing new.
  const bool paced = !opt_.base_can.empty() || opt_.realtime;
  vision::MarkerPose m;
  if (paced) {
    if (!camera_images_->try_collect(m)) return;
  } else {
    m = camera_images_->collect();
  }
  if (m.status == vision::DetectStatus::kDetected) {
    ci.has_marker = true;
    ci.marker = vision::SimCamera::core_detection(m, kObjectHalf_m);
    // Captures are stamped f * 1 ms (below): the age is this frame less the capture's frame.
    const std::uint64_t now_ns = f * 1000000u;
    ci.marker.age_frames =
        static_cast<std::uint32_t>(now_ns > m.capture_ns ? (now_ns - m.capture_ns) / 1000000u : 0);
  }
  vision::WorldPose cam, obj;
  const sim::FramePose o = plant_->object_pose();
  for (int r = 0; r < 3; ++r) {
    cam.p_m[r] = cam_p[r];
    obj.p_m[r] = o.p[r];
    for (int c = 0; c < 3; ++c) {
      cam.R[3 * r + c] = cam_R[3 * r + c];
      obj.R[3 * r + c] = o.R(r, c);
    }
  }
  camera_images_->capture(f * 1000000u, cam, obj);
#else
  (void)f, (void)cam_p, (void)cam_R, (void)ci;
#endif
}

bool SimWorld::read(std::uint64_t f, app::CycleInput& ci) {
  ci.lra = plant_->lra_state();
  ci.fra = plant_->fra_state();
  ci.gripper = plant_->gripper_state();
  if (bus_) {
    bus_->service();
    core::CanFrame rx[app::kMaxCanRx];
    const std::size_t n = bus_->receive(rx, app::kMaxCanRx);
    for (std::size_t i = 0; i < n; ++i) (void)ci.can_rx.try_push_back(rx[i]);
  } else {
    for (const auto& fr : emu_tx_) (void)ci.can_rx.try_push_back(fr);
  }
  const sim::Pose2D bp = bus_ ? bus_pose_ : emu_.pose();
  if (lidar_drv_) {
    // The scan as the robot gets it: bytes on a pty, parsed, assembled, binned.
    lidar_pose_.write(bp);
    ci.has_scan = lidar_drv_->take(ydlidar::Driver::now_ns(), ci.scan);
  } else if (f % kScanEveryFrames == 0) {
    ci.has_scan = true;
    simulate_scan(sc_, lidar_, bp.x_m, bp.y_m, bp.yaw_rad, rng_, ci.scan);
  }
  if (f % kMarkerEveryFrames == 0) {
    const sim::FramePose cam = plant_->fra_camera_pose();
    double p[3] = {cam.p.x(), cam.p.y(), cam.p.z()};
    double R[9];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R[3 * r + c] = cam.R(r, c);
    }
    if (camera_images_) {
      read_camera(f, p, R, ci);
    } else {
      ci.has_marker = simulate_marker(sc_, camera_, p, R, rng_, ci.marker);
    }
  }
  // The initial pose: the scenario's start, as a lab gives it (off by initial_pose_error_m to
  // the left for a kidnapped start); the core's particle filter localises from there. With
  // ground_truth_pose: the emulator's pose every 100 ms instead, the filter off. With a real
  // bus the world knows only where the base started; the core dead-reckons or localises.
  const bool gt = opt_.ground_truth_pose && !bus_;
  if (f == 0 || (gt && f % kPoseEveryFrames == 0)) {
    ci.has_base_pose = true;
    ci.base_pose = app::BasePose{bp.x_m, bp.y_m, bp.yaw_rad};
    if (f == 0 && !gt) {
      ci.base_pose.x_m -= std::sin(bp.yaw_rad) * opt_.initial_pose_error_m;
      ci.base_pose.y_m += std::cos(bp.yaw_rad) * opt_.initial_pose_error_m;
    }
  }
  if (f == 0 && (opt_.condition == SimCondition::kNoHaptic || opt_.ground_truth_pose)) {
    ci.params.commit_id = 1;
    if (opt_.condition == SimCondition::kNoHaptic) {
      ci.params.items.push_back({static_cast<std::uint16_t>(core::ParamId::kHapticEnabled),
                                 {core::ParamType::Bool, 0.0}});
    }
    if (opt_.ground_truth_pose) {
      ci.params.items.push_back(
          {static_cast<std::uint16_t>(core::ParamId::kLocEnabled), {core::ParamType::Bool, 0.0}});
    }
  }

  // The operator sees the robots (cameras, the leader in the hand) and acts.
  const OperatorView view =
      operator_view(*plant_, ci.lra, mode_, bp, bus_ ? bus_speed_mps_ : emu_.speed_mps(), home_);
  act_ = op_.act(view);
  if (debug_ && f % 2000 == 0 && mode_ != static_cast<std::uint8_t>(Mode::Nav)) {
    std::fprintf(stderr, "t %.1f %s tcp (%.3f %.3f %.3f) obj (%.3f %.3f %.3f) held %d grip %.3f\n",
                 static_cast<double>(f) / 1000.0, modes::mode_name(static_cast<Mode>(mode_)),
                 view.fra_tcp.x(), view.fra_tcp.y(), view.fra_tcp.z(), view.object.x(),
                 view.object.y(), view.object.z(), view.object_held ? 1 : 0,
                 plant_->gripper_width_m());
  }
  ci.keys = act_.keys;
  return true;
}

void SimWorld::write(std::uint64_t f, const app::CycleInput& in, const app::CycleOutput& out,
                     const app::Controller& ctl) {
  (void)in;
  // The world answers: the base over CAN, the arms in MuJoCo.
  if (bus_) {
    for (const core::CanFrame& fr : out.can_tx) (void)bus_->send(fr);
    bus_pose_ = out.telemetry.base;
    bus_speed_mps_ = ctl.base_status().measured.v_x_mps;
  } else {
    emu_tx_.clear();
    emu_.step(out.can_tx.data(), out.can_tx.size(), emu_tx_);
  }
  const sim::Pose2D nb = bus_ ? bus_pose_ : emu_.pose();
  const double base_speed = bus_ ? bus_speed_mps_ : emu_.speed_mps();
  plant_->set_base_pose(nb.x_m, nb.y_m, nb.yaw_rad);
  plant_->step_wrench(out.tau_lra_Nm, out.tau_fra_Nm, out.gripper.close, act_.wrench_array());
  mode_ = out.telemetry.mode;

  measure(f, out, ctl, nb, base_speed);
  if (opt_.progress && f % 10000 == 0) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "t %6.1f s  %-6s  base (%5.2f, %5.2f, %4.0f deg)  v %5.2f m/s  planner %s",
                  static_cast<double>(f) / 1000.0, modes::mode_name(ctl.mode()), nb.x_m, nb.y_m,
                  nb.yaw_rad * 180.0 / kPi, base_speed,
                  nav::nav_status_name(ctl.planner().status()));
    opt_.progress(line);
  }
  if (plant_->unstable()) {
    finished_ = true;
    outcome_ = "the MuJoCo simulation became unstable";
  } else if (dropped_once_ && plant_->object_in_bin() && ctl.mode() == Mode::Nav) {
    finished_ = completed_ = true;
    outcome_ = "object in the bin, leader back in navigation";
  }
}

void SimWorld::measure(std::uint64_t f, const app::CycleOutput& out, const app::Controller& ctl,
                       const sim::Pose2D& nb, double base_speed) {
  const Mode m = ctl.mode();
  if (m != last_mode_) {
    if (debug_) {
      std::fprintf(stderr, "t %.3f mode %s -> %s\n", static_cast<double>(f) / 1000.0,
                   modes::mode_name(last_mode_), modes::mode_name(m));
    }
    ++m_.mode_changes;
    if (m == Mode::Drop) dropped_once_ = true;
    last_mode_ = m;
  }
  (m == Mode::Nav ? m_.nav_frames : m_.manip_frames) += 1;
  const double clear = footprint_clearance(sc_, footprint_, nb.x_m, nb.y_m, nb.yaw_rad);
  m_.min_clear_m = std::min(m_.min_clear_m, clear);
  const bool touching = clear <= 1e-6;
  if (touching && !base_touching_) {
    ++m_.base_collisions;
    if (debug_) {
      std::fprintf(stderr, "base collision at t %.2f (%.2f, %.2f, %.1f deg)\n",
                   static_cast<double>(f) / 1000.0, nb.x_m, nb.y_m, nb.yaw_rad * 180 / kPi);
    }
  }
  base_touching_ = touching;
  for (const app::Notification n : out.notifications) {
    if (n == app::Notification::kLocLost) ++m_.loc_lost;
  }
  if (f % 10 != 0) return;
  const app::Telemetry& t = out.telemetry;
  if (!bus_) {  // with a real bus the world has no truth of its own
    m_.loc_err_m.push_back(std::hypot(t.base.x_m - nb.x_m, t.base.y_m - nb.y_m));
    m_.loc_heading_err_rad.push_back(
        std::fabs(std::remainder(t.base.yaw_rad - nb.yaw_rad, 2.0 * kPi)));
  }
  const bool nav_ref = t.ref_valid && m == Mode::Nav;
  ref_history_.emplace_back(nav_ref, t.ref);
  if (nav_ref) m_.ref_track.push_back({f / 10, t.ref.x_m, t.ref.y_m});
  if (m_.first_plan.empty() && ctl.planner().path().size() >= 2) {
    for (const nav::Point2& q : ctl.planner().path()) m_.first_plan.push_back({0, q.x_m, q.y_m});
  }
  const bool driving = m == Mode::Nav && std::fabs(base_speed) > 0.05;
  if (driving) m_.base_track.push_back({f / 10, nb.x_m, nb.y_m});
  // Deviation: the base against the reference pose the cue pulled it to `lag` samples earlier.
  const std::size_t lag =
      deviation_lag_samples(ctl.params().get_int(core::ParamId::kHapticLookahead),
                            ctl.params().get(core::ParamId::kNavDwaOutputDt));
  if (ref_history_.size() > lag) {
    const auto [valid, ref] = ref_history_.front();
    ref_history_.pop_front();
    if (valid && driving) {
      const double dx = nb.x_m - ref.x_m;
      const double dy = nb.y_m - ref.y_m;
      m_.dev_x_sum += std::fabs(std::cos(ref.yaw_rad) * dx + std::sin(ref.yaw_rad) * dy);
      m_.dev_y_sum += std::fabs(-std::sin(ref.yaw_rad) * dx + std::cos(ref.yaw_rad) * dy);
      ++m_.dev_n;
    }
  }
}

}  // namespace harmoni::hal
