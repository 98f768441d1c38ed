// Host tools on files: log download (identical, resumable), log info/csv/report on good and
// damaged logs, the report (with the controller's map) rendered in headless Chromium, its mode
// timeline, grouped plots, ref_valid mask and decimation, replay --compare.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/app/cycle_io.hpp"
#include "firmware/core/crc32.hpp"
#include "firmware/core/log_format.hpp"
#include "firmware/nav/nav_types.hpp"
#include "hal/loop/trace_file.hpp"
#include "hal/posix/log_writer.hpp"
#include "tests/host/e2e_util.hpp"

namespace harmoni::e2e {
namespace {

const std::string kTrace = std::string(HARMONI_SOURCE_DIR) + "/tests/data/synthetic_seed1.trace";

void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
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

// The committed trace's inputs, each through `edit`, with room_map() and kRoomGoal in its init,
// replayed to the log NAME.hlog.
std::string room_replay(const std::string& name,
                        const std::function<void(std::size_t, app::CycleInput&)>& edit) {
  hal::Trace t;
  EXPECT_EQ(hal::load_trace(kTrace, t), "");
  hal::TraceWriter w;
  w.set_init(hal::TraceInit{room_map(), true, kRoomGoal});
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    app::CycleInput in = t.frames[f];
    edit(f, in);
    w.append(in);
  }
  const std::string trace = temp_dir() + "/" + name + ".trace";
  EXPECT_EQ(w.save(trace), "");
  const std::string p = temp_dir() + "/" + name + ".hlog";
  const auto r = run_cli("replay " + trace + " --out " + p);
  EXPECT_EQ(r.rc, 0) << r.out;
  return p;
}

// The committed trace as it is, in the room.
std::string map_log() {
  static const std::string path = room_replay("room", [](std::size_t, app::CycleInput&) {});
  return path;
}

// The committed trace with the maintenance switch thrown: towards MANIP at frame 1000, towards
// NAV again at frame 3500 (the request held for 20 frames each time), in the room. A forced
// switch goes through ALIGN and RETURN like the automatic one; the trace's synthetic leader
// never aligns with the follower nor comes home, so the run shows NAV, ALIGN, RETURN.
std::string forced_mode_log() {
  static const std::string path = room_replay("forced", [](std::size_t f, app::CycleInput& in) {
    if (f >= 1000 && f < 1020) in.force_mode = 2;
    if (f >= 3500 && f < 3520) in.force_mode = 1;
  });
  return path;
}

// 1.5 s of the paper scenario in simulation, with its map: the controller has no reference pose
// for the first frames (ref_valid 0, the reference at (0, 0)), then it has one; the lidar layer's
// first pass (at 1 s) is in the log.
std::string sim_log() {
  static const std::string path = [] {
    const std::string p = temp_dir() + "/sim1s.hlog";
    const auto r = run_cli("sim --quiet --max-time 1.5 --log " + p);
    EXPECT_EQ(r.rc, 1) << r.out;  // stopped at --max-time, the task not done
    return p;
  }();
  return path;
}

// A minute of the seeded synthetic inputs: long enough that the report has to decimate.
std::string minute_log() {
  static const std::string path = [] {
    const std::string trace = temp_dir() + "/minute.trace";
    auto r = run_cli("trace synth --frames 60000 --seed 1 -o " + trace);
    EXPECT_EQ(r.rc, 0) << r.out;
    const std::string p = temp_dir() + "/minute.hlog";
    r = run_cli("replay " + trace + " --out " + p);
    EXPECT_EQ(r.rc, 0) << r.out;
    return p;
  }();
  return path;
}

std::string report_of(const std::string& log, const std::string& name) {
  const std::string html = temp_dir() + "/" + name + ".html";
  const auto r = run_cli("log report " + log + " -o " + html);
  EXPECT_EQ(r.rc, 0) << r.out;
  return read_text(html);
}

// One CSV column by its header name, as text.
std::vector<std::string> csv_column(const std::string& csv, const std::string& name) {
  std::vector<std::string> out;
  std::size_t at = 0;
  int want = -1;
  while (at < csv.size()) {
    const std::size_t nl = csv.find('\n', at);
    const std::string line = csv.substr(at, nl - at);
    at = nl == std::string::npos ? csv.size() : nl + 1;
    std::vector<std::string> cells;
    std::size_t c = 0;
    for (std::size_t comma; (comma = line.find(',', c)) != std::string::npos; c = comma + 1) {
      cells.push_back(line.substr(c, comma - c));
    }
    cells.push_back(line.substr(c));
    if (want < 0) {
      want = static_cast<int>(std::find(cells.begin(), cells.end(), name) - cells.begin());
      if (want == static_cast<int>(cells.size())) return out;
    } else if (want < static_cast<int>(cells.size())) {
      out.push_back(cells[static_cast<std::size_t>(want)]);
    }
  }
  return out;
}

// The page's <svg> with this id, "" if it has none.
std::string figure(const std::string& page, const std::string& id) {
  const std::size_t a = page.find("<svg id='" + id + "'");
  if (a == std::string::npos) return "";
  return page.substr(a, page.find("</svg>", a) + 6 - a);
}

struct Px {
  double x, y;
};

// The pieces of a path ("M ... L ... M ..."), each as its points.
std::vector<std::vector<Px>> path_pieces(const std::string& svg, const std::string& attr) {
  std::vector<std::vector<Px>> pieces;
  const std::size_t at = svg.find("<path " + attr);
  const std::size_t a = svg.find(" d='", at);
  if (at == std::string::npos || a == std::string::npos) {
    ADD_FAILURE() << "no <path " << attr << ">";
    return pieces;
  }
  const std::string d = svg.substr(a + 4, svg.find('\'', a + 4) - a - 4);
  for (std::size_t m = d.find('M'); m != std::string::npos;) {
    const std::size_t next = d.find('M', m + 1);
    std::string piece = d.substr(m + 1, next == std::string::npos ? next : next - m - 1);
    std::replace(piece.begin(), piece.end(), 'L', ' ');
    std::istringstream in(piece);
    std::vector<Px> pts;
    double x, y;
    while (in >> x >> y) pts.push_back({x, y});
    pieces.push_back(pts);
    m = next;
  }
  return pieces;
}

// The points of the path whose attributes hold `attr` (e.g. "id='track-reference'").
std::vector<Px> path_points(const std::string& svg, const std::string& attr) {
  std::vector<Px> pts;
  for (const auto& piece : path_pieces(svg, attr)) {
    pts.insert(pts.end(), piece.begin(), piece.end());
  }
  return pts;
}

// Where the map layer's transform puts a world point: cells = (world - origin) / resolution.
struct MapView {
  double a = 0, d = 0, e = 0, f = 0;  // matrix(a 0 0 d e f), cells to pixels
  double origin_x = 0, origin_y = 0, resolution = 1;
  Px pixel(double x_m, double y_m) const {
    return {a * (x_m - origin_x) / resolution + e, d * (y_m - origin_y) / resolution + f};
  }
};

MapView map_view(const std::string& page, const std::string& log) {
  MapView v;
  std::smatch m;
  const std::string num = "([-0-9.]+)";
  const std::regex matrix("<g id='map' transform='matrix\\(" + num + " 0 0 " + num + " " + num +
                          " " + num + "\\)'");
  if (!std::regex_search(page, m, matrix)) {
    ADD_FAILURE() << "no map layer";
    return v;
  }
  v.a = std::stod(m[1]), v.d = std::stod(m[2]), v.e = std::stod(m[3]), v.f = std::stod(m[4]);
  const std::string dir = temp_dir() + "/map_view_csv";
  EXPECT_EQ(run_cli("log csv " + log + " -o " + dir).rc, 0);
  const std::string info = read_text(dir + "/map_info.csv");
  v.origin_x = std::stod(csv_column(info, "origin_x_m").at(0));
  v.origin_y = std::stod(csv_column(info, "origin_y_m").at(0));
  v.resolution = std::stod(csv_column(info, "resolution_m").at(0));
  return v;
}

// A copy of `log` whose cycle record calls ref_valid something else: a log from before the
// column, as far as the report can tell.
std::string without_ref_valid(const std::string& log) {
  auto b = read_bytes(log);
  const std::string from = "ref_valid", to = "ref_vqlid";
  const auto it = std::search(b.begin(), b.end(), from.begin(), from.end());
  EXPECT_NE(it, b.end()) << "no ref_valid in " << log;
  if (it != b.end()) std::copy(to.begin(), to.end(), it);
  EXPECT_EQ(std::search(b.begin(), b.end(), from.begin(), from.end()), b.end());
  fix_block_crcs(b);
  std::string p = log + ".old.hlog";
  write_bytes(p, b);
  return p;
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

TEST(LogTools, ReportShowsTheModeTimelineWithTheFirmwaresModeNames) {
  const std::string page = report_of(forced_mode_log(), "forced");
  const std::string tl = figure(page, "mode-timeline");
  ASSERT_FALSE(tl.empty()) << "no mode timeline";
  // Every mode the firmware has labels a row, in its order from the bottom (NAV) up.
  std::vector<double> row_y;
  for (const char* name : {"NAV", "ALIGN", "MANIP", "DROP", "RETURN"}) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        tl, m, std::regex(std::string("<text class='yt' x='[0-9.]+' y='([0-9.]+)'>") + name + "<")))
        << name << " labels no row";
    row_y.push_back(std::stod(m[1]));
  }
  EXPECT_TRUE(std::is_sorted(row_y.rbegin(), row_y.rend())) << "rows out of mode order";
  // The spans: NAV, ALIGN from the switch at frame 1000, RETURN from the switch at frame 3500.
  std::vector<std::string> spans;
  const std::regex span("<rect class='span'[^>]*><title>([A-Z]+) ([0-9.]+) s to ([0-9.]+) s");
  for (auto it = std::sregex_iterator(tl.begin(), tl.end(), span); it != std::sregex_iterator();
       ++it) {
    spans.push_back((*it)[1].str() + " " + (*it)[2].str() + " " + (*it)[3].str());
  }
  ASSERT_EQ(spans.size(), 3u) << tl;
  EXPECT_EQ(spans[0].substr(0, 4), "NAV ");
  EXPECT_EQ(spans[1].substr(0, 6), "ALIGN ");
  EXPECT_EQ(spans[2].substr(0, 7), "RETURN ");
  EXPECT_NEAR(std::stod(spans[1].substr(6)), 1.0, 0.011) << spans[1];
  EXPECT_NEAR(std::stod(spans[2].substr(7)), 3.5, 0.011) << spans[2];
  // The time plots mark both changes; the mode changes and events are tables, with names.
  const std::string pose = figure(page, "base-pose");
  std::size_t markers = 0;
  for (std::size_t at = 0; (at = pose.find("<line class='mm'", at)) != std::string::npos; ++at) {
    ++markers;
  }
  EXPECT_EQ(markers, 2u * 3u) << "two mode-change markers in each of the three panels";
  const std::size_t t0 = page.find("<table id='table-mode_change'>");
  ASSERT_NE(t0, std::string::npos);
  const std::string table = page.substr(t0, page.find("</table>", t0) - t0);
  EXPECT_NE(table.find("<td>NAV &rarr; ALIGN</td><td>maintenance switch to manipulation</td>"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("<td>ALIGN &rarr; RETURN</td><td>maintenance switch to navigation</td>"),
            std::string::npos)
      << table;
  EXPECT_NE(page.find("<td>maintenance mode switch (11)</td>"), std::string::npos);
  EXPECT_NE(page.find("<table id='table-event'>"), std::string::npos);
  EXPECT_EQ(page.find("<svg id='event-"), std::string::npos) << "events are not plotted";
  EXPECT_EQ(page.find("<svg id='mode_change-"), std::string::npos);
}

