// harmoni-fw: the target binary. The firmware core on the posix HAL.
//
//   harmoni-fw --jitter-test SECONDS          wake-up latency of the 1 kHz loop
//   harmoni-fw --replay TRACE [--log FILE]    run a recorded trace, print the output hash
//   harmoni-fw --synthetic SECONDS [--log FILE] [--seed N] [--link ADDR:PORT [--key FILE]]
//              [--params FILE] [--linger SECONDS]
//                                             the executive at 1 kHz on synthetic input, with
//                                             the host link and persisted parameters
//   harmoni-fw --check FILE                   is this PC ready for the robot in FILE?
//   harmoni-fw --robot FILE [--scenario NAME|FILE] [--log FILE] [--trace FILE] [--max-time S]
//              [--link ADDR:PORT [--key FILE]] [--params FILE] [--linger S] [--enforce-rt]
//                                             the paper's task on the robot
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "firmware/app/controller.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/posix/link_setup.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/worlds.hpp"
#include "hal/robot/robot_description.hpp"
#include "hal/target/bringup_check.hpp"
#include "hal/target/robot_run.hpp"

namespace {

using harmoni::hal::RtConfig;

constexpr const char* kDescription =
    "harmoni-fw: the firmware core on the posix HAL, in one of three modes:\n"
    "  harmoni-fw --jitter-test SECONDS\n"
    "  harmoni-fw --replay TRACE [--log FILE]\n"
    "  harmoni-fw --synthetic SECONDS [--seed N] [--log FILE]\n"
    "             [--link ADDR:PORT [--link-public] [--key FILE]] [--params FILE] [--linger S]\n"
    "  harmoni-fw --check FILE\n"
    "  harmoni-fw --robot FILE [--scenario NAME|FILE] [--seed N] [--log FILE] [--trace FILE]\n"
    "             [--max-time S] [--link ADDR:PORT [--link-public] [--key FILE]] [--params FILE]\n"
    "             [--linger S] [--enforce-rt]\n";

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct SyntheticOptions {
  std::uint64_t seed = 1;
  std::string log_path;
  std::string link;
  std::string key_path;
  std::string params_path;
  double linger_s = 0.0;
  bool link_public = false;
};

void print_setup(const harmoni::hal::RtSetup& s) {
  for (const auto& w : s.warnings) std::fprintf(stderr, "harmoni-fw: warning: %s\n", w.c_str());
}

void print_latency(const harmoni::hal::RunStats& st) {
  const auto& l = st.latency;
  std::printf("frames %" PRIu64 "  overruns %" PRIu64 "\n", st.frames, st.overruns);
  std::printf("wake-up latency us: min %.1f  p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f\n",
              static_cast<double>(l.min()) / 1e3, static_cast<double>(l.quantile(0.5)) / 1e3,
              static_cast<double>(l.quantile(0.99)) / 1e3,
              static_cast<double>(l.quantile(0.999)) / 1e3, static_cast<double>(l.max()) / 1e3);
}

int jitter_test(double seconds) {
  RtConfig cfg;
  print_setup(harmoni::hal::setup_realtime(cfg));
  const auto frames = static_cast<std::uint64_t>(seconds * 1000.0);
  const auto st = harmoni::hal::run_periodic(cfg, frames, [](std::uint64_t) { return true; });
  print_latency(st);
  return 0;
}

int replay(const std::string& trace_path, const std::string& log_path) {
  if (harmoni::hal::same_file(log_path, trace_path)) {
    std::fprintf(stderr, "harmoni-fw: --log '%s' is the trace being replayed: give another file\n",
                 log_path.c_str());
    return 2;
  }
  harmoni::hal::Trace trace;
  const std::string err = harmoni::hal::load_trace(trace_path, trace);
  if (!err.empty()) {
    std::fprintf(stderr, "harmoni-fw: %s\n", err.c_str());
    return 2;
  }
  const auto r = harmoni::hal::replay_trace(trace, log_path);
  if (!r.error.empty()) {
    std::fprintf(stderr, "harmoni-fw: %s\n", r.error.c_str());
    return 1;
  }
  std::printf("frames %" PRIu64 "  output_hash %s\n", r.frames,
              harmoni::hal::hex64(r.output_hash).c_str());
  return 0;
}

int synthetic(double seconds, const SyntheticOptions& opt) {
  auto ctl = std::make_unique<harmoni::app::Controller>();
  harmoni::hal::SyntheticWorld world(opt.seed);
  harmoni::hal::LoopOptions lo;
  lo.pacing = harmoni::hal::Pacing::kRealTime;
  lo.max_frames = static_cast<std::uint64_t>(seconds * 1000.0);
  lo.log_path = opt.log_path;
  lo.link = {opt.link, opt.key_path, opt.params_path, {}, opt.link_public};
  lo.say = harmoni::hal::print_say("harmoni-fw", stdout);
  lo.linger_s = opt.linger_s;
  lo.stop = [] { return g_stop != 0; };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const harmoni::hal::LoopResult r = harmoni::hal::run_frames(*ctl, world, lo);
  if (!r.started) {
    std::fprintf(stderr, "harmoni-fw: %s\n", r.error.c_str());
    return r.error_status;
  }
  harmoni::hal::RunStats st;
  st.frames = r.frames;
  st.overruns = r.missed_deadlines;
  st.latency = r.latency;
  print_latency(st);
  const auto& ex = ctl->executive();
  for (std::size_t i = 0; i < ex.task_count(); ++i) {
    std::printf("task %-8s runs %" PRIu64 "  max %.1f us  overruns %" PRIu64 "\n", ex.task(i).name,
                ex.stats(i).runs, static_cast<double>(ex.stats(i).max_ns) / 1e3,
                ex.stats(i).overruns);
  }
  std::printf("faults 0x%08x  log dropped frames %" PRIu64 "  late wake-ups %" PRIu64 "\n",
              world.fault_flags(), r.log_dropped_frames, r.late_wakeups);
  if (!r.link_counters.empty()) std::printf("%s\n", r.link_counters.c_str());
  if (!r.error.empty()) {
    std::fprintf(stderr, "harmoni-fw: %s\n", r.error.c_str());
    return 1;
  }
  return 0;
}

// One line per check; exit 1 when one fails, 2 when the robot file is bad.
int check(const std::string& robot_path) {
  const harmoni::hal::RobotLoad r = harmoni::hal::load_robot_file(robot_path);
  if (!r.ok) {
    std::fprintf(stderr, "harmoni-fw: %s\n", r.error.c_str());
    return 2;
  }
  const auto lines = harmoni::hal::run_bringup_check(r.robot, {});
  for (const auto& l : lines) std::printf("%s\n", harmoni::hal::format_check_line(l).c_str());
  return harmoni::hal::check_exit_status(lines);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "harmoni-fw"};
  harmoni::hal::cli::set_defaults(app);
  namespace hc = harmoni::hal::cli;
  double jitter_s = 0.0;
  double synthetic_s = 0.0;
  std::string trace_path;
  SyntheticOptions opt;
  auto* jitter = hc::add_run_length(app, "--jitter-test", jitter_s,
                                    "wake-up latency of the 1 kHz loop for SECONDS: min, p50, "
                                    "p99, p99.9, max and the overrun count");
  auto* replay_opt = app.add_option("--replay", trace_path,
                                    "run a recorded input trace, print the chained output hash")
                         ->type_name("TRACE");
  auto* synth = hc::add_run_length(app, "--synthetic", synthetic_s,
                                   "the executive at 1 kHz on synthetic input for SECONDS");
  auto* seed = hc::add_u64(app, "--seed", opt.seed, "the synthetic input's seed (default 1)");
  auto* log = app.add_option("--log", opt.log_path, "write the log here")->type_name("FILE");
  auto* link =
      app.add_option("--link", opt.link, "serve the host link (UDP; port 0 picks a free one)")
          ->type_name("ADDR:PORT");
  auto* link_public = app.add_flag("--link-public", opt.link_public,
                                   "confirm a --link address beyond loopback (e.g. 0.0.0.0)");
  auto* key = app.add_option("--key", opt.key_path, "shared key for commands that change anything")
                  ->type_name("FILE");
  auto* params = app.add_option("--params", opt.params_path,
                                "load persisted parameters at start, save accepted changes")
                     ->type_name("FILE");
  auto* linger = hc::add_duration(app, "--linger", opt.linger_s,
                                  "after the run, keep answering the link for S seconds (status, "
                                  "parameters, log download); SIGINT/SIGTERM end it");
  std::string check_path;
  auto* check_opt = app.add_option("--check", check_path,
                                   "check this PC against the robot file: RT kernel, scheduling, "
                                   "CAN and the Hunter, FCI, devices; one line each")
                        ->type_name("FILE");
  harmoni::hal::RobotRunOptions ro;
  auto* robot_opt = app.add_option("--robot", ro.robot_path,
                                   "run the paper's task on the robot this robot file describes: "
                                   "both Pandas over FCI, the Hand, the Hunter over CAN")
                        ->type_name("FILE");
  auto* scenario_opt =
      app.add_option("--scenario", ro.scenario,
                     "with --robot: the room (its map and the object): paper (the default) or a "
                     "scenario TOML file")
          ->type_name("NAME|FILE");
  auto* trace_opt = app.add_option("--trace", ro.trace_path,
                                   "with --robot: record every cycle input, for harmoni replay")
                        ->type_name("FILE");
  auto* max_time = hc::add_run_length(app, "--max-time", ro.max_time_s,
                                      "with --robot: end the run after S seconds");
  auto* enforce_rt = app.add_flag("--enforce-rt", ro.enforce_rt,
                                  "with --robot: libfranka's RealtimeConfig::kEnforce (refuse to "
                                  "run the arms without PREEMPT_RT and SCHED_FIFO)");
  if (const int rc = hc::parse(app, argc - 1, argv + 1); rc >= 0) return rc;

