// harmoni sim: the paper's task end to end in simulation.
#include <cerrno>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "hal/sim/runner/sim_runner.hpp"
#include "host/cli/commands.hpp"

namespace harmoni::cli {
namespace {

volatile std::sig_atomic_t g_sim_stop = 0;
void on_sim_signal(int) { g_sim_stop = 1; }

constexpr const char* kUsage =
    "usage: harmoni sim [--scenario NAME|FILE] [--condition haptic|no-haptic|distraction]\n"
    "                   [--seed N] [--log FILE] [--trace FILE] [--base-can IFACE] [--json]\n"
    "                   [--quiet] [--realtime] [--link ADDR:PORT [--key FILE]] [--params FILE]\n"
    "                   [--linger SECONDS] [--fast] [--max-time SECONDS] [--robot FILE]\n"
    "  --base-can IFACE drives the Hunter (or harmoni hunter-emu --can IFACE) over SocketCAN,\n"
    "  paced at real time\n"
    "  --trace FILE records every cycle input, for harmoni replay TRACE --compare LOG\n"
    "  --max-time S stops the run after S simulated seconds (default: the scenario's limit)\n"
    "  --realtime paces the loop to the wall clock (1 kHz), as on the target\n"
    "  --link ADDR:PORT serves the host link as harmoni-fw does (UDP; port 0 picks a free one):\n"
    "  harmoni ctl and harmoni log download work against the simulator; the run is paced at\n"
    "  real time unless --fast is given\n"
    "  --key FILE the link's shared key (commands that change anything need it)\n"
    "  --params FILE load persisted parameters at the start, save accepted changes\n"
    "  --linger S after the run, keep answering the link for S seconds (SIGINT/SIGTERM end it)\n"
    "  harmoni sim [--scenario NAME|FILE] --write-map FILE.yaml: the scenario's map as a ROS\n"
    "  map_server map (YAML + PGM), then exit\n"
    "  NAME: paper (built in, the default); FILE: a scenario TOML file\n"
    "  --robot FILE a robot description (TOML; default: the built-in one, written out in\n"
    "  hal/robot/hunter-panda.toml): mounts, sensors, footprint, steering, for the simulated\n"
    "  world and the firmware's geometry parameters alike\n";

void print_summary(const hal::SimSummary& s, const hal::SimOptions& o, bool json) {
  if (json) {
    std::printf(
        "{\"completed\": %s, \"nav_time_s\": %.3f, \"manip_time_s\": %.3f, \"dev_mae_x_m\": %.4f, "
        "\"dev_mae_y_m\": %.4f, \"path_dev_mae_m\": %.4f, \"path_dev_max_m\": %.4f, "
        "\"plan_dev_mae_m\": %.4f, \"plan_dev_max_m\": %.4f, "
        "\"collisions\": %" PRIu64
        ", \"min_obstacle_dist_m\": %.3f, "
        "\"frames\": %" PRIu64
        ", \"realtime_factor\": %.2f, \"worst_frame_us\": %.1f, \"late_wakeups\": %" PRIu64
        ", \"overruns\": %" PRIu64
        ", "
        "\"scenario\": \"%s\", \"condition\": \"%s\", \"seed\": %" PRIu64
        ", \"outcome\": \"%s\"}\n",
        s.completed ? "true" : "false", s.nav_time_s, s.manip_time_s, s.dev_mae_x_m, s.dev_mae_y_m,
        s.path_dev_mae_m, s.path_dev_max_m, s.plan_dev_mae_m, s.plan_dev_max_m, s.collisions,
        s.min_obstacle_dist_m, s.frames, s.realtime_factor, s.worst_frame_us, s.late_wakeups,
        s.overruns, o.scenario.name.c_str(), hal::condition_name(o.condition), o.seed,
        s.outcome.c_str());
    return;
  }
  std::printf("scenario %s, condition %s, seed %" PRIu64 "\n", o.scenario.name.c_str(),
              hal::condition_name(o.condition), o.seed);
  std::printf("  completed            %s (%s)\n", s.completed ? "yes" : "no", s.outcome.c_str());
  std::printf("  time in navigation   %.1f s\n", s.nav_time_s);
  std::printf("  time in manipulation %.1f s\n", s.manip_time_s);
  std::printf("  deviation MAE        along-track %.3f m, cross-track %.3f m\n", s.dev_mae_x_m,
              s.dev_mae_y_m);
  std::printf("  path deviation       mean %.3f m, max %.3f m (base track vs reference track)\n",
              s.path_dev_mae_m, s.path_dev_max_m);
  std::printf("  plan deviation       mean %.3f m, max %.3f m (base track vs first global plan)\n",
              s.plan_dev_mae_m, s.plan_dev_max_m);
  std::printf("  collisions           %" PRIu64 "\n", s.collisions);
  std::printf("  min obstacle dist    %.3f m\n", s.min_obstacle_dist_m);
  std::printf("  frames               %" PRIu64 " (%.1f s), real-time factor %.2f\n", s.frames,
              static_cast<double>(s.frames) / 1000.0, s.realtime_factor);
  std::printf("  worst frame compute  %.1f us\n", s.worst_frame_us);
  if (o.realtime || !o.base_can.empty()) {
    std::printf("  paced at real time   late frames %" PRIu64 ", task overruns %" PRIu64 "\n",
                s.late_wakeups, s.overruns);
  }
}

}  // namespace

int cmd_sim(int argc, char** argv) {
  hal::SimOptions opt;
  opt.scenario = hal::paper_scenario();
  bool json = false;
  bool quiet = false;
  int realtime = -1;  // -1: real time with --link, else as fast as it goes
  double max_time_s = 0.0;
  std::string write_map;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--scenario" && v) {
      ++i;
      const std::string name = v;
      if (name == "paper") {
        opt.scenario = hal::paper_scenario();
      } else {
        const std::string err = hal::load_scenario(name, opt.scenario);
        if (!err.empty()) {
          std::fprintf(stderr, "harmoni sim: %s\n", err.c_str());
          return 2;
        }
      }
    } else if (a == "--robot" && v) {
      ++i;
      hal::RobotLoad r = hal::load_robot_file(v);
      if (!r.ok) {
        std::fprintf(stderr, "harmoni sim: %s\n", r.error.c_str());
        return 2;
      }
      opt.robot = std::move(r.robot);
    } else if (a == "--condition" && v) {
      ++i;
      const std::string c = v;
      if (c == "haptic") {
        opt.condition = hal::SimCondition::kHaptic;
      } else if (c == "no-haptic") {
        opt.condition = hal::SimCondition::kNoHaptic;
      } else if (c == "distraction") {
        opt.condition = hal::SimCondition::kDistraction;
      } else {
        std::fprintf(stderr,
                     "harmoni sim: --condition is haptic, no-haptic or distraction, not '%s'\n", v);
        return 2;
      }
    } else if (a == "--seed" && v) {
      ++i;
      char* end = nullptr;
      errno = 0;
      opt.seed = std::strtoull(v, &end, 10);
      if (errno != 0 || *end != '\0' || *v == '-' || *v == '\0') {
        std::fprintf(stderr, "harmoni sim: --seed needs a whole number, got '%s'\n", v);
        return 2;
      }
    } else if (a == "--log" && v) {
      opt.log_path = v;
      ++i;
    } else if (a == "--trace" && v) {
      opt.trace_path = v;
      ++i;
    } else if (a == "--write-map" && v) {
      write_map = v;
      ++i;
    } else if (a == "--base-can" && v) {
      opt.base_can = v;
      ++i;
    } else if (a == "--link" && v) {
      opt.link.link = v;
      ++i;
    } else if (a == "--key" && v) {
      opt.link.key_path = v;
      ++i;
    } else if (a == "--params" && v) {
      opt.link.params_path = v;
      ++i;
    } else if (a == "--linger" && v) {
      ++i;
      if (!hal::parse_duration_s(v, opt.linger_s)) {
        std::fprintf(stderr, "harmoni sim: --linger needs seconds (0 < s <= 86400), got '%s'\n", v);
        return 2;
      }
    } else if (a == "--max-time" && v) {
      ++i;
      if (!hal::parse_run_length_s(v, max_time_s)) {
        std::fprintf(stderr,
                     "harmoni sim: --max-time needs seconds (0.001 <= s <= 86400: at least one "
                     "frame), got '%s'\n",
                     v);
        return 2;
      }
    } else if (a == "--realtime") {
      realtime = 1;
    } else if (a == "--fast") {
      realtime = 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else {
      std::fprintf(stderr, "harmoni sim: unknown or incomplete argument '%s'\n%s", a.c_str(),
                   kUsage);
      return 2;
    }
  }
  if (!write_map.empty()) {
    auto grid = std::make_unique<nav::OccupancyGrid>();
    std::string err = hal::scenario_map(opt.scenario, *grid);
    if (err.empty()) err = hal::write_ros_map(*grid, write_map);
    if (!err.empty()) {
      std::fprintf(stderr, "harmoni sim: %s\n", err.c_str());
      return 1;
    }
    std::printf("wrote %s\n", write_map.c_str());
    return 0;
  }
  if (!quiet) {
    opt.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  }
  if (opt.linger_s > 0.0 && opt.link.link.empty()) {
    std::fprintf(stderr, "harmoni sim: --linger keeps the host link answering: give --link too\n");
    return 2;
  }
  if (max_time_s > 0.0) opt.scenario.time_limit_s = max_time_s;
  opt.realtime = realtime == 1 || (realtime == -1 && !opt.link.link.empty());
  opt.say = hal::print_say("harmoni sim", json ? stderr : stdout);  // --json: stdout is JSON
  g_sim_stop = 0;
  std::signal(SIGINT, on_sim_signal);
  std::signal(SIGTERM, on_sim_signal);
  opt.stop = [] { return g_sim_stop != 0; };
  const hal::SimSummary s = hal::run_sim(opt);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!s.error.empty()) {
    std::fprintf(stderr, "harmoni sim: %s\n", s.error.c_str());
    return s.error_status;
  }
  print_summary(s, opt, json);
  if (!json && !s.link_counters.empty()) std::printf("  %s\n", s.link_counters.c_str());
  return s.completed ? 0 : 1;
}

HARMONI_CLI_COMMAND("sim", cmd_sim, "run the paper's task in simulation");

}  // namespace harmoni::cli