TEST(LogTools, ReportGroupsTheCycleColumnsAndDropsNone) {
  const std::string page = report_of(sim_log(), "groups");
  auto paths_in = [&](const std::string& id) {
    const std::string svg = figure(page, id);
    EXPECT_FALSE(svg.empty()) << "no figure " << id;
    std::vector<std::string> cols;
    const std::regex col("<path class='s' data-col='([^']+)'");
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), col); it != std::sregex_iterator();
         ++it) {
      cols.push_back((*it)[1]);
    }
    return cols;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(paths_in("base-pose"),
            (V{"base_x_m", "ref_x_m", "base_y_m", "ref_y_m", "base_yaw_rad", "ref_yaw_rad"}));
  EXPECT_EQ(paths_in("speed-commands"),
            (V{"v_x_cmd_mps", "v_gamma_cmd_radps", "steer_inner_cmd_rad"}));
  EXPECT_EQ(paths_in("haptic-force"), (V{"F_fmr_x_N", "M_fmr_z_Nm"}));
  EXPECT_EQ(paths_in("leader"), (V{"x_lra_m", "gamma_lra_rad"}));
  V tau, q;
  for (const char* arm : {"lra", "fra"}) {
    for (int j = 0; j < 7; ++j) {
      tau.push_back("tau_" + std::string(arm) + "_" + std::to_string(j) + "_Nm");
      q.push_back("q_" + std::string(arm) + "_" + std::to_string(j) + "_rad");
    }
  }
  EXPECT_EQ(paths_in("torques"), tau);
  EXPECT_EQ(paths_in("joints"), q);
  const std::string flags = figure(page, "flags");
  for (const char* lane : {"obstacle_near", "marker_visible", "gripper_closed", "fault_flags"}) {
    EXPECT_NE(flags.find(std::string("<g id='lane-") + lane + "'>"), std::string::npos) << lane;
  }
  // Every cycle column is drawn exactly once: in a group, the strip or the timeline.
  const std::string dir = temp_dir() + "/csv_groups";
  ASSERT_EQ(run_cli("log csv " + sim_log() + " -o " + dir).rc, 0);
  const std::string cycle = read_text(dir + "/cycle.csv");
  std::istringstream header(cycle.substr(0, cycle.find('\n')));
  int columns = 0;
  for (std::string c; std::getline(header, c, ',');) {
    if (c == "frame" || c == "t_s") continue;
    ++columns;
    if (c == "mode") continue;  // the timeline
    std::size_t n = 0;
    for (const std::string& key : {"data-col='" + c + "'", "<g id='lane-" + c + "'>"}) {
      for (std::size_t at = 0; (at = page.find(key, at)) != std::string::npos; ++at) ++n;
    }
    EXPECT_EQ(n, 1u) << c << " should be drawn once";
  }
  EXPECT_GT(columns, 40);
}

