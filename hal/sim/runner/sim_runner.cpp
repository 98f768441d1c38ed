#include "hal/sim/runner/sim_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <deque>
#include <iterator>
#include <memory>
#include <random>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/base/hunter_codec.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "firmware/modes/poses.hpp"
#include "generated/panda_kinematics.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/posix/log_writer.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/trace_file.hpp"
#include "hal/sim/hunter_emulator.hpp"
#include "hal/sim/map_loader.hpp"
#include "hal/sim/mujoco/arm_plant.hpp"
#include "hal/sim/operator_model.hpp"
#include "hal/sim/world_sensors.hpp"
#include "hal/socketcan/socketcan_bus.hpp"

namespace harmoni::hal {
namespace {

using modes::Mode;

constexpr double kPi = 3.14159265358979323846;
constexpr double kFraMountX_m = 0.62;  // FRA link0 on the Hunter's deck, ahead of the rear axle
constexpr double kFraMountY_m = -0.25;
constexpr double kPregraspAhead_m = 0.32;
constexpr std::uint32_t kScanEveryFrames = 143;   // ~7 Hz
constexpr std::uint32_t kMarkerEveryFrames = 33;  // ~30 Hz
constexpr std::uint32_t kPoseEveryFrames = 100;   // localisation at 10 Hz

sim::SceneConfig scene_for(const Scenario& sc) {
  sim::SceneConfig c;
  c.fra_mount_x_m = kFraMountX_m;
  c.fra_mount_y_m = kFraMountY_m;
  c.bin_x_m = kFraMountX_m - 0.198;  // under the TCP at the bin pose (scene_mjcf.hpp)
  c.bin_y_m = kFraMountY_m + 0.580;
  c.stand_x_m = sc.object_x_m;
  c.stand_y_m = sc.object_y_m;
  c.stand_height_m = sc.object_z_m;
  c.base_x_m = sc.start_x_m;
  c.base_y_m = sc.start_y_m;
  c.base_yaw_rad = sc.start_yaw_rad;
  return c;
}

}  // namespace

std::string scenario_map(const Scenario& sc, nav::OccupancyGrid& grid) {
  if (!sc.map_yaml.empty()) {
    const MapLoadResult r = load_ros_map(sc.map_yaml, grid);
    return r.ok ? std::string() : r.error;
  }
  nav::GridGeometry& g = grid.geometry;
  g.resolution_m = sc.map_resolution_m;
  g.width = static_cast<int>(std::ceil(sc.room_x_m / g.resolution_m)) + 2;
  g.height = static_cast<int>(std::ceil(sc.room_y_m / g.resolution_m)) + 2;
  g.origin_x_m = -g.resolution_m;
  g.origin_y_m = -g.resolution_m;
  if (g.width > nav::kMaxGridWidth || g.height > nav::kMaxGridHeight) {
    return "the room does not fit the planner's 400 x 400 cells at this resolution";
  }
  for (int cy = 0; cy < g.height; ++cy) {
    for (int cx = 0; cx < g.width; ++cx) {
      const nav::Point2 c = g.cell_center(cx, cy);
      bool occ = c.x_m < 0.0 || c.y_m < 0.0 || c.x_m > sc.room_x_m || c.y_m > sc.room_y_m;
      for (const Obstacle& o : sc.obstacles) {
        if (o.kind != ObstacleKind::Known) continue;
        occ = occ || (std::fabs(c.x_m - o.x_m) <= o.size_x_m / 2 &&
                      std::fabs(c.y_m - o.y_m) <= o.size_y_m / 2);
      }
      grid.set(cx, cy, occ ? nav::kOccOccupied : nav::kOccFree);
    }
  }
  return {};
}

std::string write_ros_map(const nav::OccupancyGrid& grid, const std::string& yaml_path) {
  const auto slash = yaml_path.find_last_of('/');
  const std::string stem = yaml_path.substr(slash == std::string::npos ? 0 : slash + 1);
  const std::string base = stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".yaml") == 0
                               ? stem.substr(0, stem.size() - 5)
                               : stem;
  const std::string dir = slash == std::string::npos ? "" : yaml_path.substr(0, slash + 1);
  const std::string pgm_name = base + ".pgm";
  const nav::GridGeometry& g = grid.geometry;
  // Both files through AtomicFile: a failed write leaves neither half-written.
  AtomicFile p;
  if (std::string e = p.open(dir + pgm_name); !e.empty()) return e;
  std::fprintf(p.file(), "P5\n%d %d\n255\n", g.width, g.height);
  for (int row = 0; row < g.height; ++row) {  // the image's first row is the map's top
    const int cy = g.height - 1 - row;
    for (int cx = 0; cx < g.width; ++cx) {
      const std::uint8_t v = grid.at(cx, cy);
      std::fputc(v == nav::kOccOccupied ? 0 : (v == nav::kOccFree ? 254 : 205), p.file());
    }
  }
  if (std::string e = p.commit(); !e.empty()) return e;
  AtomicFile y;
  if (std::string e = y.open(yaml_path); !e.empty()) return e;
  std::fprintf(y.file(),
               "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\nnegate: 0\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
               pgm_name.c_str(), g.resolution_m, g.origin_x_m, g.origin_y_m);
  return y.commit();
}

