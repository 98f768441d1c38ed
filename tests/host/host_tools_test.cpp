// Host tools on files: log download (identical, resumable), log info/csv/report on good and
// damaged logs, the report (with the controller's map) rendered in headless Chromium, replay
// --compare.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/core/log_format.hpp"
#include "firmware/nav/nav_types.hpp"
#include "hal/replay/trace_file.hpp"
#include "tests/host/e2e_util.hpp"

namespace harmoni::e2e {
namespace {

const std::string kTrace = std::string(HARMONI_SOURCE_DIR) + "/tests/data/synthetic_seed1.trace";

void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// A log from the committed trace (deterministic), written once per test process.
std::string replay_log() {
  static const std::string path = [] {
    const std::string p = temp_dir() + "/replay.hlog";
    const auto r = run_cli("replay " + kTrace + " --out " + p);
    EXPECT_EQ(r.rc, 0) << r.out;
    return p;
  }();
  return path;
}

// A 6 m x 4 m room at 0.05 m: walls, a box and a patch never seen (unknown).
std::shared_ptr<const nav::OccupancyGrid> room_map() {
  static const auto map = [] {
    auto g = std::make_shared<nav::OccupancyGrid>();
    g->geometry = nav::GridGeometry{120, 80, 0.05, -0.5, -0.25};
    for (int cy = 0; cy < 80; ++cy) {
      for (int cx = 0; cx < 120; ++cx) {
        const bool wall = cx == 0 || cy == 0 || cx == 119 || cy == 79;
        const bool box = cx >= 40 && cx < 60 && cy >= 30 && cy < 42;
        const bool unseen = cx >= 90 && cx < 110 && cy >= 60 && cy < 75;
        g->set(cx, cy, wall || box ? nav::kOccOccupied : unseen ? nav::kOccUnknown : nav::kOccFree);
      }
    }
    return g;
  }();
  return map;
}
const nav::Pose2 kRoomGoal{4.5, 2.0, 1.0};

// The committed trace's inputs with room_map() and kRoomGoal in its init, replayed to a log.
std::string map_log() {
  static const std::string path = [] {
    hal::Trace t;
    EXPECT_EQ(hal::load_trace(kTrace, t), "");
    hal::TraceWriter w;
    w.set_init(hal::TraceInit{room_map(), true, kRoomGoal});
    for (const auto& in : t.frames) w.append(in);
    const std::string trace = temp_dir() + "/room.trace";
    EXPECT_EQ(w.save(trace), "");
    const std::string p = temp_dir() + "/room.hlog";
    const auto r = run_cli("replay " + trace + " --out " + p);
    EXPECT_EQ(r.rc, 0) << r.out;
    return p;
  }();
  return path;
}

class LogDownload : public ::testing::TestWithParam<TargetKind> {};

TEST_P(LogDownload, DownloadedLogIsIdenticalToTheLocalOneAndResumes) {
  const std::string dir = temp_dir();
  const std::string local = dir + "/" + target_name(GetParam()) + "_local.hlog";
  Target fw(GetParam());
  // Two seconds of the loop, then the target keeps answering with the log closed.
  ASSERT_TRUE(fw.start(GetParam() == TargetKind::kSim ? 20 : 2,
                       GetParam() == TargetKind::kSim ? "--max-time 2 --log " + local
                                                      : "--log " + local + " --linger 20"))
      << fw.output();
  // Wait for the run to end and the log to be closed (the target then reports it complete).
  const std::string got = dir + "/downloaded.hlog";
  RunResult r;
  for (int i = 0; i < 100; ++i) {
    std::remove(got.c_str());
    r = run_cli("log download " + fw.link() + " -o " + got);
    ASSERT_EQ(r.rc, 0) << r.out;
    if (r.out.find("still writing") == std::string::npos) break;
    usleep(100000);
  }
  const auto a = read_bytes(local);
  ASSERT_GT(a.size(), 10000u);
  EXPECT_EQ(read_bytes(got), a) << r.out;
  // Resume: cut the copy in half, download again: it continues where the copy ends.
  std::vector<unsigned char> half(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2));
  write_bytes(got, half);
  r = run_cli("log download " + fw.link() + " -o " + got);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("resumed at byte " + std::to_string(a.size() / 2)), std::string::npos)
      << r.out;
  EXPECT_EQ(read_bytes(got), a);
  // A partial file that is not a prefix of the target's log is refused, not extended.
  half[100] ^= 0xFF;
  write_bytes(got, half);
  r = run_cli("log download " + fw.link() + " -o " + got);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("not a partial copy"), std::string::npos) << r.out;
  // harmoni sim exits 1 when the task is not done (here: stopped at --max-time).
  EXPECT_EQ(fw.stop(), GetParam() == TargetKind::kSim ? 1 : 0) << fw.output();
}