TEST(LogTools, ReportDrawsTheReferenceOnlyWhereRefValidIsSet) {
  // The premise: the log has samples without a reference, at (0, 0), and samples with one.
  const std::string dir = temp_dir() + "/csv_ref";
  ASSERT_EQ(run_cli("log csv " + sim_log() + " -o " + dir).rc, 0);
  const std::string cycle = read_text(dir + "/cycle.csv");
  const auto valid = csv_column(cycle, "ref_valid");
  const auto rx = csv_column(cycle, "ref_x_m"), ry = csv_column(cycle, "ref_y_m");
  ASSERT_EQ(valid.size(), rx.size());
  std::size_t invalid_at_zero = 0, n_valid = 0;
  for (std::size_t i = 0; i < valid.size(); ++i) {
    n_valid += valid[i] == "1";
    invalid_at_zero += valid[i] == "0" && std::stod(rx[i]) == 0 && std::stod(ry[i]) == 0;
  }
  ASSERT_GT(invalid_at_zero, 0u);
  ASSERT_GT(n_valid, 0u);

  const std::string page = report_of(sim_log(), "ref_valid");
  EXPECT_NE(page.find("where ref_valid is 1 (" + std::to_string(n_valid) + " of " +
                      std::to_string(valid.size()) + " records)"),
            std::string::npos);
  const MapView view = map_view(page, sim_log());
  const Px zero = view.pixel(0, 0);
  const auto ref = path_points(figure(page, "map-plot"), "class='s' id='track-reference'");
  ASSERT_FALSE(ref.empty()) << "the valid reference is drawn";
  for (const Px& p : ref) {
    EXPECT_GT(std::hypot(p.x - zero.x, p.y - zero.y), 3.0)
        << "a reference point at (0, 0): " << p.x << ", " << p.y;
  }
  EXPECT_FALSE(path_points(figure(page, "map-plot"), "class='s' id='track-base'").empty());

  // Without the column (older logs) every sample is drawn, (0, 0) too, and the renamed column
  // is not lost: it gets a plot of its own.
  const std::string old = report_of(without_ref_valid(sim_log()), "no_ref_valid");
  EXPECT_NE(old.find("no ref_valid column: every reference sample is drawn"), std::string::npos);
  const auto all = path_points(figure(old, "map-plot"), "class='s' id='track-reference'");
  ASSERT_FALSE(all.empty());
  EXPECT_NEAR(all.front().x, zero.x, 1.0);
  EXPECT_NEAR(all.front().y, zero.y, 1.0);
  EXPECT_NE(figure(old, "col-ref_vqlid").find("data-col='ref_vqlid'"), std::string::npos);
}

