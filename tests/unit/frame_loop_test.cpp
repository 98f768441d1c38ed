// The one frame loop (hal/loop/frame_loop.hpp): what it asks of a World, what it records, when
// it stops, and that nothing is opened when the start is refused.
#include "hal/loop/frame_loop.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "hal/loop/trace_file.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/synthetic_input.hpp"
#include "hal/replay/worlds.hpp"
#include "hal/robot/robot_description.hpp"

namespace harmoni::hal {
namespace {

std::string temp_path(const std::string& name) {
  return (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) +
         "frame_loop_" + std::to_string(::getpid()) + "_" + name;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::vector<char> slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A world of `frames` seeded synthetic frames that records what the loop did with it.
class CountingWorld : public World {
 public:
  explicit CountingWorld(std::uint64_t frames, std::uint64_t finish_after = 0)
      : frames_(frames), finish_after_(finish_after) {}
  bool read(std::uint64_t frame, app::CycleInput& in) override {
    reads.push_back(frame);
    if (frame >= frames_) return false;
    gen_.next(in);
    return true;
  }
  void write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
             const app::Controller& ctl) override {
    (void)in;
    writes.push_back(frame);
    out_frames.push_back(out.frame);
    EXPECT_EQ(ctl.frame(), out.frame + 1);  // write() sees the core after its step
  }
  bool finished() const override { return finish_after_ != 0 && writes.size() >= finish_after_; }

  std::vector<std::uint64_t> reads, writes, out_frames;

 private:
  SyntheticInput gen_{11};
  std::uint64_t frames_;
  std::uint64_t finish_after_;
};

TEST(FrameLoop, AWorldWithoutMoreInputEndsTheRunBeforeAStep) {
  auto ctl = std::make_unique<app::Controller>();  // too large for the stack
  CountingWorld w(5);
  const LoopResult r = run_frames(*ctl, w, LoopOptions{});
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.frames, 5u);
  EXPECT_EQ(w.reads, (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(w.writes, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(ctl->frame(), 5u);
  EXPECT_FALSE(r.stopped);
  EXPECT_FALSE(r.world_finished);
}

TEST(FrameLoop, StopsAtMaxFramesWhenTheWorldFinishesAndWhenStopIsAsked) {
  {
    auto ctl = std::make_unique<app::Controller>();  // too large for the stack
    CountingWorld w(100);
    LoopOptions o;
    o.max_frames = 7;
    EXPECT_EQ(run_frames(*ctl, w, o).frames, 7u);
    EXPECT_EQ(w.writes.size(), 7u);
  }
  {
    auto ctl = std::make_unique<app::Controller>();  // too large for the stack
    CountingWorld w(100, /*finish_after=*/3);
    const LoopResult r = run_frames(*ctl, w, LoopOptions{});
    EXPECT_EQ(r.frames, 3u);
    EXPECT_TRUE(r.world_finished);
  }
  {
    auto ctl = std::make_unique<app::Controller>();  // too large for the stack
    CountingWorld w(100);
    LoopOptions o;
    int polls = 0;
    o.stop = [&] { return ++polls > 4; };
    const LoopResult r = run_frames(*ctl, w, o);
    EXPECT_EQ(r.frames, 4u);
    EXPECT_TRUE(r.stopped);
    EXPECT_EQ(w.reads.size(), 4u);  // the stop is seen before the world is asked
  }
}

TEST(FrameLoop, TheRecordedTraceReplaysToTheSameLogByteForByte) {
  const std::string log = temp_path("run.hlog");
  const std::string trace = temp_path("run.trace");
  const std::string replayed = temp_path("replayed.hlog");
  {
    auto ctl = std::make_unique<app::Controller>();  // too large for the stack
    CountingWorld w(600);
    LoopOptions o;
    o.log_path = log;
    o.trace_path = trace;
    const LoopResult r = run_frames(*ctl, w, o);
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.log_dropped_frames, 0u);
  }
  Trace t;
  ASSERT_EQ(load_trace(trace, t), "");
  EXPECT_EQ(t.frames.size(), 600u);
  const ReplayResult rr = replay_trace(t, replayed);
  ASSERT_TRUE(rr.error.empty()) << rr.error;
  EXPECT_EQ(rr.frames, 600u);
  const std::vector<char> a = slurp(log);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, slurp(replayed));
  std::remove(log.c_str());
  std::remove(trace.c_str());
  std::remove(replayed.c_str());
}

TEST(FrameLoop, ARefusedStartOpensNoOutput) {
  const std::string log = temp_path("refused.hlog");
  const std::string trace = temp_path("refused.trace");
  auto ctl = std::make_unique<app::Controller>();  // too large for the stack
  CountingWorld w(10);
  LoopOptions o;
  o.log_path = log;
  o.trace_path = trace;
  o.link.link = "not-an-endpoint";
  const LoopResult r = run_frames(*ctl, w, o);
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.error_status, 2);
  EXPECT_NE(r.error.find("--link"), std::string::npos) << r.error;
  EXPECT_TRUE(w.reads.empty());
  EXPECT_FALSE(exists(log));
  EXPECT_FALSE(exists(trace));
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

// A start that fails after the arguments were read (the link's port is taken, the robot file's
// geometry is refused by the firmware) leaves an existing log exactly as it was.
TEST(FrameLoop, AFailedStartLeavesAnExistingLogUntouched) {
  const std::string log = temp_path("keep.hlog");
  const std::string trace = temp_path("keep.trace");
  write_file(log, "an earlier session's log");
  write_file(trace, "an earlier session's trace");
  {
    const int taken = ::socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(taken, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(taken, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
    socklen_t len = sizeof a;
    ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&a), &len), 0);
    auto ctl = std::make_unique<app::Controller>();  // too large for the stack
    CountingWorld w(10);
    LoopOptions o;
    o.log_path = log;
    o.trace_path = trace;
    o.link.link = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
    const LoopResult r = run_frames(*ctl, w, o);
    ::close(taken);
    EXPECT_FALSE(r.started);
    EXPECT_EQ(r.error_status, 1);
    EXPECT_NE(r.error.find("cannot bind"), std::string::npos) << r.error;
    EXPECT_TRUE(w.reads.empty());
  }
  {
    RobotDescription robot = builtin_robot();
    robot.lidar.x_m = 99.0;                          // outside nav.lidar.x's range
    auto ctl = std::make_unique<app::Controller>();  // too large for the stack
    CountingWorld w(10);
    LoopOptions o;
    o.log_path = log;
    o.trace_path = trace;
    o.robot = &robot;
    const LoopResult r = run_frames(*ctl, w, o);
    EXPECT_FALSE(r.started);
    EXPECT_EQ(r.error_status, 2);
    EXPECT_NE(r.error.find("nav.lidar.x"), std::string::npos) << r.error;
  }
  const std::vector<char> kept = slurp(log);
  EXPECT_EQ(std::string(kept.begin(), kept.end()), "an earlier session's log");
  const std::vector<char> kept_trace = slurp(trace);
  EXPECT_EQ(std::string(kept_trace.begin(), kept_trace.end()), "an earlier session's trace");
  std::remove(log.c_str());
  std::remove(trace.c_str());
}

TEST(FrameLoop, ReplayWorldGivesTheCommittedGoldenHash) {
  Trace t;
  ASSERT_EQ(load_trace(std::string(HARMONI_SOURCE_DIR) + "/tests/data/synthetic_seed1.trace", t),
            "");
  auto ctl = std::make_unique<app::Controller>();  // too large for the stack
  ReplayWorld w(t);
  const LoopResult r = run_frames(*ctl, w, LoopOptions{});
  EXPECT_EQ(r.frames, t.frames.size());
  std::ifstream g(std::string(HARMONI_SOURCE_DIR) + "/tests/golden/synthetic_seed1.hash");
  std::string golden;
  g >> golden;
  EXPECT_EQ(hex64(w.output_hash()), golden);
}

TEST(FrameLoop, RealTimePacingSamplesEveryWakeUpAndLogsThroughItsThread) {
#if defined(HARMONI_UNDER_QEMU_USER)
  GTEST_SKIP() << "qemu-user 7.2 hangs when an aarch64 guest creates a thread";
#endif
  const std::string log = temp_path("rt.hlog");
  auto ctl = std::make_unique<app::Controller>();  // too large for the stack
  SyntheticWorld w(3);
  LoopOptions o;
  o.pacing = Pacing::kRealTime;
  o.fifo = false;
  o.max_frames = 50;
  o.log_path = log;
  const LoopResult r = run_frames(*ctl, w, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.frames, 50u);
  EXPECT_EQ(r.latency.count(), 50u);
  // The executive's timing hook is set in real time: the control task's run time is measured.
  EXPECT_EQ(ctl->executive().stats(0).runs, 50u);
  EXPECT_GT(ctl->executive().stats(0).max_ns, 0u);
  EXPECT_GT(slurp(log).size(), 100u);
  std::remove(log.c_str());
}

TEST(FrameLoop, RunLengthsShorterThanOneFrameAreRefused) {
  double s = 0.0;
  EXPECT_FALSE(parse_run_length_s("0.0005", s));
  EXPECT_FALSE(parse_run_length_s("1e-9", s));
  EXPECT_FALSE(parse_run_length_s("0", s));
  EXPECT_TRUE(parse_run_length_s("0.001", s));
  EXPECT_DOUBLE_EQ(s, 0.001);
  EXPECT_TRUE(parse_duration_s("0.0005", s));  // a linger may be shorter than a frame
}

}  // namespace
}  // namespace harmoni::hal
