#include "hal/target/robot_run.hpp"

#include <cinttypes>
#include <memory>

#include "firmware/app/controller.hpp"
#include "firmware/base/hunter_frames.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/robot/robot_description.hpp"
#include "hal/sim/room.hpp"
#include "hal/sim/scenario.hpp"
#include "hal/target/target_world.hpp"
#if HARMONI_HIL_BENCH
#include "hal/sim/bench/sim_bench.hpp"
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

// Until the sensors issue lands, a robot without the simulated world has no lidar and no
// marker detection: the core gets the start pose once and dead-reckons from the Hunter's
// odometry (the base then drives on the known map only, and nothing switches to arm mode).
class StartPoseOnly : public SensorSource {
 public:
  explicit StartPoseOnly(const app::BasePose& p) : pose_(p) {}
  std::string open() override { return {}; }
  void read(std::uint64_t frame, app::CycleInput& in) override {
    if (frame != 0) return;
    in.has_base_pose = true;
    in.base_pose = pose_;
  }
  std::string describe() const override {
    return "sensors: none yet (no lidar, no camera); the base pose fixed once at the scenario's "
           "start, then the Hunter's odometry";
  }

 private:
  app::BasePose pose_;
};

void print_ages(std::FILE* out, const char* what, const AgeHistogram& h) {
  std::fprintf(out, "%s: p50 %.0f us  p99 %.0f us  max %.0f us  (%" PRIu64 " frames)\n", what,
               static_cast<double>(h.quantile_ns(0.5)) / 1e3,
               static_cast<double>(h.quantile_ns(0.99)) / 1e3,
               static_cast<double>(h.max_ns()) / 1e3, h.count());
}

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
  std::unique_ptr<SimBenchSet> bench = make_sim_bench(sc, robot, opt.seed, bench_err);
  if (!bench) return fail(1, "the simulated bench: " + bench_err);
  parts.sensors = bench->sensors.get();
  parts.station = bench->station.get();
  parts.finished = [b = bench.get()] { return b->task_done(); };
  std::fprintf(out,
               "harmoni-fw: libfranka stand-in: both arms and the Hand are the MuJoCo bench "
               "(hardware in the loop)\n");
#else
  own_sensors =
      std::make_unique<StartPoseOnly>(app::BasePose{sc.start_x_m, sc.start_y_m, sc.start_yaw_rad});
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
  const LoopResult r = run_frames(*ctl, world, lo);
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
  for (const std::string& s : world.status_lines()) std::fprintf(out, "%s\n", s.c_str());
  const std::uint32_t faults = ctl->fault_flags();
  char fbuf[200];
  std::fprintf(out, "mode %s  faults %s\n", modes::mode_name(ctl->mode()),
               app::format_fault_flags(faults, fbuf, sizeof fbuf));
  if (!r.link_counters.empty()) std::fprintf(out, "%s\n", r.link_counters.c_str());
  int status = 0;
#if HARMONI_HIL_BENCH
  std::fprintf(out, "task %s  collisions %" PRIu64 "  min obstacle distance %.3f m\n",
               bench->task_done() ? "completed" : "not completed", bench->collisions(),
               bench->min_clearance_m());
  if (!bench->task_done() && !r.stopped && lo.max_frames == 0) status = 1;
#endif
  if (!r.error.empty()) return fail(1, r.error);
  return status;
}

}  // namespace harmoni::hal
