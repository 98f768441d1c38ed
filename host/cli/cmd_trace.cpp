// harmoni trace synth --frames N [--seed S] -o FILE: a synthetic input trace for the executive.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "hal/replay/synthetic_input.hpp"
#include "hal/loop/trace_file.hpp"
#include "host/cli/commands.hpp"

namespace harmoni::cli {
namespace {

bool parse_u64(const char* s, std::uint64_t& out) {
  if (s == nullptr || *s == '\0' || *s == '-') return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtoull(s, &end, 10);
  return errno == 0 && *end == '\0';
}

}  // namespace

int cmd_trace(int argc, char** argv) {
  const char* usage = "usage: harmoni trace synth --frames N [--seed S] -o FILE\n";
  if (argc < 1 || std::strcmp(argv[0], "synth") != 0) {
    std::fprintf(stderr, "%s", usage);
    return 2;
  }
  std::uint64_t frames = 0;
  std::uint64_t seed = 1;
  std::string out_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--frames" && v) {
      if (!parse_u64(v, frames) || frames == 0 || frames > 10000000) {
        std::fprintf(stderr, "harmoni trace: --frames needs a count from 1 to 10000000, got '%s'\n",
                     v);
        return 2;
      }
      ++i;
    } else if (a == "--seed" && v) {
      if (!parse_u64(v, seed)) {
        std::fprintf(stderr, "harmoni trace: --seed needs a whole number, got '%s'\n", v);
        return 2;
      }
      ++i;
    } else if (a == "-o" && v) {
      out_path = v;
      ++i;
    } else {
      std::fprintf(stderr, "harmoni trace: unknown or incomplete argument '%s'\n%s", a.c_str(),
                   usage);
      return 2;
    }
  }
  if (frames == 0 || out_path.empty()) {
    std::fprintf(stderr, "harmoni trace: --frames and -o are required\n%s", usage);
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
