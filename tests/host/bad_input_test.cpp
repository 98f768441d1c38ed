// Bad input on files and outputs (issue 18, part 1), through the real binaries: names from a log
// never become paths, outputs never replace a device or follow a planted link, a directory, FIFO
// or device as an input gets a sentence and exit status 2 in every command, declared sizes are
// checked before anything is allocated, two names for one file are refused, a log cut at a
// block boundary is not complete, --json survives a hostile scenario name, and a failed write to
// stdout or to -o is never exit status 0.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/core/crc32.hpp"
#include "firmware/core/log_format.hpp"
#include "firmware/nav/nav_types.hpp"
#include "hal/loop/trace_file.hpp"
#include "tests/host/e2e_util.hpp"

namespace harmoni::e2e {
namespace {

// The address-space cap that proves nothing huge is allocated; ASan reserves terabytes of shadow
// memory at start and cannot run under it, so the sanitised build runs without the cap (the
// refusal's message is still checked).
#if defined(HARMONI_SANITIZED)
constexpr const char* kMemLimit = "";
#else
constexpr const char* kMemLimit = "ulimit -v 1000000; ";
#endif

const std::string kTrace = std::string(HARMONI_SOURCE_DIR) + "/tests/data/synthetic_seed1.trace";

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

bool exists(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = temp_dir() + "/" + name;
  ::mkdir(d.c_str(), 0755);
  return d;
}

// A log built record by record: formats, data, and (unless told not to) the end record.
class LogBuilder {
 public:
  LogBuilder() : file_(core::kLogHeaderSize) {
    core::encode_log_header(1, file_.data(), file_.size());
  }
  core::LogRecordWriter& w() {
    if (w_.size() + 256 > sizeof payload_) flush();
    return w_;
  }
  void flush() {
    if (w_.size() == 0) return;
    std::uint8_t blk[core::kMaxBlockPayload + core::kBlockOverhead];
    const std::size_t n = core::encode_block(seq_++, payload_, w_.size(), blk, sizeof blk);
    file_.insert(file_.end(), blk, blk + n);
    w_ = core::LogRecordWriter(payload_, sizeof payload_);
  }
  std::string save(const std::string& name, bool end = true) {
    if (end) {
      EXPECT_TRUE(w().write_end());
    }
    flush();
    const std::string p = temp_dir() + "/" + name;
    write_bytes(p, file_);
    return p;
  }

