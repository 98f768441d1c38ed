// harmoni-fw: the target binary. The firmware core on the posix HAL.
//
//   harmoni-fw --jitter-test SECONDS          wake-up latency of the 1 kHz loop
//   harmoni-fw --replay TRACE [--log FILE]    run a recorded trace, print the output hash
//   harmoni-fw --synthetic SECONDS [--log FILE] [--seed N] [--link ADDR:PORT [--key FILE]]
//              [--params FILE] [--linger SECONDS]
//                                             the executive at 1 kHz on synthetic input, with
//                                             the host link and persisted parameters
#include <cerrno>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "firmware/app/controller.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/posix/link_setup.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/worlds.hpp"

namespace {

using harmoni::hal::RtConfig;

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: harmoni-fw --jitter-test SECONDS\n"
               "       harmoni-fw --replay TRACE [--log FILE]\n"
               "       harmoni-fw --synthetic SECONDS [--seed N] [--log FILE]\n"
               "                  [--link ADDR:PORT [--key FILE]] [--params FILE] [--linger S]\n"
               "\n"
               "  --link ADDR:PORT  serve the host link (UDP; port 0 picks a free one)\n"
               "  --key FILE        shared key for commands that change anything\n"
               "  --params FILE     load persisted parameters at start, save accepted changes\n"
               "  --linger S        after the run, keep answering the link for S seconds\n"
               "                    (status, parameters, log download); SIGINT/SIGTERM end it\n");
}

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
  std::string mode;
  std::string mode_arg;
  std::string log_path;
  SyntheticOptions opt;
  bool synthetic_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_val = i + 1 < argc;
    if ((a == "--jitter-test" || a == "--replay" || a == "--synthetic") && has_val) {
      if (!mode.empty()) {
        std::fprintf(stderr, "harmoni-fw: give only one of --jitter-test, --replay, --synthetic\n");
        return 2;
      }
      mode = a;
      mode_arg = argv[++i];
    } else if (a == "--log" && has_val) {
      log_path = argv[++i];
    } else if (a == "--seed" && has_val) {
      char* end = nullptr;
      opt.seed = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0') {
        std::fprintf(stderr, "harmoni-fw: --seed needs a whole number, got '%s'\n", argv[i]);
        return 2;
      }
    } else if ((a == "--link" || a == "--key" || a == "--params") && has_val) {
      (a == "--link" ? opt.link : a == "--key" ? opt.key_path : opt.params_path) = argv[++i];
      synthetic_only = true;
    } else if (a == "--linger" && has_val) {
      if (!harmoni::hal::parse_duration_s(argv[++i], opt.linger_s)) {
        std::fprintf(stderr, "harmoni-fw: --linger needs seconds (0 < s <= 86400), got '%s'\n",
                     argv[i]);
        return 2;
      }
      synthetic_only = true;
    } else if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else {
      std::fprintf(stderr, "harmoni-fw: unknown or incomplete argument '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  double seconds = 0.0;
  opt.log_path = log_path;
  if (synthetic_only && mode != "--synthetic") {
    std::fprintf(stderr, "harmoni-fw: --link, --key, --params and --linger go with --synthetic\n");
    return 2;
  }
  if (mode == "--replay") return replay(mode_arg, log_path);
  if (mode == "--jitter-test" || mode == "--synthetic") {
    if (!harmoni::hal::parse_run_length_s(mode_arg.c_str(), seconds)) {
      std::fprintf(stderr,
                   "harmoni-fw: %s needs a duration in seconds (0.001 <= s <= 86400: at least "
                   "one frame), got '%s'\n",
                   mode.c_str(), mode_arg.c_str());
      return 2;
    }
    return mode == "--jitter-test" ? jitter_test(seconds) : synthetic(seconds, opt);
  }
  usage(stderr);
  return 2;
}