  const std::size_t modes = jitter->count() + replay_opt->count() + synth->count() +
                            check_opt->count() + robot_opt->count();
  if (modes > 1) {
    std::fprintf(stderr,
                 "harmoni-fw: give only one of --jitter-test, --replay, --synthetic, "
                 "--check, --robot\n");
    return 2;
  }
  if (modes == 0) {
    std::fprintf(stderr,
                 "harmoni-fw: give one of --jitter-test SECONDS, --replay TRACE, --synthetic "
                 "SECONDS, --check FILE or --robot FILE ('harmoni-fw --help' describes them)\n");
    return 2;
  }
  if (check_opt->count() > 0) {
    if (app.count("--log") + app.count("--seed") + link->count() + link_public->count() +
            key->count() + params->count() + linger->count() + scenario_opt->count() +
            trace_opt->count() + max_time->count() + enforce_rt->count() >
        0) {
      std::fprintf(stderr, "harmoni-fw: --check FILE takes no other flag\n");
      return 2;
    }
    return harmoni::hal::check_stdout_at_exit("harmoni-fw", check(check_path));
  }
  if ((link->count() + link_public->count() + key->count() + params->count() + linger->count()) >
          0 &&
      synth->count() + robot_opt->count() == 0) {
    std::fprintf(stderr,
                 "harmoni-fw: --link, --link-public, --key, --params and --linger go with "
                 "--synthetic or --robot\n");
    return 2;
  }
  if (seed->count() > 0 && synth->count() + robot_opt->count() == 0) {
    std::fprintf(stderr,
                 "harmoni-fw: --seed goes with --synthetic or --robot (a trace brings its "
                 "own input)\n");
    return 2;
  }
  if (log->count() > 0 && jitter->count() > 0) {
    std::fprintf(stderr,
                 "harmoni-fw: --jitter-test runs no controller and writes no log: drop --log\n");
    return 2;
  }
  if ((scenario_opt->count() + trace_opt->count() + max_time->count() + enforce_rt->count()) > 0 &&
      robot_opt->count() == 0) {
    std::fprintf(stderr,
                 "harmoni-fw: --scenario, --trace, --max-time and --enforce-rt go with --robot\n");
    return 2;
  }
  if (robot_opt->count() > 0) {
    ro.seed = opt.seed;
    ro.log_path = opt.log_path;
    ro.link = {opt.link, opt.key_path, opt.params_path, {}, opt.link_public};
    ro.linger_s = opt.linger_s;
    ro.stop = [] { return g_stop != 0; };
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    return harmoni::hal::check_stdout_at_exit("harmoni-fw",
                                              harmoni::hal::run_robot(ro, stdout, stderr));
  }
  const int rc = replay_opt->count() > 0 ? replay(trace_path, opt.log_path)
                 : jitter->count() > 0   ? jitter_test(jitter_s)
                                         : synthetic(synthetic_s, opt);
  return harmoni::hal::check_stdout_at_exit("harmoni-fw", rc);
}