TEST(LogTools, ReportOfAMinuteStaysSmallAndKeepsOneSampleSpikes) {
  const std::string page = report_of(minute_log(), "minute");
  // One generic plot per column made this 0.92 MB; the page says how it decimates.
  EXPECT_LT(page.size(), 500000u);
  EXPECT_NE(page.find("decimated for drawing"), std::string::npos);
  // The synthetic inputs drop v_x_cmd to its largest value (0) for one record every 5 s: each
  // of those records still reaches the top of its line.
  const std::string dir = temp_dir() + "/csv_minute";
  ASSERT_EQ(run_cli("log csv " + minute_log() + " -o " + dir).rc, 0);
  std::vector<double> v;
  for (const auto& s : csv_column(read_text(dir + "/cycle.csv"), "v_x_cmd_mps")) {
    v.push_back(std::stod(s));
  }
  ASSERT_GT(v.size(), 5000u);
  const double top = *std::max_element(v.begin(), v.end());
  std::size_t spikes = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool alone = (i == 0 || v[i - 1] < top) && (i + 1 == v.size() || v[i + 1] < top);
    if (v[i] == top) {
      ASSERT_TRUE(alone) << "not a one-record spike at record " << i;
      ++spikes;
    }
  }
  ASSERT_GE(spikes, 10u);
  auto pts = path_points(figure(page, "speed-commands"), "class='s' data-col='v_x_cmd_mps'");
  ASSERT_FALSE(pts.empty());
  double y_top = pts[0].y;
  for (const Px& p : pts) y_top = std::min(y_top, p.y);
  std::vector<double> xs;
  for (const Px& p : pts) {
    if (p.y <= y_top + 0.05) xs.push_back(p.x);
  }
  std::sort(xs.begin(), xs.end());
  std::size_t tips = xs.empty() ? 0 : 1;
  for (std::size_t i = 1; i < xs.size(); ++i) tips += xs[i] - xs[i - 1] > 3;
  EXPECT_EQ(tips, spikes);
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