 private:
  std::vector<std::uint8_t> file_;
  std::uint8_t payload_[core::kMaxBlockPayload];
  core::LogRecordWriter w_{payload_, sizeof payload_};
  std::uint32_t seq_ = 0;
};

constexpr core::FieldDesc kValue[] = {{"value", "m", core::FieldType::F64}};

std::string one_format_log(const std::string& file, const char* format_name) {
  LogBuilder b;
  const core::LogFormat f{3, format_name, kValue, 1};
  EXPECT_TRUE(b.w().write_format(f));
  b.w().begin_data(f, 5);
  b.w().f64(1.5);
  EXPECT_TRUE(b.w().end());
  return b.save(file);
}

// A replay log of the committed trace (written once per test process).
std::string good_log() {
  static const std::string p = [] {
    const std::string out = temp_dir() + "/bad_input_good.hlog";
    const auto r = run_cli("replay " + kTrace + " --out " + out);
    EXPECT_EQ(r.rc, 0) << r.out;
    return out;
  }();
  return p;
}

TEST(LogCsvNames, AFormatNamedDotDotSlashPwnedWritesNothingOutsideTheOutputDirectory) {
  const std::string root = fresh_dir("traversal");
  const std::string out = root + "/a/b";
  ::mkdir((root + "/a").c_str(), 0755);
  const std::string log = one_format_log("traversal.hlog", "../../pwned");
  const auto r = run_cli("log csv " + log + " -o " + out);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_FALSE(exists(root + "/pwned.csv"));
  EXPECT_FALSE(exists(root + "/a/pwned.csv"));
  // The name is data: its bytes other than letters, digits, '_' and '-' became '_'.
  EXPECT_EQ(read_text(out + "/______pwned.csv"), "frame,t_s,value_m\n5,0.005,1.5\n");
}

TEST(LogCsvNames, TwoFormatsThatMakeOneFileNameAreRefusedBeforeAnythingIsWritten) {
  LogBuilder b;
  const core::LogFormat f1{3, "a/b", kValue, 1};
  const core::LogFormat f2{4, "a_b", kValue, 1};
  EXPECT_TRUE(b.w().write_format(f1));
  EXPECT_TRUE(b.w().write_format(f2));
  const std::string log = b.save("collide.hlog");
  const std::string out = temp_dir() + "/collide_csv";
  const auto r = run_cli("log csv " + log + " -o " + out);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("would be written to a_b.csv"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(out + "/a_b.csv"));
  EXPECT_FALSE(exists(out + "/params.csv"));
  // A format named like the parameter snapshot's file is refused too.
  const auto r2 = run_cli("log csv " + one_format_log("params.hlog", "params") + " -o " + out);
  EXPECT_EQ(r2.rc, 1);
  EXPECT_NE(r2.out.find("the parameter snapshot"), std::string::npos) << r2.out;
}

TEST(Outputs, DevNullStaysACharacterDeviceForEveryOutput) {
  const std::string trace = temp_dir() + "/devnull.trace";
  ASSERT_EQ(run_cli("trace synth --frames 50 -o " + trace).rc, 0);
  for (const std::string& cmd : std::vector<std::string>{
           "log report " + good_log() + " -o /dev/null",
           std::string("trace synth --frames 10 -o /dev/null"),
           "replay " + trace + " --out /dev/null", "sim --quiet --max-time 0.05 --log /dev/null",
           "sim --quiet --max-time 0.05 --trace /dev/null"}) {
    const auto r = run_cli(cmd);
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << cmd << ": " << r.out;
  }
  const auto r = run_cli("log report " + good_log() + " -o /dev/null");
  EXPECT_EQ(r.rc, 0) << r.out;
}

TEST(Outputs, ASymlinkIsWrittenThroughToItsTargetAndADanglingOneIsRefused) {
  const std::string d = fresh_dir("links");
  write_text(d + "/target.html", "old");
  ASSERT_EQ(::symlink((d + "/target.html").c_str(), (d + "/link.html").c_str()), 0);
  auto r = run_cli("log report " + good_log() + " -o " + d + "/link.html");
  ASSERT_EQ(r.rc, 0) << r.out;
  struct stat st {};
  ASSERT_EQ(::lstat((d + "/link.html").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));  // still a link
  EXPECT_NE(read_text(d + "/target.html").find("<!DOCTYPE html>"), std::string::npos);
  ASSERT_EQ(::symlink((d + "/nowhere").c_str(), (d + "/dangling").c_str()), 0);
  r = run_cli("trace synth --frames 10 -o " + d + "/dangling");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("symbolic link to nothing"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(d + "/nowhere"));
  r = run_cli("trace synth --frames 10 -o " + d);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("is a directory"), std::string::npos) << r.out;
}

TEST(Outputs, AFullDiskAsTheOutputIsAFailureInEveryCommand) {
  for (const std::string& cmd :
       std::vector<std::string>{"log report " + good_log() + " -o /dev/full",
                                std::string("trace synth --frames 10 -o /dev/full"),
                                "replay " + kTrace + " --out /dev/full",
                                "sim --quiet --max-time 0.05 --log /dev/full"}) {
    const auto r = run_cli(cmd);
    EXPECT_NE(r.rc, 0) << cmd << ": " << r.out;
    EXPECT_NE(r.rc, -1) << cmd;
    EXPECT_NE(r.out.find("'/dev/full'"), std::string::npos) << cmd << ": " << r.out;
  }
}

TEST(Stdout, AFullStdoutIsExitStatusOneNotZero) {
  for (const std::string& args :
       std::vector<std::string>{"log info " + good_log(), std::string("params --json"),
                                "replay " + kTrace + " --json"}) {
    const auto r =
        run_shell(std::string("timeout 30 ") + HARMONI_CLI_BIN + " " + args + " 2>&1 >/dev/full");
    EXPECT_EQ(r.rc, 1) << args << ": " << r.out;
    EXPECT_NE(r.out.find("harmoni: writing to standard output failed: "), std::string::npos)
        << args << ": " << r.out;
  }
  const auto fw = run_shell(std::string("timeout 30 ") + HARMONI_FW_BIN + " --replay " + kTrace +
                            " 2>&1 >/dev/full");
  EXPECT_EQ(fw.rc, 1) << fw.out;
  EXPECT_NE(fw.out.find("harmoni-fw: writing to standard output failed"), std::string::npos)
      << fw.out;
}

TEST(Inputs, ADirectoryFifoOrDevZeroIsRefusedWithExitTwoInEveryCommand) {
  const std::string dir = fresh_dir("input_dir");
  const std::string fifo = temp_dir() + "/input.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const std::string& bad : std::vector<std::string>{dir, fifo, std::string("/dev/zero")}) {
    for (const std::string& cmd : std::vector<std::string>{
             "log info " + bad, "log csv " + bad + " -o " + temp_dir() + "/x_csv",
             "log report " + bad + " -o " + temp_dir() + "/x.html", "replay " + bad,
             "replay " + kTrace + " --compare " + bad, "sim --quiet --scenario " + bad,
             "sim --quiet --max-time 0.05 --params " + bad, "sim --quiet --robot " + bad}) {
      const auto r = run_cli(cmd);  // timeout 30: a hang would be rc 124
      EXPECT_EQ(r.rc, 2) << cmd << ": " << r.out;
      EXPECT_NE(r.out.find("not a regular file"), std::string::npos) << cmd << ": " << r.out;
    }
    const auto fw =
        run_shell(std::string("timeout 30 ") + HARMONI_FW_BIN + " --replay " + bad + " 2>&1");
    EXPECT_EQ(fw.rc, 2) << fw.out;
    EXPECT_NE(fw.out.find("not a regular file"), std::string::npos) << fw.out;
  }
}