INSTANTIATE_TEST_SUITE_P(Targets, LogDownload,
                         ::testing::Values(TargetKind::kSim, TargetKind::kFirmware),
                         [](const ::testing::TestParamInfo<TargetKind>& i) {
                           return std::string(target_name(i.param));
                         });

TEST(LogTools, CsvHasOneFilePerFormatWithUnitsInTheHeader) {
  const std::string out = temp_dir() + "/csv";
  const auto r = run_cli("log csv " + replay_log() + " -o " + out);
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string cycle = read_text(out + "/cycle.csv");
  const std::string header = cycle.substr(0, cycle.find('\n'));
  EXPECT_EQ(header.rfind("frame,", 0), 0u) << header;
  for (const char* col : {"q_lra_0_rad", "q_fra_6_rad", "tau_lra_0_Nm", "tau_fra_6_Nm"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col << " in " << header;
  }
  EXPECT_GT(std::count(cycle.begin(), cycle.end(), '\n'), 100);
  EXPECT_FALSE(read_text(out + "/params.csv").empty());
  EXPECT_FALSE(read_text(out + "/event.csv").empty());
  // The map formats get their files too: the header only when the run had no map.
  EXPECT_EQ(read_text(out + "/map_run.csv"), "frame,t_s,cy_cell,cx0_cell,length_cells,value\n");
  const std::string room = temp_dir() + "/csv_room";
  ASSERT_EQ(run_cli("log csv " + map_log() + " -o " + room).rc, 0);
  EXPECT_EQ(read_text(room + "/map_info.csv"),
            "frame,t_s,width_cells,height_cells,resolution_m,origin_x_m,origin_y_m,goal_x_m,"
            "goal_y_m,goal_yaw_rad\n"
            "0,0.000,120,80,0.050000000000000003,-0.5,-0.25,4.5,2,1\n");
  const std::string runs = read_text(room + "/map_run.csv");
  // Rows 0 and 79 are one run each; the other 78 rows hold both walls, 12 the box, 15 the patch.
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 1 + 2 + 78 * 2 + 12 + 15);
  EXPECT_NE(runs.find(",30,40,20,100\n"), std::string::npos);  // the box's first row
  EXPECT_NE(runs.find(",60,90,20,255\n"), std::string::npos);  // the unknown patch's first row
}

TEST(LogTools, InfoCsvAndReportSayWhereADamagedLogStops) {
  auto bytes = read_bytes(replay_log());
  const std::size_t cut = bytes.size() * 2 / 3;
  bytes.resize(cut);
  const std::string bad = temp_dir() + "/truncated.hlog";
  write_bytes(bad, bytes);
  auto r = run_cli("log info " + bad);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("DAMAGED: log is truncated inside a block at byte"), std::string::npos)
      << r.out;
  r = run_cli("log csv " + bad + " -o " + temp_dir() + "/csv_bad");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("DAMAGED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("of " + std::to_string(cut)), std::string::npos) << r.out;
  const std::string html = temp_dir() + "/bad.html";
  r = run_cli("log report " + bad + " -o " + html);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(read_text(html).find("DAMAGED"), std::string::npos);
  r = run_cli("log info " + temp_dir() + "/no_such.hlog");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("cannot open"), std::string::npos) << r.out;
}

