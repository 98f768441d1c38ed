// harmoni sim: the paper's task end to end in simulation.
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hal/common/atomic_file.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/sim/runner/sim_runner.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/json_out.hpp"

namespace harmoni::cli {
namespace {

volatile std::sig_atomic_t g_sim_stop = 0;
void on_sim_signal(int) { g_sim_stop = 1; }

constexpr const char* kDescription =
    "harmoni sim: the paper's task in simulation.\n"
    "  harmoni sim [--scenario NAME|FILE] [--condition haptic|no-haptic|distraction] [--seed N]\n"
    "              [--log FILE] [--trace FILE] [--base-can IFACE] [--lidar raycast|pty]\n"
    "              [--json] [--quiet]\n"
    "              [--link ADDR:PORT [--link-public] [--key FILE]] [--params FILE] [--linger S]\n"
    "              [--realtime|--fast] [--max-time S] [--robot FILE]\n"
    "              [--ground-truth-pose] [--initial-pose-error M] [--exact-odometry]\n"
    "              [--marker rendered|geometric]\n"
    "  harmoni sim [--scenario NAME|FILE] --write-map FILE.yaml\n";

constexpr const char* kFooter =
    "NAME: paper (built in, the default); FILE: a scenario TOML file.\n"
    "With --link the run is paced at real time unless --fast is given; harmoni ctl and\n"
    "harmoni log download work against the simulator.";

void print_summary(const hal::SimSummary& s, const hal::SimOptions& o, bool json) {
  if (json) {
    Json j;
    j["completed"] = s.completed;
    j["nav_time_s"] = rounded(s.nav_time_s, 3);
    j["manip_time_s"] = rounded(s.manip_time_s, 3);
    j["dev_mae_x_m"] = rounded(s.dev_mae_x_m, 4);
    j["dev_mae_y_m"] = rounded(s.dev_mae_y_m, 4);
    j["path_dev_mae_m"] = rounded(s.path_dev_mae_m, 4);
    j["path_dev_max_m"] = rounded(s.path_dev_max_m, 4);
    j["plan_dev_mae_m"] = rounded(s.plan_dev_mae_m, 4);
    j["plan_dev_max_m"] = rounded(s.plan_dev_max_m, 4);
    j["collisions"] = s.collisions;
    j["min_obstacle_dist_m"] = rounded(s.min_obstacle_dist_m, 3);
    j["frames"] = s.frames;
    j["realtime_factor"] = rounded(s.realtime_factor, 2);
    j["worst_frame_us"] = rounded(s.worst_frame_us, 1);
    j["late_wakeups"] = s.late_wakeups;
    j["overruns"] = s.overruns;
    j["loc_err_mean_m"] = rounded(s.loc_err_mean_m, 4);
    j["loc_err_p95_m"] = rounded(s.loc_err_p95_m, 4);
    j["loc_err_max_m"] = rounded(s.loc_err_max_m, 4);
    j["loc_heading_err_mean_deg"] = rounded(s.loc_heading_err_mean_deg, 3);
    j["loc_lost"] = s.loc_lost;
    j["pose_source"] = o.ground_truth_pose ? "ground truth" : "particle filter";
    j["scenario"] = o.scenario.name;
    j["condition"] = hal::condition_name(o.condition);
    j["seed"] = o.seed;
    j["outcome"] = s.outcome;
    print_json(j);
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
  if (!s.lidar_status.empty()) std::printf("  %s\n", s.lidar_status.c_str());
  std::printf(
      "  localisation (%s)  error mean %.3f m, p95 %.3f m, max %.3f m, heading %.2f deg,"
      " lost %u\n",
      o.ground_truth_pose ? "ground truth" : "particle filter", s.loc_err_mean_m, s.loc_err_p95_m,
      s.loc_err_max_m, s.loc_heading_err_mean_deg, s.loc_lost);
  if (o.realtime || !o.base_can.empty() || o.lidar_pty) {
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
  double max_time_s = 0.0;
  std::string scenario = "paper";
  std::string robot_file;
  std::string write_map;
  CLI::App app{kDescription, "harmoni sim"};
  hal::cli::set_defaults(app);
  app.footer(kFooter);
  app.add_option("--scenario", scenario, "paper (the default) or a scenario TOML file")
      ->type_name("NAME|FILE");
  app.add_option_function<std::string>(
         "--condition",
         [&opt](const std::string& c) {
           if (c == "haptic") {
             opt.condition = hal::SimCondition::kHaptic;
           } else if (c == "no-haptic") {
             opt.condition = hal::SimCondition::kNoHaptic;
           } else if (c == "distraction") {
             opt.condition = hal::SimCondition::kDistraction;
           } else {
             throw hal::cli::BadValue("--condition is haptic, no-haptic or distraction, not '" + c +
                                      "'");
           }
         },
         "the operator's condition (default haptic)")
      ->type_name("haptic|no-haptic|distraction");
  app.add_option_function<std::string>(
         "--marker",
         [&opt](const std::string& m) {
           if (m == "rendered") {
             opt.marker = hal::MarkerSource::kRendered;
           } else if (m == "geometric") {
             opt.marker = hal::MarkerSource::kGeometric;
           } else {
             throw hal::cli::BadValue("--marker is rendered or geometric, not '" + m + "'");
           }
         },
         std::string("the marker detections: rendered camera images through the detector, or "
                     "the geometric frustum model (default ") +
             hal::marker_source_name(hal::default_marker_source()) + ")")
      ->type_name("rendered|geometric");
  app.add_option("--robot", robot_file,
                 "a robot description (TOML; default: the built-in one, written out in "
                 "hal/robot/hunter-panda.toml): mounts, sensors, footprint, steering, for the "
                 "simulated world and the firmware's geometry parameters alike")
      ->type_name("FILE");
  hal::cli::add_u64(app, "--seed", opt.seed, "the operator model's seed (default 1)");
  app.add_option("--log", opt.log_path, "write the log here")->type_name("FILE");
  app.add_option("--trace", opt.trace_path,
                 "record every cycle input, for harmoni replay TRACE --compare LOG")
      ->type_name("FILE");
  app.add_option("--write-map", write_map,
                 "write the scenario's map as a ROS map_server map (YAML + PGM), then exit")
      ->type_name("FILE.yaml");
  app.add_option("--base-can", opt.base_can,
                 "drive the Hunter (or harmoni hunter-emu --can IFACE) over SocketCAN, paced at "
                 "real time")
      ->type_name("IFACE");
  app.add_option_function<std::string>(
         "--lidar",
         [&opt](const std::string& l) {
           if (l == "raycast") {
             opt.lidar_pty = false;
           } else if (l == "pty") {
             opt.lidar_pty = true;
           } else {
             throw hal::cli::BadValue("--lidar is raycast or pty, not '" + l + "'");
           }
         },
         "raycast (the default: the ray cast handed to the core as beams) or pty (the ray cast "
         "through the YDLidar X4 emulator on a pseudo-terminal and the real driver, paced at "
         "real time)")
      ->type_name("raycast|pty");
  app.add_option("--link", opt.link.link,
                 "serve the host link as harmoni-fw does (UDP; port 0 picks a free one)")
      ->type_name("ADDR:PORT");
  app.add_flag("--link-public", opt.link.link_public,
               "confirm a --link address beyond loopback (e.g. 0.0.0.0)");
  app.add_option("--key", opt.link.key_path,
                 "the link's shared key (commands that change anything need it)")
      ->type_name("FILE");
  app.add_option("--params", opt.link.params_path,
                 "load persisted parameters at the start, save accepted changes")
      ->type_name("FILE");
  hal::cli::add_duration(app, "--linger", opt.linger_s,
                         "after the run, keep answering the link for S seconds (SIGINT/SIGTERM "
                         "end it)");
  hal::cli::add_run_length(app, "--max-time", max_time_s,
                           "stop the run after SECONDS simulated seconds (default: the "
                           "scenario's limit)");
  CLI::Option* realtime =
      app.add_flag("--realtime", "pace the loop to the wall clock (1 kHz), as on the target");
  CLI::Option* fast = app.add_flag("--fast", "as fast as it goes, even with --link");
  realtime->excludes(fast);
  app.add_flag("--ground-truth-pose", opt.ground_truth_pose,
               "feed the core the simulator's true base pose every 100 ms instead of its own "
               "particle filter (to compare against)");
  app.add_option_function<std::string>(
         "--initial-pose-error",
         [&opt](const std::string& v) {
           double m = 0.0;
           if (!hal::cli::parse_real(v, m) || m < 0.0 || m > 5.0) {
             throw hal::cli::BadValue("--initial-pose-error needs metres between 0 and 5, got '" +
                                      v + "'");
           }
           opt.initial_pose_error_m = m;
         },
         "give the core an initial pose this far to the left of the true start (a kidnapped "
         "start: the filter recovers or says it is lost)")
      ->type_name("M");
  app.add_flag_function(
      "--exact-odometry", [&opt](std::int64_t) { opt.odometry_error = false; },
      "no odometry error in the emulated Hunter (by default scale, steering bias and slip are "
      "drawn from the seed)");
  app.add_flag("--json", json, "print the summary as one JSON object");
  app.add_flag("--quiet", quiet, "no progress lines");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  // No two outputs at one path, no output over an input (by device and inode, else by path).
  {
    const std::vector<std::pair<const char*, std::string>> outs{
        {"--log", opt.log_path}, {"--trace", opt.trace_path}, {"--write-map", write_map}};
    const std::vector<std::pair<const char*, std::string>> ins{
        {"--scenario", scenario == "paper" ? std::string() : scenario},
        {"--robot", robot_file},
        {"--params", opt.link.params_path},
        {"--key", opt.link.key_path}};
    for (std::size_t i = 0; i < outs.size(); ++i) {
      auto clash = [&](const std::pair<const char*, std::string>& other) {
        if (!hal::same_file(outs[i].second, other.second)) return false;
        std::fprintf(stderr, "harmoni sim: %s and %s name the same file '%s': give another\n",
                     outs[i].first, other.first, outs[i].second.c_str());
        return true;
      };
      for (std::size_t j = i + 1; j < outs.size(); ++j) {
        if (clash(outs[j])) return 2;
      }
      for (const auto& in : ins) {
        if (clash(in)) return 2;
      }
    }
  }
  if (scenario != "paper") {
    const std::string err = hal::load_scenario(scenario, opt.scenario);
    if (!err.empty()) {
      std::fprintf(stderr, "harmoni sim: %s\n", err.c_str());
      return 2;
    }
  }
  if (!robot_file.empty()) {
    hal::RobotLoad r = hal::load_robot_file(robot_file);
    if (!r.ok) {
      std::fprintf(stderr, "harmoni sim: %s\n", r.error.c_str());
      return 2;
    }
    opt.robot = std::move(r.robot);
  }
  if (!write_map.empty()) {
    // --write-map writes the map and exits: a flag for the run would do nothing.
    for (const CLI::Option* o : app.get_options()) {
      const std::string n = o->get_name();
      if (o->count() > 0 && o->nonpositional() && n != "--write-map" && n != "--scenario") {
        std::fprintf(stderr,
                     "harmoni sim: --write-map writes the map and exits: %s does nothing "
                     "with it\n",
                     n.c_str());
        return 2;
      }
    }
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
  if (fast->count() > 0 && opt.link.link.empty()) {
    std::fprintf(stderr,
                 "harmoni sim: --fast only matters with --link (without it the run is "
                 "as fast as it goes)\n");
    return 2;
  }
  if (opt.linger_s > 0.0 && opt.link.link.empty()) {
    std::fprintf(stderr, "harmoni sim: --linger keeps the host link answering: give --link too\n");
    return 2;
  }
  if (max_time_s > 0.0) opt.scenario.time_limit_s = max_time_s;
  // Real time with --link, else as fast as it goes; --realtime and --fast say which.
  opt.realtime = realtime->count() > 0 || (fast->count() == 0 && !opt.link.link.empty());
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