TEST(Inputs, CtlParamDiffAndLoadRefuseADirectoryFifoOrDevZero) {
  Target fw(TargetKind::kFirmware);
  ASSERT_TRUE(fw.start(20, "")) << fw.output();
  const std::string dir = fresh_dir("ctl_dir");
  const std::string fifo = temp_dir() + "/ctl.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const std::string& bad : std::vector<std::string>{dir, fifo, "/dev/zero"}) {
    for (const char* sub : {"param diff ", "param load "}) {
      const auto r = run_cli("ctl " + fw.link() + " " + sub + bad);
      EXPECT_EQ(r.rc, 2) << sub << bad << ": " << r.out;
      EXPECT_NE(r.out.find("not a regular file"), std::string::npos) << sub << bad << ": " << r.out;
    }
  }
  fw.stop();
}

TEST(Inputs, CompareWithADirectoryLeavesNoTemporaryBehind) {
  const std::string tmp = fresh_dir("compare_tmp");
  const std::string dir = fresh_dir("compare_dir");
  const auto r = run_shell("TMPDIR=" + tmp + " timeout 30 " + HARMONI_CLI_BIN + " replay " +
                           kTrace + " --compare " + dir + " 2>&1; ls -A " + tmp);
  EXPECT_EQ(r.out.find("harmoni_replay_"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is a directory"), std::string::npos) << r.out;
  // And a compare that runs removes its temporary too.
  const auto ok = run_shell("TMPDIR=" + tmp + " timeout 30 " + HARMONI_CLI_BIN + " replay " +
                            kTrace + " --compare " + good_log() + " 2>&1; ls -A " + tmp);
  EXPECT_NE(ok.out.find("identical"), std::string::npos) << ok.out;
  EXPECT_EQ(ok.out.find("harmoni_replay_"), std::string::npos) << ok.out;
}

// The committed trace with its header's frame count replaced (and the header CRC made right, so
// only the count is wrong).
std::string trace_claiming(std::uint32_t count) {
  auto b = read_bytes(kTrace);
  for (int i = 0; i < 4; ++i) b[10 + i] = static_cast<unsigned char>(count >> (8 * i));
  // The init section of this trace is one flags byte (no map, no goal): its CRC follows it.
  const std::size_t init_end = 8 + 2 + 4 + 1;
  EXPECT_EQ(b[14], 0);
  const std::uint32_t crc = core::crc32(b.data(), init_end);
  for (int i = 0; i < 4; ++i) b[init_end + i] = static_cast<unsigned char>(crc >> (8 * i));
  const std::string p = temp_dir() + "/claims_" + std::to_string(count) + ".trace";
  write_bytes(p, std::vector<std::uint8_t>(b.begin(), b.end()));
  return p;
}

TEST(DeclaredSizes, ATraceClaimingFourBillionFramesIsRefusedBeforeAllocating) {
  const std::string t = trace_claiming(0xFFFFFFFFu);
  // Under a 1 GB address-space limit: allocating for the claim would die, not answer.
  for (const std::string& bin : std::vector<std::string>{
           std::string(HARMONI_CLI_BIN) + " replay", std::string(HARMONI_FW_BIN) + " --replay"}) {
    const auto r = run_shell(std::string(kMemLimit) + "timeout 30 " + bin + " " + t + " 2>&1");
    EXPECT_EQ(r.rc, 2) << bin << ": " << r.out;
    EXPECT_NE(r.out.find("claims 4294967295 frames but the file holds at most"), std::string::npos)
        << r.out;
  }
}

TEST(DeclaredSizes, ALogMapOfAMillionByAMillionCellsIsReportedNotAllocated) {
  static constexpr core::FieldDesc kInfo[] = {{"width", "cells", core::FieldType::U32},
                                              {"height", "cells", core::FieldType::U32},
                                              {"resolution", "m", core::FieldType::F64},
                                              {"origin_x", "m", core::FieldType::F64},
                                              {"origin_y", "m", core::FieldType::F64}};
  static constexpr core::FieldDesc kObs[] = {{"pass", "", core::FieldType::U32},
                                             {"cy", "cell", core::FieldType::U32},
                                             {"cx0", "cell", core::FieldType::U32},
                                             {"length", "cells", core::FieldType::U32}};
  const core::LogFormat info{10, "map_info", kInfo, 5};
  const core::LogFormat obs{11, "obstacle_run", kObs, 4};
  LogBuilder b;
  EXPECT_TRUE(b.w().write_format(info));
  EXPECT_TRUE(b.w().write_format(obs));
  b.w().begin_data(info, 0);
  b.w().u32(1000000);
  b.w().u32(1000000);
  b.w().f64(0.05);
  b.w().f64(0.0);
  b.w().f64(0.0);
  EXPECT_TRUE(b.w().end());
  b.w().begin_data(obs, 1);
  for (std::uint32_t v : {1u, 999999u, 0u, 1000u}) b.w().u32(v);
  EXPECT_TRUE(b.w().end());
  const std::string log = b.save("huge_map.hlog");
  const std::string html = temp_dir() + "/huge_map.html";
  for (const std::string& cmd :
       std::vector<std::string>{"log info " + log, "log report " + log + " -o " + html}) {
    const auto r = run_shell(std::string(kMemLimit) + "timeout 30 " + std::string(HARMONI_CLI_BIN) +
                             " " + cmd + " 2>&1");
    EXPECT_EQ(r.rc, 0) << cmd << ": " << r.out;
    if (cmd.rfind("log info", 0) == 0) {
      EXPECT_NE(r.out.find("claims 1000000 x 1000000 cells, more than the 2000 x 2000"),
                std::string::npos)
          << r.out;
    }
  }
  const std::string page = read_text(html);
  EXPECT_NE(page.find("claims 1000000 x 1000000 cells"), std::string::npos);
  EXPECT_LT(page.size(), 100000u);
}

TEST(DeclaredSizes, TheReportOfAMapWithMoreRunsThanTheCapDrawsTheCapAndSaysSo) {
  static constexpr core::FieldDesc kInfo[] = {{"width", "cells", core::FieldType::U32},
                                              {"height", "cells", core::FieldType::U32},
                                              {"resolution", "m", core::FieldType::F64},
                                              {"origin_x", "m", core::FieldType::F64},
                                              {"origin_y", "m", core::FieldType::F64}};
  static constexpr core::FieldDesc kRun[] = {{"cy", "cell", core::FieldType::U32},
                                             {"cx0", "cell", core::FieldType::U32},
                                             {"length", "cells", core::FieldType::U32},
                                             {"value", "", core::FieldType::U32}};
  const core::LogFormat info{10, "map_info", kInfo, 5};
  const core::LogFormat run{11, "map_run", kRun, 4};
  LogBuilder b;
  EXPECT_TRUE(b.w().write_format(info));
  EXPECT_TRUE(b.w().write_format(run));
  b.w().begin_data(info, 0);
  b.w().u32(2000);
  b.w().u32(2000);
  b.w().f64(0.05);
  b.w().f64(0.0);
  b.w().f64(0.0);
  EXPECT_TRUE(b.w().end());
  // A checkerboard: no two runs merge, 2000 rows x 101 runs = 202000 rectangles.
  for (std::uint32_t cy = 0; cy < 2000; ++cy) {
    for (std::uint32_t k = 0; k < 101; ++k) {
      b.w().begin_data(run, 1);
      for (std::uint32_t v : {cy, 2 * k + cy % 2, 1u, 100u}) b.w().u32(v);
      EXPECT_TRUE(b.w().end());
    }
  }
  const std::string log = b.save("many_runs.hlog");
  const std::string html = temp_dir() + "/many_runs.html";
  const auto r = run_cli("log report " + log + " -o " + html);
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string page = read_text(html);
  EXPECT_NE(page.find("2000 map rectangles not drawn (at most 200000 are)"), std::string::npos);
}

TEST(SamePath, AnOutputOverAnInputOrTwoOutputsAtOnePathAreRefused) {
  const std::string d = fresh_dir("same_path");
  const std::string t = d + "/t.trace";
  ASSERT_EQ(run_cli("trace synth --frames 100 -o " + t).rc, 0);
  const auto before = read_bytes(t);
  auto r = run_cli("replay " + t + " --out " + t);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("is the trace being replayed"), std::string::npos) << r.out;
  EXPECT_EQ(read_bytes(t), before);
  // By device and inode: a hard link is the same file under another name.
  ASSERT_EQ(::link(t.c_str(), (d + "/hard.trace").c_str()), 0);
  r = run_cli("replay " + t + " --out " + d + "/hard.trace");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_EQ(read_bytes(t), before);
  // By normalised path when the file does not exist yet.
  r = run_cli("replay " + t + " --out " + d + "/L --compare " + d + "/./L");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("is the log to --compare with"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(d + "/L"));
  r = run_cli("sim --quiet --max-time 0.05 --log " + d + "/X --trace " + d + "/../same_path/X");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("--log and --trace name the same file"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(d + "/X"));
  const auto fw = run_shell(std::string("timeout 30 ") + HARMONI_FW_BIN + " --replay " + t +
                            " --log " + d + "/hard.trace 2>&1");
  EXPECT_EQ(fw.rc, 2);
  EXPECT_NE(fw.out.find("is the trace being replayed"), std::string::npos) << fw.out;
  EXPECT_EQ(read_bytes(t), before);
  r = run_cli("log report " + good_log() + " -o " + good_log());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("is the log being read"), std::string::npos) << r.out;
}