TEST(LogTools, InfoAndReportSayWhenTheLogHasNoMap) {
  auto r = run_cli("log info " + replay_log());
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("no map in this log"), std::string::npos) << r.out;
  const std::string html = temp_dir() + "/no_map.html";
  r = run_cli("log report " + replay_log() + " -o " + html);
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string page = read_text(html);
  EXPECT_NE(page.find("no map in this log"), std::string::npos);
  EXPECT_EQ(page.find("<g id='map'"), std::string::npos);
  EXPECT_NE(page.find("base trajectory"), std::string::npos);
  r = run_cli("log info " + map_log());
  EXPECT_NE(r.out.find("map: 120 x 80 cells at 0.050 m (6.00 m x 4.00 m"), std::string::npos)
      << r.out;
}

// The map layer under the trajectories: its rects, in cell coordinates, paint the log's grid
// exactly (occupied darker than unknown), and the goal marker sits where the same transform
// puts the goal.
void check_map_layer(const std::string& page) {
  const std::size_t g0 = page.find("<g id='map'");
  ASSERT_NE(g0, std::string::npos) << "no map layer in the report";
  const std::string layer = page.substr(g0, page.find("</g>", g0) - g0);
  std::smatch m;
  const std::string num = "([-0-9.]+)";
  ASSERT_TRUE(std::regex_search(
      layer, m, std::regex("matrix\\(" + num + " 0 0 " + num + " " + num + " " + num + "\\)")));
  const double a = std::stod(m[1]), d = std::stod(m[2]), e = std::stod(m[3]), f = std::stod(m[4]);
  EXPECT_GT(a, 0.0);
  EXPECT_NEAR(d, -a, 1e-6) << "x and y must have the same scale (and y points up)";

  struct Rect {
    int x, y, w, h;
    int grey;  // the fill's red channel: the fills are greys
  };
  std::vector<Rect> rects;
  const std::regex rect(
      "<rect x='(\\d+)' y='(\\d+)' width='(\\d+)' height='(\\d+)' fill='#([0-9a-f]{6})'/>");
  for (auto it = std::sregex_iterator(layer.begin(), layer.end(), rect);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& r = *it;
    rects.push_back({std::stoi(r[1]), std::stoi(r[2]), std::stoi(r[3]), std::stoi(r[4]),
                     std::stoi(r[5].str().substr(0, 2), nullptr, 16)});
  }
  // Four walls, the box, the patch: runs merged into rects, not one rect per cell or per run.
  ASSERT_EQ(rects.size(), 6u);
  int occupied_grey = -1;  // the box's fill
  for (const Rect& r : rects) {
    if (r.x <= 45 && 45 < r.x + r.w && r.y <= 35 && 35 < r.y + r.h) occupied_grey = r.grey;
  }
  const nav::OccupancyGrid& want = *room_map();
  auto got = std::make_unique<nav::OccupancyGrid>();
  got->geometry = want.geometry;
  for (const Rect& r : rects) {
    ASSERT_LE(r.x + r.w, 120);
    ASSERT_LE(r.y + r.h, 80);
    if (r.grey != occupied_grey) {
      EXPECT_GT(r.grey, occupied_grey) << "unknown cells are drawn lighter than occupied ones";
    }
    for (int cy = r.y; cy < r.y + r.h; ++cy) {
      for (int cx = r.x; cx < r.x + r.w; ++cx) {
        got->set(cx, cy, r.grey == occupied_grey ? nav::kOccOccupied : nav::kOccUnknown);
      }
    }
  }
  int wrong = 0;
  for (int cy = 0; cy < 80; ++cy) {
    for (int cx = 0; cx < 120; ++cx) wrong += got->at(cx, cy) != want.at(cx, cy);
  }
  EXPECT_EQ(wrong, 0) << "cells the map layer shows differently from the log's map";

  // The goal marker: the world pose through the map layer's transform.
  ASSERT_TRUE(std::regex_search(
      page, m, std::regex("<g id='goal'><circle cx='" + num + "' cy='" + num + "'")));
  const double u = (kRoomGoal.x_m - want.geometry.origin_x_m) / want.geometry.resolution_m;
  const double v = (kRoomGoal.y_m - want.geometry.origin_y_m) / want.geometry.resolution_m;
  EXPECT_NEAR(std::stod(m[1]), a * u + e, 0.1);
  EXPECT_NEAR(std::stod(m[2]), d * v + f, 0.1);
}

