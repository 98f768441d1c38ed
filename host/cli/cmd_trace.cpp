// harmoni trace synth --frames N [--seed S] -o FILE: a synthetic input trace for the executive.
#include <cstdio>
#include <memory>
#include <string>

#include "hal/loop/trace_file.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/replay/synthetic_input.hpp"
#include "host/cli/commands.hpp"

namespace harmoni::cli {
int cmd_trace(int argc, char** argv) {
  std::uint64_t frames = 0;
  std::uint64_t seed = 1;
  std::string out_path;
  std::string what;
  CLI::App app{
      "harmoni trace: make a synthetic input trace.\n"
      "  harmoni trace synth --frames N [--seed S] -o FILE\n",
      "harmoni trace"};
  hal::cli::set_defaults(app);
  CLI::Option* synth = app.add_option("what", what, "synth")->type_name("synth");
  app.add_option_function<std::string>(
         "--frames",
         [&frames](const std::string& v) {
           if (!hal::cli::parse_u64(v, frames) || frames == 0 || frames > 10000000) {
             throw hal::cli::BadValue("--frames needs a count from 1 to 10000000, got '" + v + "'");
           }
         },
         "how many frames (1..10000000)")
      ->type_name("N");
  hal::cli::add_u64(app, "--seed", seed, "the synthetic input's seed (default 1)");
  app.add_option("-o", out_path, "write the trace here")->type_name("FILE");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (synth->count() == 0 || what != "synth") {
    std::fprintf(stderr, "harmoni trace: %s\n",
                 what.empty() ? "give synth ('harmoni trace --help')"
                              : ("unknown subcommand '" + what + "' (synth)").c_str());
    return 2;
  }
  if (frames == 0 || out_path.empty()) {
    std::fprintf(stderr, "harmoni trace: --frames and -o are required\n");
    return 2;
  }
  hal::SyntheticInput gen(seed);
  hal::TraceWriter w;
  auto in = std::make_unique<app::CycleInput>();
  for (std::uint64_t f = 0; f < frames; ++f) {
    gen.next(*in);
    w.append(*in);
  }
  const std::string err = w.save(out_path);
  if (!err.empty()) {
    std::fprintf(stderr, "harmoni trace: %s\n", err.c_str());
    return 1;
  }
  std::printf("wrote %zu frames to %s\n", w.frames(), out_path.c_str());
  return 0;
}

HARMONI_CLI_COMMAND("trace", cmd_trace, "make a synthetic input trace");

}  // namespace harmoni::cli
