#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/core/byte_codec.hpp"
#include "firmware/core/log_reader.hpp"
#include "firmware/core/params.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/posix/log_writer.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/replay/synthetic_input.hpp"

namespace harmoni::hal {
namespace {

// The firmware's -fno-exceptions -fno-rtti stay on the core (toolchain/flags.cmake): the HAL and
// the tests that link it are built with exceptions, so host libraries that throw can be used here.
TEST(BuildFlags, HostSideCodeLinkingTheCoreKeepsExceptionsAndRtti) {
  bool caught = false;
  try {
    throw std::runtime_error("thrown beside the core");
  } catch (const std::runtime_error& e) {
    caught = std::string(e.what()) == "thrown beside the core";
  }
  EXPECT_TRUE(caught);
  const std::exception& base = std::runtime_error("x");
  EXPECT_NE(dynamic_cast<const std::runtime_error*>(&base), nullptr);
}

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::string temp_path(const char* name) {
  return std::string(::testing::TempDir()) + "harmoni_" + name;
}

struct LogSummary {
  int data = 0;
  int dropouts = 0;
  std::uint32_t lost = 0;
  core::LogStatus status = core::LogStatus::kOk;
};

LogSummary summarize(const std::vector<std::uint8_t>& bytes) {
  LogSummary s;
  core::LogReader rd(bytes.data(), bytes.size());
  core::LogHeader h;
  if (!rd.read_header(h)) {
    s.status = rd.status();
    return s;
  }
  core::LogRecordView r;
  while (rd.next(r)) {
    if (r.kind == core::RecordKind::Data) ++s.data;
    std::uint64_t first = 0;
    std::uint32_t lost = 0;
    if (core::parse_dropout(r, first, lost)) {
      ++s.dropouts;
      s.lost += lost;
    }
  }
  s.status = rd.status();
  return s;
}

TEST(LatencyStats, QuantilesOfAKnownSample) {
  LatencyStats s;
  for (int i = 1; i <= 1000; ++i) s.add(i);
  EXPECT_EQ(s.min(), 1);
  EXPECT_EQ(s.max(), 1000);
  EXPECT_EQ(s.quantile(0.5), 501);
  EXPECT_EQ(s.quantile(0.99), 990);
  EXPECT_EQ(s.quantile(1.0), 1000);
}

TEST(RtRunner, RunsTheRequestedFramesAndMeasuresEachWakeUp) {
  RtConfig cfg;
  cfg.lock_memory = false;
  std::uint64_t calls = 0;
  const RunStats st = run_periodic(cfg, 50, [&](std::uint64_t n) {
    EXPECT_EQ(n, calls);
    ++calls;
    return true;
  });
  EXPECT_EQ(st.frames, 50u);
  EXPECT_EQ(calls, 50u);
  EXPECT_EQ(st.latency.count(), 50u);
  EXPECT_GE(st.latency.min(), 0);  // never woken before the deadline
}

TEST(RtRunner, StopsWhenTheFrameCallbackSaysSo) {
  RtConfig cfg;
  cfg.lock_memory = false;
  const RunStats st = run_periodic(cfg, 1000, [](std::uint64_t n) { return n < 9; });
  EXPECT_EQ(st.frames, 10u);
}

TEST(LogFileWriter, OfflineRunWritesEveryRecordAndDecodesCleanly) {
  const std::string path = temp_path("offline.hlog");
  Trace trace;
  SyntheticInput gen(5);
  for (int i = 0; i < 2000; ++i) {
    app::CycleInput in;
    gen.next(in);
    trace.frames.push_back(in);
  }
  const ReplayResult r = replay_trace(trace, path);
  ASSERT_EQ(r.error, "");
  const LogSummary s = summarize(read_file(path));
  EXPECT_EQ(s.status, core::LogStatus::kEnd);
  EXPECT_GE(s.data, 200);  // a cycle record every 10 frames, plus events
  EXPECT_EQ(s.dropouts, 0);
  std::remove(path.c_str());
}

TEST(LogFileWriter, TheDescriptionCarriesEveryParameterOnceInRecordsThatFitABlock) {
  const std::string path = temp_path("description.hlog");
  auto ctl = std::make_unique<app::Controller>();
  LogFileWriter log;
  ASSERT_EQ(log.open(path, *ctl, 7), "");
  ASSERT_EQ(log.close(), "");
  const auto bytes = read_file(path);
  core::LogReader rd(bytes.data(), bytes.size());
  core::LogHeader h;
  ASSERT_TRUE(rd.read_header(h));
  core::LogRecordView r;
  std::vector<int> seen(core::kParamCount, 0);
  int snapshot_records = 0;
  while (rd.next(r)) {
    if (r.kind != core::RecordKind::Params) continue;
    ++snapshot_records;
    EXPECT_LE(r.body_len + core::kRecordHeaderSize, core::kMaxBlockPayload);
    core::ByteReader b(r.body, r.body_len);
    const std::size_t n = b.u16();
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint16_t id = b.u16();
      char name[256];
      ASSERT_TRUE(b.str(name, sizeof name));
      const double v = b.f64();
      ASSERT_TRUE(b.ok());
      const std::size_t at = core::param_index(id);
      ASSERT_LT(at, core::kParamCount) << id;
      EXPECT_STREQ(name, core::kParamTable[at].name);
      EXPECT_EQ(v, core::kParamTable[at].def);
      ++seen[at];
    }
  }
  EXPECT_EQ(rd.status(), core::LogStatus::kEnd);
  const std::size_t per = app::Controller::kSnapshotParamsPerRecord;
  EXPECT_EQ(snapshot_records, static_cast<int>((core::kParamCount + per - 1) / per));
  for (std::size_t i = 0; i < core::kParamCount; ++i) {
    EXPECT_EQ(seen[i], 1) << core::kParamTable[i].name;
  }
  std::remove(path.c_str());
}

TEST(LogFileWriter, FullRingDropsFramesAndMarksTheGapWithADropoutRecord) {
  const std::string path = temp_path("dropout.hlog");
  auto ctl = std::make_unique<app::Controller>();
  auto out = std::make_unique<app::CycleOutput>();
  app::CycleInput in;
  in.lra.fresh = in.fra.fresh = true;
  LogFileWriter log;
  ASSERT_EQ(log.open(path, *ctl, build_id()), "");
  // Never drained: once the ring is full, frames with records are dropped.
  const int frames = static_cast<int>(LogFileWriter::kRingChunks) * 10 + 500;
  for (int f = 0; f < frames; ++f) {
    ctl->step(in, *out);
    log.push(*out);
  }
  EXPECT_GT(log.dropped_frames(), 0u);
  const std::uint64_t dropped = log.dropped_frames();
  ASSERT_TRUE(log.drain());
  // The next frame with space carries the dropout record.
  for (int f = 0; f < 10; ++f) {
    ctl->step(in, *out);
    log.push(*out);
  }
  ASSERT_EQ(log.close(), "");
  const LogSummary s = summarize(read_file(path));
  EXPECT_EQ(s.status, core::LogStatus::kEnd);
  EXPECT_EQ(s.dropouts, 1);
  EXPECT_EQ(s.lost, dropped);
  std::remove(path.c_str());
}

TEST(LogFileWriter, ReportsAPathItCannotCreate) {
  auto ctl = std::make_unique<app::Controller>();
  LogFileWriter log;
  const std::string err = log.open("/nonexistent-dir/x.hlog", *ctl, build_id());
  EXPECT_NE(err.find("log: cannot write '/nonexistent-dir/x.hlog': No such file or directory"),
            std::string::npos)
      << err;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
  const std::string path = temp_path("atomic_ok.txt");
  ASSERT_EQ(write_file_atomically(path, "old", 3), "");
  ASSERT_EQ(write_file_atomically(path, "new contents", 12), "");
  const auto b = read_file(path);
  EXPECT_EQ(std::string(b.begin(), b.end()), "new contents");
  EXPECT_FALSE(exists(path + ".tmp"));
  std::remove(path.c_str());
}

TEST(AtomicFile, AnAbandonedWriteKeepsTheOldFileAndRemovesTheTemporary) {
  // In a directory of its own: the temporary has a unique name beside the file.
  const std::string dir = temp_path("atomic_abandoned");
  ::mkdir(dir.c_str(), 0755);
  const std::string path = dir + "/f.txt";
  ASSERT_EQ(write_file_atomically(path, "old", 3), "");
  auto entries = [&] {
    std::size_t n = 0;
    if (DIR* d = ::opendir(dir.c_str())) {
      while (const dirent* e = ::readdir(d)) n += e->d_name[0] != '.' || std::strlen(e->d_name) > 2;
      ::closedir(d);
    }
    return n;
  };
  {
    AtomicFile f;
    ASSERT_EQ(f.open(path), "");
    std::fputs("half of the new", f.file());
    EXPECT_EQ(entries(), 2u);  // the file and its temporary
  }                            // never committed: a failure half-way
  const auto b = read_file(path);
  EXPECT_EQ(std::string(b.begin(), b.end()), "old");
  EXPECT_EQ(entries(), 1u);
  std::remove(path.c_str());
  ::rmdir(dir.c_str());
}

TEST(AtomicFile, ErrorsNameTheFileAndTheCause) {
  std::string e = write_file_atomically("/nonexistent-dir/x.html", "x", 1);
  EXPECT_NE(e.find("cannot write '/nonexistent-dir/x.html'"), std::string::npos) << e;
  EXPECT_NE(e.find("No such file or directory"), std::string::npos) << e;
  // The name is a directory: refused before anything is written, the directory left alone.
  const std::string dir = temp_path("atomic_dir");
  ::mkdir(dir.c_str(), 0755);
  e = write_file_atomically(dir, "x", 1);
  EXPECT_NE(e.find("cannot write '" + dir + "': it is a directory"), std::string::npos) << e;
  EXPECT_TRUE(exists(dir));
  ::rmdir(dir.c_str());
  AtomicFile never_opened;
  EXPECT_NE(never_opened.commit().find("is not open"), std::string::npos);
}

}  // namespace
}  // namespace harmoni::hal