// The rects of the report's lidar layer in group `cls` ("seen-every", "seen-some", "seen-one"):
// the cells they cover, as cy * 100000 + cx.
std::vector<long> seen_cells(const std::string& page, const std::string& cls) {
  std::vector<long> cells;
  const std::size_t g = page.find("<g class='" + cls + "'");
  if (g == std::string::npos) return cells;
  const std::size_t end = page.find("</g>", g);
  static const std::regex rect(
      "<rect x='([0-9]+)' y='([0-9]+)' width='([0-9]+)' height='([0-9]+)'");
  const std::string body = page.substr(g, end - g);
  for (std::sregex_iterator it(body.begin(), body.end(), rect), e; it != e; ++it) {
    const long x = std::stol((*it)[1]), y = std::stol((*it)[2]);
    for (long cy = y; cy < y + std::stol((*it)[4]); ++cy) {
      for (long cx = x; cx < x + std::stol((*it)[3]); ++cx) cells.push_back(cy * 100000 + cx);
    }
  }
  return cells;
}

TEST(LogTools, ReportDrawsWhatTheLidarSawOverTheMap) {
  // The paper room's walls and boxes are within the lidar's range from the start pose.
  auto r = run_cli("log info " + sim_log());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("obstacle_run"), std::string::npos) << r.out;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.out, m,
                        std::regex("the lidar marked ([0-9]+) cells in 1 passes \\(([0-9]+) "
                                   "in every pass\\)")))
      << r.out;
  EXPECT_EQ(m[1], m[2]);  // one pass: every cell it marked is in every pass
  const std::string page = report_of(sim_log(), "seen");
  ASSERT_NE(page.find("<g id='seen'"), std::string::npos);
  const auto every = seen_cells(page, "seen-every");
  EXPECT_GT(every.size(), 100u);
  EXPECT_EQ(every.size(), std::stoul(m[1]));
  EXPECT_EQ(page.find("<g class='seen-one'"), std::string::npos);
  EXPECT_NE(page.find("lidar: every pass"), std::string::npos);
  // A log without lidar passes (the committed trace has no map) has no such layer.
  EXPECT_EQ(report_of(replay_log(), "seen_none").find("<g id='seen'"), std::string::npos);
}

TEST(LogTools, ReportShadesTheLidarLayerByHowManyPassesMarkedACell) {
  // 7 s of the paper run: passes at 1 s and 6 s. The walls near the start are marked in both;
  // the base has moved, so the second pass marks cells the first could not see, and the first
  // marked cells the second no longer does.
  const std::string log = temp_dir() + "/sim7s.hlog";
  auto r = run_cli("sim --quiet --max-time 7 --log " + log);
  ASSERT_EQ(r.rc, 1) << r.out;  // stopped at --max-time
  r = run_cli("log info " + log);
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.out, m,
                        std::regex("the lidar marked ([0-9]+) cells in 2 passes \\(([0-9]+) "
                                   "in every pass\\)")))
      << r.out;
  const std::string page = report_of(log, "seen2");
  const auto every = seen_cells(page, "seen-every"), one = seen_cells(page, "seen-one");
  EXPECT_EQ(every.size(), std::stoul(m[2]));
  EXPECT_EQ(every.size() + one.size(), std::stoul(m[1]));
  EXPECT_GT(every.size(), 100u);
  EXPECT_GT(one.size(), 10u);
  EXPECT_TRUE(seen_cells(page, "seen-some").empty());  // of two passes, a cell is in 1 or 2
  std::vector<long> all = every;
  all.insert(all.end(), one.begin(), one.end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end()) << "a cell drawn twice";
  EXPECT_NE(page.find("lidar: one pass"), std::string::npos);
}

