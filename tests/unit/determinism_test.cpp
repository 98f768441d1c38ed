// DESIGN §3: the same input sequence gives byte-identical outputs, on x86-64 and aarch64. The
// input file and the expected hash are committed; every build (native, ASan, aarch64 under
// qemu) must reproduce both.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "hal/loop/trace_file.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/synthetic_input.hpp"

namespace harmoni {
namespace {

const std::string kTracePath =
    std::string(HARMONI_SOURCE_DIR) + "/tests/data/synthetic_seed1.trace";
const std::string kHashPath =
    std::string(HARMONI_SOURCE_DIR) + "/tests/golden/synthetic_seed1.hash";
constexpr int kTraceFrames = 6000;

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

TEST(Determinism, SameTraceTwiceGivesTheSameOutputHash) {
  hal::Trace trace;
  ASSERT_EQ(hal::load_trace(kTracePath, trace), "");
  const auto a = hal::replay_trace(trace);
  const auto b = hal::replay_trace(trace);
  EXPECT_EQ(a.frames, static_cast<std::uint64_t>(kTraceFrames));
  EXPECT_EQ(a.output_hash, b.output_hash);
  EXPECT_NE(a.output_hash, 0u);
}

TEST(Determinism, OutputHashMatchesTheCommittedGolden) {
  hal::Trace trace;
  ASSERT_EQ(hal::load_trace(kTracePath, trace), "");
  const auto r = hal::replay_trace(trace);
  EXPECT_EQ(hal::hex64(r.output_hash), read_text(kHashPath))
      << "the core's outputs changed; if intended, regenerate with toolchain/dev.sh golden";
}

TEST(Determinism, SyntheticGeneratorReproducesTheCommittedTraceBytes) {
  hal::SyntheticInput gen(1);
  hal::TraceWriter w;
  app::CycleInput in;
  for (int i = 0; i < kTraceFrames; ++i) {
    gen.next(in);
    w.append(in);
  }
  std::ifstream f(kTracePath, std::ios::binary);
  const std::vector<std::uint8_t> committed((std::istreambuf_iterator<char>(f)),
                                            std::istreambuf_iterator<char>());
  EXPECT_TRUE(hal::serialize_trace(w) == committed);
}

TEST(Determinism, ChangedInputChangesTheHash) {
  hal::Trace trace;
  ASSERT_EQ(hal::load_trace(kTracePath, trace), "");
  const auto a = hal::replay_trace(trace);
  trace.frames[100].lra.dq_radps[0] += 1e-9;
  const auto b = hal::replay_trace(trace);
  EXPECT_NE(a.output_hash, b.output_hash);
}

}  // namespace
}  // namespace harmoni
