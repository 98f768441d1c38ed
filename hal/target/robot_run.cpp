#include "hal/target/robot_run.hpp"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <condition_variable>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/base/hunter_frames.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/robot/robot_description.hpp"
#include "hal/sim/room.hpp"
#include "hal/sim/scenario.hpp"
#include "hal/target/lidar_sensors.hpp"
#include "hal/target/robot_camera.hpp"
#include "hal/target/target_world.hpp"
#if HARMONI_HIL_BENCH
#include "franka_standin/bench.h"
#include "hal/sim/bench/sim_bench_set.hpp"
#endif

namespace harmoni::hal {
namespace {

FrankaArmConfig arm_config(const RobotDescription& r, const char* name, const std::string& addr,
                           bool enforce_rt) {
  FrankaArmConfig c;
  c.name = name;
  c.address = addr;
  c.cutoff_hz = r.franka.cutoff_hz;
  c.lower_torque_Nm = r.franka.lower_torque_Nm;
  c.upper_torque_Nm = r.franka.upper_torque_Nm;
  c.lower_force_N = r.franka.lower_force_N;
  c.upper_force_N = r.franka.upper_force_N;
  c.rt_priority = r.franka.rt_priority;
  c.command_timeout_ms = static_cast<std::uint32_t>(r.franka.command_timeout_ms);
  c.enforce_rt = enforce_rt;
  return c;
}

FrankaHandConfig hand_config(const RobotDescription& r) {
  FrankaHandConfig c;
  c.address = r.devices.follower_fci;
  c.speed_mps = r.hand.speed_mps;
  c.force_N = r.hand.force_N;
  c.epsilon_inner_m = r.hand.epsilon_inner_m;
  c.epsilon_outer_m = r.hand.epsilon_outer_m;
  return c;
}

void print_ages(std::FILE* out, const char* what, const AgeHistogram& h) {
  std::fprintf(out, "%s: p50 %.0f us  p99 %.0f us  max %.0f us  (%" PRIu64 " frames)\n", what,
               static_cast<double>(h.quantile_ns(0.5)) / 1e3,
               static_cast<double>(h.quantile_ns(0.99)) / 1e3,
               static_cast<double>(h.max_ns()) / 1e3, h.count());
}

void print_loss(std::FILE* out, const char* arm, const StateLoss& l) {
  if (!l.seen) return;
  std::fprintf(out, "%s state lost: last good state at frame %" PRIu64 ", lost at %" PRIu64, arm,
               l.last_good_frame, l.lost_frame);
  if (l.base_zero) {
    std::fprintf(out,
                 ", base command zero at %" PRIu64 " (%" PRIu64 " ms after the last good state)\n",
                 l.base_zero_frame, l.base_zero_frame - l.last_good_frame);
  } else {
    std::fprintf(out, ", the base command never went to zero\n");
  }
}

#if HARMONI_HIL_BENCH
// Faults for the hardware-in-the-loop runs, from HARMONI_HIL_FAULTS: a comma-separated list of
// ARM-reflex@S or ARM-network@S (ARM leader or follower, S seconds after the loop starts): that
// arm's FCI loop then ends with a ControlException (joint_reflex) or a NetworkException, as a
// real arm's would. The stand-in's fault injection, never in a build on the real libfranka.
class HilFaults {
 public:
  std::string parse(const char* spec, const RobotDescription& robot) {
    if (spec == nullptr || *spec == '\0') return {};
    std::string s = spec;
    std::size_t pos = 0;
    while (pos <= s.size()) {
      const std::size_t comma = std::min(s.find(',', pos), s.size());
      const std::string item = s.substr(pos, comma - pos);
      const std::size_t at = item.find('@');
      const std::size_t dash = item.find('-');
      Fault f;
      char* end = nullptr;
      if (at != std::string::npos && dash != std::string::npos && dash < at) {
        const std::string arm = item.substr(0, dash);
        f.kind = item.substr(dash + 1, at - dash - 1);
        f.at_s = std::strtod(item.c_str() + at + 1, &end);
        f.address = arm == "leader"     ? robot.devices.leader_fci
                    : arm == "follower" ? robot.devices.follower_fci
                                        : "";
      }
      if (f.address.empty() || (f.kind != "reflex" && f.kind != "network") || end == nullptr ||
          *end != '\0' || !(f.at_s >= 0.0 && f.at_s < 1e5)) {
        return "HARMONI_HIL_FAULTS: '" + item +
               "' is not ARM-reflex@S or ARM-network@S (ARM leader or follower, S seconds)";
      }
      faults_.push_back(f);
      pos = comma + 1;
    }
    return {};
  }
  void start() {
    if (faults_.empty()) return;
    thread_ = std::thread([this] {
      const auto t0 = std::chrono::steady_clock::now();
      for (const Fault& f : faults_) {
        std::unique_lock<std::mutex> lk(m_);
        if (cv_.wait_until(lk, t0 + std::chrono::duration<double>(f.at_s),
                           [this] { return stop_; }))
          return;
        if (f.kind == "reflex") {
          franka_standin::inject_control_exception(
              f.address,
              "libfranka: Move command aborted: motion aborted by reflex! [\"joint_reflex\"]",
              "joint_reflex");
        } else {
          franka_standin::inject_network_exception(f.address, "libfranka: UDP receive: Timeout");
        }
      }
    });
  }
  void stop() {
    {
      std::lock_guard<std::mutex> lk(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  ~HilFaults() { stop(); }

 private:
  struct Fault {
    std::string address, kind;
    double at_s = 0.0;
  };
  std::vector<Fault> faults_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
};
#endif

}  // namespace

int run_robot(const RobotRunOptions& opt, std::FILE* out, std::FILE* err) {
  auto fail = [&](int status, const std::string& why) {
    std::fprintf(err, "harmoni-fw: %s\n", why.c_str());
    return status;
  };
  const RobotLoad rl = load_robot_file(opt.robot_path);
  if (!rl.ok) return fail(2, rl.error);
  const RobotDescription& robot = rl.robot;
  Scenario sc = paper_scenario();
  if (opt.scenario != "paper") {
    if (std::string e = load_scenario(opt.scenario, sc); !e.empty()) return fail(2, e);
  }
  auto map = std::make_shared<nav::OccupancyGrid>();
  if (std::string e = scenario_map(sc, *map); !e.empty()) return fail(2, e);
  nav::Pose2 goal;
  pregrasp_pose(sc, goal.x_m, goal.y_m, goal.yaw_rad, robot);

  TargetParts parts;
  std::unique_ptr<SensorSource> own_sensors;
#if HARMONI_HIL_BENCH
  // The libfranka stand-in's arms: the MuJoCo bench with the simulated operator on the leader.
  std::string bench_err;
  std::unique_ptr<SimBenchSet> bench =
      make_sim_bench(sc, robot, SimCondition::kHaptic, opt.seed, bench_err,
                     /*own_physics_thread=*/false);
  if (!bench) return fail(1, "the simulated bench: " + bench_err);
  parts.sensors = bench->sensors.get();
  parts.station = bench->station.get();
  franka_standin::install_bench(bench->bench);
  parts.finished = [b = bench.get()] { return b->bench->task().completed; };
  HilFaults hil_faults;
  if (std::string e = hil_faults.parse(std::getenv("HARMONI_HIL_FAULTS"), robot); !e.empty()) {
    return fail(2, e);
  }
  std::fprintf(out,
               "harmoni-fw: libfranka stand-in: both arms and the Hand are the MuJoCo bench "
               "(hardware in the loop)\n");
#else
  // The lidar on the robot file's serial port and, in a vision build, the eye-in-hand camera.
  auto say = [out](const std::string& m) { std::fprintf(out, "harmoni-fw: %s\n", m.c_str()); };
  std::string camera_err;
  std::unique_ptr<MarkerFeed> camera = make_robot_camera(robot, say, camera_err);
  if (!camera_err.empty()) return fail(2, camera_err);
  own_sensors = std::make_unique<LidarSensors>(
      robot.devices.lidar_serial, app::BasePose{sc.start_x_m, sc.start_y_m, sc.start_yaw_rad}, say,
      std::move(camera));
  parts.sensors = own_sensors.get();
#endif
  if (std::string e = parts.sensors->open(); !e.empty()) return fail(1, e);

  FrankaArm leader(arm_config(robot, "leader", robot.devices.leader_fci, opt.enforce_rt));
  FrankaArm follower(arm_config(robot, "follower", robot.devices.follower_fci, opt.enforce_rt));
  FrankaHand hand(hand_config(robot));
  if (std::string e = leader.start(); !e.empty()) return fail(1, "leader: " + e);
  if (std::string e = follower.start(); !e.empty()) return fail(1, "follower: " + e);
  if (std::string e = hand.start(); !e.empty()) return fail(1, "hand: " + e);
  SocketCanBus bus(robot.devices.can, std::vector<std::uint32_t>(base::kBaseToHostIds.begin(),
                                                                 base::kBaseToHostIds.end()));
  if (bus.open() != CanOpenError::kNone) {
    return fail(1, "cannot use CAN interface '" + robot.devices.can + "': " + bus.last_error());
  }
  parts.leader = &leader;
  parts.follower = &follower;
  parts.hand = &hand;
  parts.bus = &bus;
  parts.map = map;
  parts.goal = goal;
  parts.on_message = [out](const std::string& m) {
    std::fprintf(out, "harmoni-fw: %s\n", m.c_str());
  };
  for (const std::string& l : TargetWorld(parts).status_lines()) {
    std::fprintf(out, "harmoni-fw: %s\n", l.c_str());
  }

  auto ctl = std::make_unique<app::Controller>();
  TargetWorld world(parts);
  LoopOptions lo;
  lo.pacing = Pacing::kRealTime;
  lo.max_frames = static_cast<std::uint64_t>(opt.max_time_s * 1000.0 + 0.5);
  lo.log_path = opt.log_path;
  lo.trace_path = opt.trace_path;
  lo.robot = &robot;
  lo.link = opt.link;
  lo.say = print_say("harmoni-fw", out);
  lo.linger_s = opt.linger_s;
  lo.stop = opt.stop;
#if HARMONI_HIL_BENCH
  hil_faults.start();
#endif
  const LoopResult r = run_frames(*ctl, world, lo);
#if HARMONI_HIL_BENCH
  hil_faults.stop();
#endif
  hand.stop();
  follower.stop();
  leader.stop();
  if (!r.started) return fail(r.error_status, r.error);

  const auto& l = r.latency;
  std::fprintf(out,
               "frames %" PRIu64 "  missed deadlines %" PRIu64 "  late wake-ups %" PRIu64
               "  worst step %.1f us  log dropped frames %" PRIu64 "\n",
               r.frames, r.missed_deadlines, r.late_wakeups, r.worst_step_us, r.log_dropped_frames);
  std::fprintf(out, "wake-up latency: p50 %.1f us  p99 %.1f us  max %.1f us\n",
               static_cast<double>(l.quantile(0.5)) / 1e3,
               static_cast<double>(l.quantile(0.99)) / 1e3, static_cast<double>(l.max()) / 1e3);
  const TargetTiming& t = world.timing();
  print_ages(out, "leader state age", t.leader_age);
  print_ages(out, "follower state age", t.follower_age);
  std::fprintf(out,
               "fresh states: leader %" PRIu64 "  follower %" PRIu64 "  non-finite: leader %" PRIu64
               "  follower %" PRIu64 "\n",
               t.leader_fresh, t.follower_fresh, t.leader_nonfinite, t.follower_nonfinite);
  print_loss(out, "leader", t.leader_loss);
  print_loss(out, "follower", t.follower_loss);
  for (const std::string& s : world.status_lines()) std::fprintf(out, "%s\n", s.c_str());
  const std::uint32_t faults = ctl->fault_flags();
  char fbuf[200];
  const base::BaseStatus& bs = ctl->base_status();
  std::fprintf(out,
               "mode %s  faults %s  base %s (stop reasons 0x%x, latched fault word 0x%04x, "
               "commands sent %u, standby recoveries %u)\n",
               modes::mode_name(ctl->mode()), app::format_fault_flags(faults, fbuf, sizeof fbuf),
               base::base_state_name(bs.state), bs.stop_reasons, bs.latched_fault_word,
               bs.commands_sent, bs.standby_recoveries);
  if (!r.link_counters.empty()) std::fprintf(out, "%s\n", r.link_counters.c_str());
  int status = 0;
#if HARMONI_HIL_BENCH
  const auto task = bench->bench->task();
  std::fprintf(out,
               "task %s  collisions %" PRIu64 " (base %" PRIu64 ", arms %" PRIu64
               ")  min obstacle distance %.3f m  physics steps %" PRIu64 " (late %" PRIu64
               ", resyncs %" PRIu64 ")%s\n",
               task.completed ? "completed" : "not completed",
               task.base_collisions + task.arm_collisions, task.base_collisions,
               task.arm_collisions, task.min_clearance_m, task.steps, task.late_steps, task.resyncs,
               task.unstable ? "  MuJoCo unstable" : "");
  if (!task.completed && !r.stopped && lo.max_frames == 0) status = 1;
  franka_standin::install_bench(nullptr);
#endif
  if (!r.error.empty()) return fail(1, r.error);
  return status;
}

}  // namespace harmoni::hal