// The committed trace replayed in the room with a log that is not drained from frame 1000 for
// 4000 frames: once its ring is full the frames find no room and lose their records, and the
// next frame with room carries one dropout record.
std::string dropout_log() {
  static const std::string path = [] {
    hal::Trace t;
    EXPECT_EQ(hal::load_trace(kTrace, t), "");
    auto ctl = std::make_unique<app::Controller>();
    EXPECT_EQ(ctl->set_map(*room_map()), nullptr);
    ctl->set_goal(kRoomGoal);
    auto out = std::make_unique<app::CycleOutput>();
    const std::string p = temp_dir() + "/dropout.hlog";
    hal::LogFileWriter log;
    EXPECT_EQ(log.open(p, *ctl, 1), "");
    for (std::size_t f = 0; f < t.frames.size(); ++f) {
      ctl->step(t.frames[f], *out);
      log.push(*out);
      if (f < 1000 || f >= 5000) {
        EXPECT_TRUE(log.drain());
      }
    }
    EXPECT_GT(log.dropped_frames(), 100u);
    EXPECT_EQ(log.close(), "");
    return p;
  }();
  return path;
}

// The x and width attributes of every <rect ...> in `svg` whose text starts with `prefix`.
std::vector<std::pair<double, double>> rects_x(const std::string& svg, const std::string& prefix) {
  std::vector<std::pair<double, double>> r;
  static const std::regex xw("x='([-0-9.]+)' y='[-0-9.]+' width='([0-9.]+)'");
  for (std::size_t at = svg.find(prefix); at != std::string::npos; at = svg.find(prefix, at + 1)) {
    std::smatch m;
    const std::string tag = svg.substr(at, svg.find('>', at) - at);
    if (std::regex_search(tag, m, xw)) r.emplace_back(std::stod(m[1]), std::stod(m[2]));
  }
  return r;
}

TEST(LogTools, ReportMarksDropoutsAndDrawsNothingAcrossThem) {
  auto r = run_cli("log info " + dropout_log());
  ASSERT_EQ(r.rc, 0) << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("dropouts 1 \\(([0-9]+) frames"))) << r.out;
  const std::string lost = m[1];
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("from frame [0-9]+: " + lost +
                        " frames lost their records, logging resumed at frame [0-9]+\\n")))
      << r.out;
  // dropouts.csv: where the loss began, how many frames lost records, where logging resumed.
  const std::string dir = temp_dir() + "/csv_dropout";
  ASSERT_EQ(run_cli("log csv " + dropout_log() + " -o " + dir).rc, 0);
  const std::string csv = read_text(dir + "/dropouts.csv");
  ASSERT_TRUE(std::regex_search(csv, m,
                                std::regex("first_frame,frames_lost,resume_frame\\n"
                                           "([0-9]+)," +
                                           lost + ",([0-9]+)\\n")))
      << csv;
  EXPECT_GE(std::stoull(m[1]), 1000u);
  EXPECT_GT(std::stoull(m[2]), std::stoull(m[1]) + std::stoull(lost));  // not every frame logs
  EXPECT_LE(std::stoull(m[2]), 5010u);  // frame 5000 still found the ring full
  const std::string page = report_of(dropout_log(), "dropout");
  EXPECT_NE(page.find(" 1 dropouts</p>"), std::string::npos);
  EXPECT_NE(page.find("dropout: " + lost + " frames of records lost from frame "),
            std::string::npos);
  // Every time plot shows the band; the joint plot's leader line stops before it and starts
  // again after it.
  const std::string joints = figure(page, "joints");
  const auto gaps = rects_x(joints, "<rect class='gap'");
  ASSERT_EQ(gaps.size(), 2u);  // one per panel (LRA, FRA)
  const double g0 = gaps[0].first, g1 = gaps[0].first + gaps[0].second;
  EXPECT_GT(gaps[0].second, 20.0);  // 0.5 s or so of a 6 s axis
  const auto pieces = path_pieces(joints, "class='s' data-col='q_lra_0_rad'");
  bool before = false, after = false;
  for (const auto& pc : pieces) {
    ASSERT_FALSE(pc.empty());
    double lo = pc[0].x, hi = pc[0].x;
    for (const Px& p : pc) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    EXPECT_FALSE(lo < g0 + 0.5 && hi > g1 - 0.5)
        << "a line across the dropout: " << lo << ".." << hi;
    before |= std::fabs(hi - g0) < 2.0;
    after |= std::fabs(lo - g1) < 2.0;
  }
  EXPECT_TRUE(before && after) << pieces.size() << " pieces";
  for (const char* id : {"mode-timeline", "torques", "flags"}) {
    EXPECT_EQ(rects_x(figure(page, id), "<rect class='gap'").size(),
              std::string(id) == "torques" ? 2u : 1u)
        << id;
  }
  // The mode does not change across the dropout: no mode-change marker anywhere.
  EXPECT_EQ(page.find("<line class='mm'"), std::string::npos);
  // The mode span before the dropout ends where it starts; the next one starts after it.
  const auto spans = rects_x(figure(page, "mode-timeline"), "<rect class='span'");
  ASSERT_GE(spans.size(), 2u);
  for (const auto& [x, w] : spans) {
    EXPECT_TRUE(x + w <= g0 + 0.5 || x >= g1 - 0.5) << "a mode span across the dropout";
  }
}

