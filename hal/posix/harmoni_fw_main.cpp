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
#include "hal/posix/link_setup.hpp"
#include "hal/posix/log_writer.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/synthetic_input.hpp"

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
  RtConfig cfg;
  auto ctl = std::make_unique<harmoni::app::Controller>();
  auto in = std::make_unique<harmoni::app::CycleInput>();
  auto out = std::make_unique<harmoni::app::CycleOutput>();
  harmoni::hal::SyntheticInput gen(opt.seed, /*param_commits=*/false);
  harmoni::hal::MonotonicClock clock;
  ctl->executive().set_timing_hook(&clock);

  const harmoni::hal::LinkSay say = harmoni::hal::print_say("harmoni-fw", stdout);
  harmoni::hal::TargetLink link;
  std::string err = link.load({opt.link, opt.key_path, opt.params_path, opt.log_path}, say);
  if (!err.empty()) {
    std::fprintf(stderr, "harmoni-fw: %s\n", err.c_str());
    return 2;
  }
  err = link.apply_params(*ctl, *in, *out, nullptr, say);
  if (!err.empty()) {
    std::fprintf(stderr, "harmoni-fw: %s\n", err.c_str());
    return 1;
  }

  harmoni::hal::LogFileWriter log;
  if (!opt.log_path.empty()) {
    err = log.open(opt.log_path, *ctl, harmoni::hal::build_id());
    if (!err.empty()) {
      std::fprintf(stderr, "harmoni-fw: %s\n", err.c_str());
      return 1;
    }
    log.start_thread();
  }
  err = link.open(*ctl, say);
  if (!err.empty()) {
    std::fprintf(stderr, "harmoni-fw: %s\n", err.c_str());
    return 1;
  }
  harmoni::hal::HostLinkServer* server = link.server();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  print_setup(harmoni::hal::setup_realtime(cfg));
  const auto frames = static_cast<std::uint64_t>(seconds * 1000.0);
  std::uint64_t prev_ns = 0;
  std::uint64_t late_wakeups = 0;
  const auto st = harmoni::hal::run_periodic(cfg, frames, [&](std::uint64_t) {
    if (g_stop != 0) return false;
    // A wake-up more than two periods after the previous one missed a deadline (telemetry).
    const std::uint64_t now = clock.now_ns();
    if (prev_ns != 0 && now - prev_ns > 2 * static_cast<std::uint64_t>(cfg.period_ns)) {
      ++late_wakeups;
    }
    prev_ns = now;
    gen.next(*in);
    if (server) server->frame_input(*in);
    ctl->step(*in, *out);
    log.push(*out);
    if (server) server->frame_output(*out, *ctl, {log.dropped_frames(), late_wakeups, nullptr});
    return true;
  });
  const std::string close_err = log.close();
  link.finish(opt.linger_s, [] { return g_stop != 0; });
  print_latency(st);
  const auto& ex = ctl->executive();
  for (std::size_t i = 0; i < ex.task_count(); ++i) {
    std::printf("task %-8s runs %" PRIu64 "  max %.1f us  overruns %" PRIu64 "\n", ex.task(i).name,
                ex.stats(i).runs, static_cast<double>(ex.stats(i).max_ns) / 1e3,
                ex.stats(i).overruns);
  }
  std::printf("faults 0x%08x  log dropped frames %" PRIu64 "  late wake-ups %" PRIu64 "\n",
              out->telemetry.fault_flags, log.dropped_frames(), late_wakeups);
  if (server) std::printf("%s\n", link.counters_line().c_str());
  if (!close_err.empty()) {
    std::fprintf(stderr, "harmoni-fw: %s\n", close_err.c_str());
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
    if (!harmoni::hal::parse_duration_s(mode_arg.c_str(), seconds)) {
      std::fprintf(stderr,
                   "harmoni-fw: %s needs a duration in seconds (0 < s <= 86400), got '%s'\n",
                   mode.c_str(), mode_arg.c_str());
      return 2;
    }
    return mode == "--jitter-test" ? jitter_test(seconds) : synthetic(seconds, opt);
  }
  usage(stderr);
  return 2;
}
