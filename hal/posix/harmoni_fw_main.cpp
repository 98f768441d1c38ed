// harmoni-fw: the target binary. The firmware core on the posix HAL.
//
//   harmoni-fw --jitter-test SECONDS          wake-up latency of the 1 kHz loop
//   harmoni-fw --replay TRACE [--log FILE]    run a recorded trace, print the output hash
//   harmoni-fw --synthetic SECONDS [--log FILE] [--seed N] [--link ADDR:PORT [--key FILE]]
//              [--params FILE] [--linger SECONDS]
//                                             the executive at 1 kHz on synthetic input, with
//                                             the host link and persisted parameters
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "firmware/app/controller.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/posix/link_setup.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/worlds.hpp"

namespace {

using harmoni::hal::RtConfig;

constexpr const char* kDescription =
    "harmoni-fw: the firmware core on the posix HAL, in one of three modes:\n"
    "  harmoni-fw --jitter-test SECONDS\n"
    "  harmoni-fw --replay TRACE [--log FILE]\n"
    "  harmoni-fw --synthetic SECONDS [--seed N] [--log FILE]\n"
    "             [--link ADDR:PORT [--key FILE]] [--params FILE] [--linger S]\n";

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct SyntheticOptions {
  std::uint64_t seed = 1;
  std::string log_path;
  std::string link;
  std::string key_path;
  std::string params_path;
  double linger_s = 0.0;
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
  lo.link = {opt.link, opt.key_path, opt.params_path, {}};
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
  auto* key = app.add_option("--key", opt.key_path, "shared key for commands that change anything")
                  ->type_name("FILE");
  auto* params = app.add_option("--params", opt.params_path,
                                "load persisted parameters at start, save accepted changes")
                     ->type_name("FILE");
  auto* linger = hc::add_duration(app, "--linger", opt.linger_s,
                                  "after the run, keep answering the link for S seconds (status, "
                                  "parameters, log download); SIGINT/SIGTERM end it");
  if (const int rc = hc::parse(app, argc - 1, argv + 1); rc >= 0) return rc;

  const std::size_t modes = jitter->count() + replay_opt->count() + synth->count();
  if (modes > 1) {
    std::fprintf(stderr, "harmoni-fw: give only one of --jitter-test, --replay, --synthetic\n");
    return 2;
  }
  if (modes == 0) {
    std::fprintf(stderr,
                 "harmoni-fw: give one of --jitter-test SECONDS, --replay TRACE or --synthetic "
                 "SECONDS ('harmoni-fw --help' describes them)\n");
    return 2;
  }
  if ((link->count() + key->count() + params->count() + linger->count()) > 0 &&
      synth->count() == 0) {
    std::fprintf(stderr, "harmoni-fw: --link, --key, --params and --linger go with --synthetic\n");
    return 2;
  }
  if (seed->count() > 0 && synth->count() == 0) {
    std::fprintf(stderr,
                 "harmoni-fw: --seed goes with --synthetic (a trace brings its own input)\n");
    return 2;
  }
  if (log->count() > 0 && jitter->count() > 0) {
    std::fprintf(stderr,
                 "harmoni-fw: --jitter-test runs no controller and writes no log: drop --log\n");
    return 2;
  }
  if (replay_opt->count() > 0) return replay(trace_path, opt.log_path);
  if (jitter->count() > 0) return jitter_test(jitter_s);
  return synthetic(synthetic_s, opt);
}