// The value of the report's summary row `name`.
std::string summary_row(const std::string& page, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(page, m, std::regex("<th>" + name + "</th><td>([^<]*)</td>"))) {
    ADD_FAILURE() << "no summary row '" << name << "'";
    return "";
  }
  return m[1];
}

// "NAV 26.50 s, ALIGN 1.87 s" -> the sum of the seconds.
double mode_seconds(const std::string& row) {
  double sum = 0;
  static const std::regex sec("([0-9.]+) s");
  for (std::sregex_iterator it(row.begin(), row.end(), sec), e; it != e; ++it) {
    sum += std::stod((*it)[1]);
  }
  return sum;
}

TEST(LogTools, ReportSummaryAgreesWithTheCsvFiles) {
  const std::string page = report_of(forced_mode_log(), "summary");
  const std::string dir = temp_dir() + "/csv_summary";
  ASSERT_EQ(run_cli("log csv " + forced_mode_log() + " -o " + dir).rc, 0);
  const std::string cycle = read_text(dir + "/cycle.csv");
  const auto t = csv_column(cycle, "t_s");
  ASSERT_GT(t.size(), 100u);
  // The mode changes of the forced run (ALIGN, RETURN), counted like the CSV.
  const auto changes = csv_column(read_text(dir + "/mode_change.csv"), "frame");
  EXPECT_GE(changes.size(), 2u);
  EXPECT_EQ(summary_row(page, "mode changes"), std::to_string(changes.size()));
  // Every logged second is in one mode: the times add up to the log's span.
  const std::string modes = summary_row(page, "time in each mode");
  EXPECT_NE(modes.find("NAV "), std::string::npos) << modes;
  EXPECT_NE(modes.find("ALIGN "), std::string::npos) << modes;
  EXPECT_NE(modes.find("RETURN "), std::string::npos) << modes;
  EXPECT_NEAR(mode_seconds(modes), std::stod(t.back()) - std::stod(t.front()), 0.03) << modes;
  // The largest speed command and the base's path length, from the CSV.
  double vmax = 0, len = 0;
  const auto v = csv_column(cycle, "v_x_cmd_mps");
  const auto x = csv_column(cycle, "base_x_m"), y = csv_column(cycle, "base_y_m");
  for (std::size_t i = 0; i < v.size(); ++i) {
    vmax = std::max(vmax, std::fabs(std::stod(v[i])));
    if (i > 0) {
      len +=
          std::hypot(std::stod(x[i]) - std::stod(x[i - 1]), std::stod(y[i]) - std::stod(y[i - 1]));
    }
  }
  const std::string speed = summary_row(page, "largest speed command");
  EXPECT_NEAR(std::stod(speed), vmax, 1e-3 * vmax + 1e-9) << speed;
  EXPECT_NEAR(std::stod(summary_row(page, "base path length")), len, 1e-3) << len;
  EXPECT_EQ(summary_row(page, "dropouts"), "none");
  EXPECT_EQ(summary_row(page, "largest haptic force"), "0 N throughout");  // the trace has none
  EXPECT_NE(summary_row(page, "fault flags seen").find("LRA state lost"), std::string::npos);
}