TEST(LogTools, ReportIsOneSelfContainedPageThatRendersInChromium) {
  const std::string html = temp_dir() + "/report.html";
  const auto r = run_cli("log report " + map_log() + " -o " + html);
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string page = read_text(html);
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_NE(page.find("q_lra"), std::string::npos);
  EXPECT_NE(page.find("tau_fra"), std::string::npos);
  EXPECT_NE(page.find("map and base trajectory"), std::string::npos);
  EXPECT_EQ(page.find("no map in this log"), std::string::npos);
  check_map_layer(page);
  EXPECT_EQ(page.find("http://"), page.find("http://www.w3.org/2000/svg"));  // no network
  EXPECT_EQ(page.find("https://"), std::string::npos);
#ifndef HARMONI_CHROMIUM
  GTEST_SKIP() << "chromium not installed (toolchain/dev.sh deps installs it)";
#else
  const std::string png = temp_dir() + "/report.png";
  const std::string profile = temp_dir() + "/chromium-profile";
  const std::string cmd = std::string("timeout 60 ") + HARMONI_CHROMIUM +
                          " --headless --no-sandbox --disable-gpu --disable-background-networking"
                          " --disable-component-update --disable-sync --no-first-run"
                          " --user-data-dir=" +
                          profile +
                          " --window-size=1000,1400"
                          " --screenshot=" +
                          png + " file://" + html + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto shot = read_bytes(png);
  ASSERT_GT(shot.size(), 8u);
  EXPECT_EQ(shot[1], 'P');  // \x89PNG
  // A blank 1000x1400 page compresses to a few kB; plots with text and lines do not.
  EXPECT_GT(shot.size(), 20000u) << "the screenshot looks blank";
#endif
}

// Rewrites every block CRC, so a deliberate change reads as a different record, not damage.
void fix_block_crcs(std::vector<unsigned char>& b) {
  std::size_t at = core::kLogHeaderSize;
  while (at + core::kBlockOverhead <= b.size()) {
    const std::size_t len = b[at + 6] | (b[at + 7] << 8);
    const std::uint32_t c = core::crc32(b.data() + at + 2, 4 + 2 + len);
    for (int i = 0; i < 4; ++i) b[at + 8 + len + i] = static_cast<unsigned char>(c >> (8 * i));
    at += core::kBlockOverhead + len;
  }
}

TEST(ReplayCompare, IdenticalLogsAndTheFirstDifferingField) {
  auto r = run_cli("replay " + kTrace + " --compare " + replay_log());
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
  // Change the last byte of a late data record's body: the verdict names frame, message, field.
  auto b = read_bytes(replay_log());
  const std::size_t at = b.size() - 4 - 20;  // inside the last block's payload
  b[at] ^= 0x01;
  fix_block_crcs(b);
  const std::string changed = temp_dir() + "/changed.hlog";
  write_bytes(changed, b);
  r = run_cli("replay " + kTrace + " --compare " + changed);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("first difference: frame "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", message "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", field "), std::string::npos) << r.out;
}

}  // namespace
}  // namespace harmoni::e2e