namespace {

Eigen::Vector3d world_to_frame(const sim::FramePose& f, const Eigen::Vector3d& w) {
  return f.R.transpose() * (w - f.p);
}

struct TrackPoint {
  std::uint64_t k;  // sample index (10 ms)
  double x_m, y_m;
};

double segment_distance(const TrackPoint& a, const TrackPoint& b, double x, double y) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((x - a.x_m) * dx + (y - a.y_m) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(x - (a.x_m + t * dx), y - (a.y_m + t * dy));
}

// Mean and largest distance from each base sample to the nearest segment of `ref`: segments join
// consecutive samples (k at most 2 apart; a gap has none) and, with window > 0, were recorded
// within `window` samples of the base sample. Base samples with no such segment are skipped.
void track_deviation(const std::vector<TrackPoint>& base, const std::vector<TrackPoint>& ref,
                     std::uint64_t window, double& mae_m, double& max_m) {
  mae_m = max_m = 0.0;
  if (base.empty() || ref.size() < 2) return;
  double sum = 0.0;
  std::size_t n = 0, lo = 0;
  for (const TrackPoint& p : base) {
    if (window > 0) {
      while (lo + 1 < ref.size() && ref[lo + 1].k + window < p.k) ++lo;
    }
    double best = 1e9;
    for (std::size_t i = lo; i + 1 < ref.size() && (window == 0 || ref[i].k <= p.k + window); ++i) {
      if (ref[i + 1].k - ref[i].k > 2) continue;
      best = std::min(best, segment_distance(ref[i], ref[i + 1], p.x_m, p.y_m));
    }
    if (best >= 1e9) continue;
    sum += best;
    max_m = std::max(max_m, best);
    ++n;
  }
  mae_m = n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

const char* condition_name(SimCondition c) {
  switch (c) {
    case SimCondition::kHaptic:
      return "haptic";
    case SimCondition::kNoHaptic:
      return "no-haptic";
    case SimCondition::kDistraction:
      return "distraction";
  }
  return "?";
}

void pregrasp_pose(const Scenario& sc, double& x_m, double& y_m, double& yaw_rad) {
  // Facing +x at the object (the paper's room: the object faces the start).
  yaw_rad = 0.0;
  x_m = sc.object_x_m - kPregraspAhead_m - kFraMountX_m;
  y_m = sc.object_y_m - kFraMountY_m;
}

SimSummary run_sim(const SimOptions& opt) {
  SimSummary sum;
  const Scenario& sc = opt.scenario;
  auto plant = std::make_unique<sim::ArmPlant>();
  sum.error = plant->load("", scene_for(sc));
  if (!sum.error.empty()) return sum;
  auto grid = std::make_shared<nav::OccupancyGrid>();
  sum.error = scenario_map(sc, *grid);
  if (!sum.error.empty()) return sum;

  auto ctl = std::make_unique<app::Controller>();
  if (const char* e = ctl->set_map(*grid)) {
    sum.error = std::string("the planner refused the map: ") + e;
    return sum;
  }
  double gx = 0, gy = 0, gyaw = 0;
  pregrasp_pose(sc, gx, gy, gyaw);
  ctl->set_goal(nav::Pose2{gx, gy, gyaw});
  std::unique_ptr<TraceWriter> trace;
  if (!opt.trace_path.empty()) {
    trace = std::make_unique<TraceWriter>();
    trace->set_init(TraceInit{grid, true, nav::Pose2{gx, gy, gyaw}});
  }

  sim::HunterEmulator emu;
  emu.set_pose(sim::Pose2D{sc.start_x_m, sc.start_y_m, sc.start_yaw_rad});
  // The base over a real CAN bus: frames go out and come in through SocketCAN, the pose is
  // integrated from the base's own motion feedback (0x221), and time is paced to the wall clock.
  std::unique_ptr<SocketCanBus> bus;
  sim::Pose2D bus_pose{sc.start_x_m, sc.start_y_m, sc.start_yaw_rad};
  base::MotionState bus_motion;
  const base::AckermannLimits kin = base::base_config_from_params(ctl->params()).kin;
  if (!opt.base_can.empty()) {
    bus = std::make_unique<SocketCanBus>(
        opt.base_can,
        std::vector<std::uint32_t>(std::begin(kHunterFeedbackIds), std::end(kHunterFeedbackIds)));
    if (bus->open() != CanOpenError::kNone) {
      sum.error =
          std::string("cannot use CAN interface '") + opt.base_can + "': " + bus->last_error();
      return sum;
    }
  }
  MonotonicClock wall;
  plant->set_base_pose(sc.start_x_m, sc.start_y_m, sc.start_yaw_rad);
  plant->set_object_position(sc.object_x_m, sc.object_y_m, sc.object_z_m + 0.02);

  OperatorConfig ocfg;
  ocfg.distraction = opt.condition == SimCondition::kDistraction;
  OperatorModel op(sc, ocfg, opt.seed);
  std::mt19937_64 rng(opt.seed * 7919u + 17u);
  const LidarModel lidar;
  const CameraModel camera;

  TargetLink link;
  LinkOptions lopt = opt.link;
  lopt.log_path = opt.log_path;
  const LinkSay say = opt.say ? opt.say : [](const char*, const std::string&) {};
  sum.error = link.load(lopt, say);
  if (!sum.error.empty()) return sum;

  std::unique_ptr<LogFileWriter> log;
  if (!opt.log_path.empty()) {
    log = std::make_unique<LogFileWriter>();
    sum.error = log->open(opt.log_path, *ctl, build_id());
    if (!sum.error.empty()) return sum;
  }

  auto in = std::make_unique<app::CycleInput>();
  auto out = std::make_unique<app::CycleOutput>();
  // Persisted parameters go in as init frames, recorded and logged like every other frame.
  sum.error = link.apply_params(
      *ctl, *in, *out,
      [&](const app::CycleInput& ci, const app::CycleOutput& co) {
        if (trace) trace->append(ci);
        if (log) {
          log->push(co);
          log->drain();
        }
      },
      say);
  if (!sum.error.empty()) {
    sum.error_status = 1;
    return sum;
  }
  sum.error = link.open(*ctl, say);
  if (!sum.error.empty()) {
    sum.error_status = 1;
    return sum;
  }
  HostLinkServer* server = link.server();
  const bool paced = bus != nullptr || opt.realtime;
  if (paced) {
    // With the host link, as on the target: the loop thread at SCHED_FIFO with memory locked
    // (the server thread, started above, keeps the normal policy), so link traffic cannot
    // preempt it. Not for --base-can alone: a loop catching up at FIFO priority would starve an
    // emulator process on the same machine.
    ctl->executive().set_timing_hook(&wall);
    if (server != nullptr) {
      for (const std::string& w : setup_realtime(RtConfig{}).warnings) say("warning", w);
    }
  }
  std::uint64_t prev_start_ns = 0;
  std::uint64_t pace_start_ns = wall.now_ns();
  core::FixedVector<core::CanFrame, app::kMaxCanRx> emu_tx;
  gen::panda::Pose home_pose;
  gen::panda::Jacobian J;
  gen::panda::pose_jacobian_flange(arm::to_vec7(modes::kLraHome_rad), home_pose, J);

  std::deque<std::pair<bool, app::BasePose>> ref_history;  // at 100 Hz, for the deviation
  std::vector<TrackPoint> ref_track, base_track;           // at 100 Hz, for the path deviation
  std::vector<TrackPoint> first_plan;                      // the first global path
  double dev_x_sum = 0.0, dev_y_sum = 0.0;
  std::uint64_t dev_n = 0;
  std::uint64_t nav_frames = 0, manip_frames = 0;
  double min_clear = 1e9;
  bool base_touching = false;
  std::uint64_t base_collisions = 0;
  Mode last_mode = Mode::Nav;
  bool dropped_once = false;
  double worst_us = 0.0;
  const auto wall0 = std::chrono::steady_clock::now();
  const auto limit = static_cast<std::uint64_t>(sc.time_limit_s * 1000.0);
  const bool debug = std::getenv("HARMONI_SIM_DEBUG") != nullptr;
  std::uint64_t f = 0;
  for (; f < limit; ++f) {
    app::CycleInput& ci = *in;
    ci = app::CycleInput{};
    ci.lra = plant->lra_state();
    ci.fra = plant->fra_state();
    ci.gripper = plant->gripper_state();
    if (opt.stop && opt.stop()) {
      sum.outcome = "stopped by a signal in mode " + std::string(modes::mode_name(ctl->mode()));
      break;
    }
    if (paced) {
      // Frame f starts f ms after the start, as on the target. Without a CAN bus, a loop more
      // than 20 ms behind (a loaded machine, a sanitizer build) drops the backlog instead of
      // racing to catch up. With one it catches up: the base on the bus runs in wall-clock time
      // and the pose is integrated from its feedback at 1 ms per frame.
      std::uint64_t due = pace_start_ns + f * 1000000ull;
      if (!bus && wall.now_ns() > due + 20000000ull) {
        pace_start_ns += wall.now_ns() - due;
        due = pace_start_ns + f * 1000000ull;
      }
      while (wall.now_ns() < due) {
        timespec ts{0, static_cast<long>(std::min<std::uint64_t>(due - wall.now_ns(), 200000))};
        nanosleep(&ts, nullptr);
      }
      const std::uint64_t now = wall.now_ns();
      if (prev_start_ns != 0 && now - prev_start_ns > 2000000ull) ++sum.late_wakeups;
      prev_start_ns = now;
    }
    if (bus) {
      bus->service();
      core::CanFrame rx[app::kMaxCanRx];
      const std::size_t n = bus->receive(rx, app::kMaxCanRx);
      for (std::size_t i = 0; i < n; ++i) {
        (void)ci.can_rx.try_push_back(rx[i]);
        base::HunterMessage msg;
        if (base::decode_frame(rx[i], msg) == base::DecodeStatus::kOk &&
            msg.kind == base::FrameKind::kMotionState) {
          bus_motion = msg.motion;
        }
      }
    } else {
      for (const auto& fr : emu_tx) (void)ci.can_rx.try_push_back(fr);
    }
    const sim::Pose2D bp = bus ? bus_pose : emu.pose();
    if (f % kScanEveryFrames == 0) {
      ci.has_scan = true;
      simulate_scan(sc, lidar, bp.x_m, bp.y_m, bp.yaw_rad, rng, ci.scan);
    }
    if (f % kMarkerEveryFrames == 0) {
      const sim::FramePose cam = plant->fra_camera_pose();
      double p[3] = {cam.p.x(), cam.p.y(), cam.p.z()};
      double R[9];
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) R[3 * r + c] = cam.R(r, c);
      }
      ci.has_marker = simulate_marker(sc, camera, p, R, rng, ci.marker);
    }
    if (f % kPoseEveryFrames == 0) {
      ci.has_base_pose = true;
      ci.base_pose = app::BasePose{bp.x_m, bp.y_m, bp.yaw_rad};
    }
    if (f == 0 && opt.condition == SimCondition::kNoHaptic) {
      ci.params.commit_id = 1;
      ci.params.items.push_back({static_cast<std::uint16_t>(core::ParamId::kHapticEnabled),
                                 {core::ParamType::Bool, 0.0}});
    }

    // The operator sees the robots (cameras, the leader in the hand) and acts.
    OperatorView view;
    view.mode = static_cast<std::uint8_t>(ctl->mode());
    view.base_x_m = bp.x_m;
    view.base_y_m = bp.y_m;
    view.base_yaw_rad = bp.yaw_rad;
    view.base_v_mps = bus ? bus_motion.v_mps : emu.speed_mps();
    gen::panda::Pose lra_fl;
    gen::panda::Jacobian J_lra;
    gen::panda::pose_jacobian_flange(arm::to_vec7(ci.lra.q_rad), lra_fl, J_lra);
    const arm::Vec6 twist = J_lra * arm::to_vec7(ci.lra.dq_radps);
    view.lra_p = lra_fl.p;
    view.lra_R = lra_fl.R;
    view.lra_v = twist.head<3>();
    view.lra_w = twist.tail<3>();
    view.home_p = home_pose.p;
    view.home_R = home_pose.R;
    const sim::FramePose fra_base = plant->arm_base_pose(sim::Arm::kFra);
    view.fra_tcp = world_to_frame(fra_base, plant->fra_tcp_pose().p);
    view.object = world_to_frame(fra_base, plant->object_position());
    view.object_held = plant->object_held();
    const OperatorAction act = op.act(view);
    if (debug && f % 2000 == 0 && ctl->mode() != Mode::Nav) {
      std::fprintf(stderr,
                   "t %.1f %s tcp (%.3f %.3f %.3f) obj (%.3f %.3f %.3f) held %d grip %.3f\n",
                   static_cast<double>(f) / 1000.0, modes::mode_name(ctl->mode()), view.fra_tcp.x(),
                   view.fra_tcp.y(), view.fra_tcp.z(), view.object.x(), view.object.y(),
                   view.object.z(), view.object_held ? 1 : 0, plant->gripper_width_m());
    }
    ci.keys = act.keys;

    if (server) server->frame_input(ci);  // a host-link command, recorded in the trace
    if (trace) trace->append(ci);
    const auto t0 = std::chrono::steady_clock::now();
    ctl->step(ci, *out);
    const auto t1 = std::chrono::steady_clock::now();
    worst_us = std::max(worst_us, std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (log) {
      log->push(*out);
      log->drain();
    }
    if (server) {
      server->frame_output(
          *out, *ctl,
          {log ? log->dropped_frames() : 0, sum.late_wakeups, bus ? &bus->stats() : nullptr});
    }

    // The world answers: the base over CAN, the arms in MuJoCo.
    if (bus) {
      for (const core::CanFrame& fr : out->can_tx) (void)bus->send(fr);
      const base::BodyTwist tw =
          base::hunter_to_twist(bus_motion.v_mps, bus_motion.steer_inner_rad, kin);
      bus_pose.x_m += tw.v_x_mps * std::cos(bus_pose.yaw_rad) * 0.001;
      bus_pose.y_m += tw.v_x_mps * std::sin(bus_pose.yaw_rad) * 0.001;
      bus_pose.yaw_rad = modes::wrap_angle(bus_pose.yaw_rad + tw.v_yaw_radps * 0.001);
    } else {
      emu_tx.clear();
      emu.step(out->can_tx.data(), out->can_tx.size(), emu_tx);
    }
    const sim::Pose2D nb = bus ? bus_pose : emu.pose();
    const double base_speed = bus ? bus_motion.v_mps : emu.speed_mps();
    plant->set_base_pose(nb.x_m, nb.y_m, nb.yaw_rad);
    plant->step_wrench(out->tau_lra_Nm, out->tau_fra_Nm, out->gripper.close, act.wrench_array());

    // Metrics.
    const Mode m = ctl->mode();
    if (m != last_mode) {
      if (debug) {
        std::fprintf(stderr, "t %.3f mode %s -> %s\n", static_cast<double>(f) / 1000.0,
                     modes::mode_name(last_mode), modes::mode_name(m));
      }
      ++sum.mode_changes;
      if (m == Mode::Drop) dropped_once = true;
      last_mode = m;
    }
    (m == Mode::Nav ? nav_frames : manip_frames) += 1;
    const double clear = footprint_clearance(sc, nb.x_m, nb.y_m, nb.yaw_rad);
    min_clear = std::min(min_clear, clear);
    const bool touching = clear <= 1e-6;
    if (touching && !base_touching) {
      ++base_collisions;
      if (debug) {
        std::fprintf(stderr, "base collision at t %.2f (%.2f, %.2f, %.1f deg)\n",
                     static_cast<double>(f) / 1000.0, nb.x_m, nb.y_m, nb.yaw_rad * 180 / kPi);
      }
    }
    base_touching = touching;
    if (f % 10 == 0) {
      const app::Telemetry& t = out->telemetry;
      ref_history.emplace_back(t.ref_valid && m == Mode::Nav, t.ref);
      if (t.ref_valid && m == Mode::Nav) ref_track.push_back({f / 10, t.ref.x_m, t.ref.y_m});
      if (first_plan.empty() && ctl->planner().path().size() >= 2) {
        for (const nav::Point2& q : ctl->planner().path()) first_plan.push_back({0, q.x_m, q.y_m});
      }
      if (m == Mode::Nav && std::fabs(base_speed) > 0.05) {
        base_track.push_back({f / 10, nb.x_m, nb.y_m});
      }
      const std::size_t lag =
          deviation_lag_samples(ctl->params().get_int(core::ParamId::kHapticLookahead),
                                ctl->params().get(core::ParamId::kNavDwaOutputDt));
      if (ref_history.size() > lag) {
        const auto [valid, ref] = ref_history.front();
        ref_history.pop_front();
        if (valid && m == Mode::Nav && std::fabs(base_speed) > 0.05) {
          const double dx = nb.x_m - ref.x_m;
          const double dy = nb.y_m - ref.y_m;
          dev_x_sum += std::fabs(std::cos(ref.yaw_rad) * dx + std::sin(ref.yaw_rad) * dy);
          dev_y_sum += std::fabs(-std::sin(ref.yaw_rad) * dx + std::cos(ref.yaw_rad) * dy);
          ++dev_n;
        }
      }
    }
    if (opt.progress && f % 10000 == 0) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "t %6.1f s  %-6s  base (%5.2f, %5.2f, %4.0f deg)  v %5.2f m/s  planner %s",
                    static_cast<double>(f) / 1000.0, modes::mode_name(m), nb.x_m, nb.y_m,
                    nb.yaw_rad * 180.0 / kPi, base_speed,
                    nav::nav_status_name(ctl->planner().status()));
      opt.progress(line);
    }
    if (plant->unstable()) {
      sum.outcome = "the MuJoCo simulation became unstable";
      break;
    }
    if (dropped_once && plant->object_in_bin() && m == Mode::Nav) {
      sum.completed = true;
      ++f;
      break;
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (log) {
    const std::string e = log->close();
    if (!e.empty()) {
      sum.error = e;
      sum.error_status = 1;
    }
  }
  if (trace) {
    const std::string e = trace->save(opt.trace_path);
    if (!e.empty()) {
      sum.error = e;
      sum.error_status = 1;
    }
  }
  link.finish(opt.linger_s, opt.stop);
  sum.link_counters = link.counters_line();
  sum.overruns = ctl->executive().total_overruns();
  sum.frames = f;
  sum.nav_time_s = static_cast<double>(nav_frames) / 1000.0;
  sum.manip_time_s = static_cast<double>(manip_frames) / 1000.0;
  // Path deviation: against the reference track, within 3 s (a base that follows the line late
  // scores zero; only leaving it counts). Plan deviation: against the first global plan (the
  // route before any driving; its points all carry k = 0, so every segment counts).
  track_deviation(base_track, ref_track, 300, sum.path_dev_mae_m, sum.path_dev_max_m);
  track_deviation(base_track, first_plan, 0, sum.plan_dev_mae_m, sum.plan_dev_max_m);
  sum.dev_mae_x_m = dev_n ? dev_x_sum / static_cast<double>(dev_n) : 0.0;
  sum.dev_mae_y_m = dev_n ? dev_y_sum / static_cast<double>(dev_n) : 0.0;
  sum.collisions = plant->collision_count() + base_collisions;
  sum.min_obstacle_dist_m = min_clear;
  sum.realtime_factor = wall_s > 0 ? (static_cast<double>(f) / 1000.0) / wall_s : 0.0;
  sum.worst_frame_us = worst_us;
  sum.distractions = op.blanks();
  if (sum.outcome.empty()) {
    sum.outcome = sum.completed
                      ? "object in the bin, leader back in navigation"
                      : "time limit reached in mode " + std::string(modes::mode_name(ctl->mode()));
  }
  return sum;
}

}  // namespace harmoni::hal