TEST(LogTools, ReportSummaryLeavesDropoutsOut) {
  const std::string page = report_of(dropout_log(), "summary_dropout");
  std::smatch m;
  const std::string drop = summary_row(page, "dropouts");
  ASSERT_TRUE(std::regex_search(drop, m, std::regex("^1 \\(([0-9]+) frames of records lost\\)$")))
      << drop;
  // The mode time stops at the dropout's start and resumes with the first record after it.
  const std::string dir = temp_dir() + "/csv_summary_dropout";
  ASSERT_EQ(run_cli("log csv " + dropout_log() + " -o " + dir).rc, 0);
  const std::string csv = read_text(dir + "/dropouts.csv");
  ASSERT_TRUE(std::regex_search(csv, m, std::regex("\n([0-9]+),[0-9]+,([0-9]+)\n"))) << csv;
  const double gap_s = (std::stod(m[2]) - std::stod(m[1])) * 1e-3;
  const auto t = csv_column(read_text(dir + "/cycle.csv"), "t_s");
  const double span_s = std::stod(t.back()) - std::stod(t.front());
  EXPECT_NEAR(mode_seconds(summary_row(page, "time in each mode")), span_s - gap_s, 0.03);
}

// Ten minutes of a made-up cycle message (mode, speed command) at 100 Hz with a burst of losses
// at the start of every minute: for 3 s, one record in 30 is lost, so each burst's 10 dropouts
// lie far less than a pixel apart (0.3 s; a pixel is about 0.9 s here).
std::string many_dropouts_log() {
  static constexpr core::FieldDesc kFields[] = {{"t", "s", core::FieldType::F64},
                                                {"mode", "", core::FieldType::U8},
                                                {"v_x_cmd", "mps", core::FieldType::F64}};
  static constexpr core::LogFormat kCycle{1, "cycle", kFields, 3};
  std::vector<std::uint8_t> file(core::kLogHeaderSize);
  core::encode_log_header(1, file.data(), file.size());
  std::uint8_t payload[core::kMaxBlockPayload];
  core::LogRecordWriter w(payload, sizeof payload);
  std::uint32_t seq = 0;
  auto flush = [&] {
    std::uint8_t blk[core::kMaxBlockPayload + core::kBlockOverhead];
    const std::size_t n = core::encode_block(seq++, payload, w.size(), blk, sizeof blk);
    file.insert(file.end(), blk, blk + n);
    w = core::LogRecordWriter(payload, sizeof payload);
  };
  EXPECT_TRUE(w.write_format(kCycle));
  flush();
  for (std::uint64_t k = 0; k < 60000; ++k) {
    if (w.size() + 64 > sizeof payload) flush();
    const std::uint64_t frame = 10 * k;
    const bool burst = k % 6000 < 300;
    if (burst && k % 30 == 15) continue;  // lost
    if (burst && k % 30 == 16) {
      EXPECT_TRUE(w.write_dropout(frame - 10, 1));
    }
    w.begin_data(kCycle, frame);
    w.f64(static_cast<double>(frame) * 1e-3);
    w.u8(1);
    w.f64(0.3 * std::sin(static_cast<double>(k) * 0.01));
    EXPECT_TRUE(w.end());
  }
  EXPECT_TRUE(w.write_end());  // a complete log
  flush();
  const std::string path = temp_dir() + "/many_dropouts.hlog";
  write_bytes(path, std::vector<unsigned char>(file.begin(), file.end()));
  return path;
}

TEST(LogTools, ReportMergesDropoutsLessThanAPixelApart) {
  const std::string log = many_dropouts_log();
  auto r = run_cli("log info " + log);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("dropouts 100 (100 frames of records lost)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("... 90 more in dropouts.csv"), std::string::npos) << r.out;
  const std::string page = report_of(log, "many_dropouts");
  const std::string speed = figure(page, "speed-commands");
  const auto bands = rects_x(speed, "<rect class='gap'");
  // A burst's dropouts share one band, which says how many it stands for; the bursts, a minute
  // apart, keep their own.
  ASSERT_EQ(bands.size(), 10u);
  for (std::size_t i = 1; i < bands.size(); ++i) {
    EXPECT_NEAR(bands[i].first - bands[i - 1].first, 60.0 * 680.0 / 599.99, 1.0);
  }
  std::size_t tens = 0;
  for (std::size_t at = speed.find("<title>10 dropouts: 10 frames of records lost from frame ");
       at != std::string::npos; at = speed.find("<title>10 dropouts: ", at + 1)) {
    ++tens;
  }
  EXPECT_EQ(tens, 10u);
  // The line still breaks at every dropout.
  EXPECT_EQ(path_pieces(speed, "class='s' data-col='v_x_cmd_mps'").size(), 101u);
}

}  // namespace
}  // namespace harmoni::e2e