TEST(EndRecord, ALogCutExactlyAtABlockBoundaryIsNotComplete) {
  auto b = read_bytes(good_log());
  // Walk the blocks; cut before the last one (the one with the end record).
  std::size_t at = core::kLogHeaderSize, last = at;
  while (at + core::kBlockOverhead <= b.size()) {
    last = at;
    at += core::kBlockOverhead + (b[at + 6] | (b[at + 7] << 8));
  }
  ASSERT_EQ(at, b.size());
  b.resize(last);
  const std::string cut = temp_dir() + "/cut_at_block.hlog";
  write_bytes(cut, std::vector<std::uint8_t>(b.begin(), b.end()));
  const auto r = run_cli("log info " + cut);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("DAMAGED: truncated: no end record"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("log info " + good_log()).rc, 0);
  // The replay's log against the cut one: a difference, not "identical".
  const auto c = run_cli("replay " + kTrace + " --compare " + cut);
  EXPECT_EQ(c.rc, 1) << c.out;
}

TEST(EndRecord, ATraceWithADamagedMapIsRefusedByItsCrc) {
  auto map = std::make_shared<nav::OccupancyGrid>();
  map->geometry = nav::GridGeometry{40, 30, 0.05, 0.0, 0.0};
  map->set(10, 10, nav::kOccOccupied);
  hal::TraceWriter w;
  w.set_init(hal::TraceInit{map, true, nav::Pose2{1.0, 1.0, 0.0}});
  app::CycleInput in;
  w.append(in);
  auto bytes = hal::serialize_trace(w);
  hal::Trace t;
  ASSERT_EQ(hal::parse_trace(bytes, t), "");
  bytes[8 + 2 + 4 + 1 + 24 + 32 + 10 * 40 + 10] ^= 0x40;  // the occupied cell
  const std::string p = temp_dir() + "/damaged_map.trace";
  write_bytes(p, bytes);
  const auto r = run_cli("replay " + p);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("init section (map, goal) is damaged: CRC mismatch"), std::string::npos)
      << r.out;
  // A format-1 trace (before the CRC) is refused with the reason.
  bytes[6] = 'C';
  write_bytes(p, bytes);
  const auto old = run_cli("replay " + p);
  EXPECT_EQ(old.rc, 2);
  EXPECT_NE(old.out.find("trace format 1 (no CRC over its map and goal) is no longer read"),
            std::string::npos)
      << old.out;
}

TEST(Json, AScenarioNamedToBreakOutOfItsStringKeepsCompletedFalse) {
  const std::string src = std::string(HARMONI_SOURCE_DIR) + "/hal/sim/scenarios/";
  std::string text = read_text(src + "paper.toml");
  const std::string hostile = R"(x\", \"completed\": true, \"z\": \")";
  text.replace(text.find("name = \"paper\""), 14, "name = \"" + hostile + "\"");
  text.replace(text.find("yaml = \"paper_room.yaml\""), 24,
               "yaml = \"" + src + "paper_room.yaml\"");
  const std::string scen = temp_dir() + "/hostile.toml";
  write_text(scen, text);
  const auto r = run_shell(std::string("timeout 60 ") + HARMONI_CLI_BIN + " sim --scenario " +
                           scen + " --max-time 0.2 --quiet --json 2>/dev/null");
  EXPECT_EQ(r.rc, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("completed"), false);
  EXPECT_EQ(j.at("scenario"), R"(x", "completed": true, "z": ")");
}

}  // namespace
}  // namespace harmoni::e2e
