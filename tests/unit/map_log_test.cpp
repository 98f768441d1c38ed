// The controller writes its static map into the log (map_info, then map_run records) over the
// frames after set_map: the runs decoded from the log rebuild the grid exactly, a frame's log
// area never overflows, and a new map or goal starts the map over.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/core/byte_codec.hpp"
#include "firmware/core/log_reader.hpp"
#include "firmware/modes/poses.hpp"

namespace harmoni::app {
namespace {

// One data record, decoded by the format record describe_log announced for its id.
struct Record {
  std::uint8_t msg_id = 0;
  std::uint64_t frame = 0;
  std::map<std::string, double> f;
};

class LogDecoder {
 public:
  explicit LogDecoder(const Controller& ctl) {
    std::vector<std::uint8_t> buf(Controller::kLogDescriptionBytes);
    core::LogRecordWriter w(buf.data(), buf.size());
    EXPECT_TRUE(ctl.describe_log(w)) << "the log description must fit its buffer";
    for (const auto& r : records_of(buf.data(), w.size())) {
      if (r.kind != core::RecordKind::Format) continue;
      core::ParsedFormat pf;
      EXPECT_TRUE(core::parse_format(r, pf));
      formats_[pf.msg_id] = pf;
    }
  }

  const core::ParsedFormat& format(std::uint8_t id) { return formats_[id]; }

  // Every data record of one frame's log area; a record that does not match its format fails.
  std::vector<Record> decode(const CycleOutput& out) {
    std::vector<Record> recs;
    for (const auto& r : records_of(out.log.data(), out.log.size())) {
      EXPECT_EQ(r.kind, core::RecordKind::Data);
      const auto it = formats_.find(r.msg_id);
      if (it == formats_.end()) {
        ADD_FAILURE() << "data record with undescribed id " << int{r.msg_id};
        continue;
      }
      const core::ParsedFormat& pf = it->second;
      EXPECT_EQ(r.body_len, 8 + pf.data_size()) << pf.name;
      core::ByteReader b(r.body, r.body_len);
      Record rec;
      rec.msg_id = r.msg_id;
      rec.frame = b.u64();
      for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
        double v = 0.0;
        switch (pf.fields[i].type) {
          case core::FieldType::U8:
            v = b.u8();
            break;
          case core::FieldType::U32:
            v = b.u32();
            break;
          case core::FieldType::U64:
            v = static_cast<double>(b.u64());
            break;
          case core::FieldType::I32:
            v = b.i32();
            break;
          case core::FieldType::F32:
            v = b.f32();
            break;
          case core::FieldType::F64:
            v = b.f64();
            break;
        }
        rec.f[pf.fields[i].name] = v;
      }
      EXPECT_TRUE(b.ok());
      recs.push_back(std::move(rec));
    }
    return recs;
  }

 private:
  static std::vector<core::LogRecordView> records_of(const std::uint8_t* p, std::size_t n) {
    std::vector<core::LogRecordView> out;
    std::size_t at = 0;
    while (at + core::kRecordHeaderSize <= n) {
      core::LogRecordView r;
      r.kind = static_cast<core::RecordKind>(p[at]);
      r.msg_id = p[at + 1];
      r.body_len = static_cast<std::size_t>(p[at + 2] | (p[at + 3] << 8));
      r.body = p + at + core::kRecordHeaderSize;
      at += core::kRecordHeaderSize + r.body_len;
      EXPECT_LE(at, n) << "a record runs past the log area";
      if (at > n) break;
      out.push_back(r);
    }
    EXPECT_EQ(at, n);
    return out;
  }

  std::map<int, core::ParsedFormat> formats_;
};

struct Rig {
  std::unique_ptr<Controller> ctl = std::make_unique<Controller>();
  std::unique_ptr<CycleInput> in = std::make_unique<CycleInput>();
  std::unique_ptr<CycleOutput> out = std::make_unique<CycleOutput>();
  Rig() {
    in->lra.fresh = true;
    in->fra.fresh = true;
    in->lra.q_rad = modes::kLraHome_rad;
    in->fra.q_rad = modes::kFraCarry_rad;
  }
};

std::unique_ptr<nav::OccupancyGrid> make_grid(int w, int h, double res, double ox, double oy) {
  auto g = std::make_unique<nav::OccupancyGrid>();
  g->geometry.width = w;
  g->geometry.height = h;
  g->geometry.resolution_m = res;
  g->geometry.origin_x_m = ox;
  g->geometry.origin_y_m = oy;
  return g;
}

// A room-like grid with every kind of run: whole rows, runs at both row ends, single cells,
// occupied next to unknown, and random stretches of all three values.
std::unique_ptr<nav::OccupancyGrid> mixed_grid() {
  auto g = make_grid(57, 23, 0.1, -1.3, 0.7);
  std::mt19937 rng(7);
  const std::uint8_t kinds[] = {nav::kOccFree, nav::kOccOccupied, nav::kOccUnknown};
  for (int cy = 0; cy < 23; ++cy) {
    int cx = 0;
    while (cx < 57) {
      const int len = 1 + static_cast<int>(rng() % 9);
      const std::uint8_t v = kinds[rng() % 3];
      for (int k = 0; k < len && cx < 57; ++k, ++cx) g->set(cx, cy, v);
    }
  }
  for (int cx = 0; cx < 57; ++cx) g->set(cx, 0, nav::kOccOccupied);  // a wall row
  for (int cx = 0; cx < 57; ++cx) g->set(cx, 22, nav::kOccUnknown);  // outside the room
  for (int cx = 0; cx < 57; ++cx) g->set(cx, 11, (cx % 2) ? nav::kOccOccupied : nav::kOccUnknown);
  return g;
}

struct MapRun {
  std::uint64_t frame = 0;
  int cy = 0, cx0 = 0, length = 0;
  std::uint8_t value = 0;
};

// What the log carried about the map over the frames stepped.
struct MapRecords {
  std::vector<Record> infos;
  std::vector<MapRun> runs;
  int frames = 0;
  int max_runs_in_a_frame = 0;
  bool dropped = false;  // telemetry counted a dropped record
};

// Takes one frame's map_info and map_run records.
void add_map_records(const std::vector<Record>& recs, MapRecords& m) {
  int runs = 0;
  for (const Record& rec : recs) {
    if (rec.msg_id == kLogMapInfo) m.infos.push_back(rec);
    if (rec.msg_id != kLogMapRun) continue;
    MapRun run;
    run.frame = rec.frame;
    run.cy = static_cast<int>(rec.f.at("cy"));
    run.cx0 = static_cast<int>(rec.f.at("cx0"));
    run.length = static_cast<int>(rec.f.at("length"));
    run.value = static_cast<std::uint8_t>(rec.f.at("value"));
    m.runs.push_back(run);
    ++runs;
  }
  m.max_runs_in_a_frame = std::max(m.max_runs_in_a_frame, runs);
}

// Steps until the map has been written, or at most max_frames.
void step_until_written(Rig& r, LogDecoder& dec, MapRecords& m, int max_frames) {
  for (int i = 0; i < max_frames && r.ctl->map_log().pending(); ++i) {
    r.ctl->step(*r.in, *r.out);
    ++m.frames;
    m.dropped |= r.out->telemetry.log_records_dropped != 0;
    add_map_records(dec.decode(*r.out), m);
  }
}

// The grid the last map_info and the runs after it describe, as the host tools rebuild it.
std::unique_ptr<nav::OccupancyGrid> rebuild(const MapRecords& m) {
  auto g = std::make_unique<nav::OccupancyGrid>();
  if (m.infos.empty()) return g;
  const Record& info = m.infos.back();
  g->geometry.width = static_cast<int>(info.f.at("width"));
  g->geometry.height = static_cast<int>(info.f.at("height"));
  g->geometry.resolution_m = info.f.at("resolution");
  g->geometry.origin_x_m = info.f.at("origin_x");
  g->geometry.origin_y_m = info.f.at("origin_y");
  for (const MapRun& run : m.runs) {
    if (run.frame < info.frame) continue;
    EXPECT_TRUE(g->geometry.contains(run.cx0, run.cy) &&
                g->geometry.contains(run.cx0 + run.length - 1, run.cy))
        << "run at row " << run.cy << " col " << run.cx0 << " length " << run.length;
    for (int cx = run.cx0; cx < run.cx0 + run.length; ++cx) {
      EXPECT_EQ(g->at(cx, run.cy), nav::kOccFree) << "cell " << cx << "," << run.cy << " twice";
      g->set(cx, run.cy, run.value);
    }
  }
  return g;
}

// Cells that differ between two grids of the same geometry.
int differing_cells(const nav::OccupancyGrid& a, const nav::OccupancyGrid& b) {
  int n = 0;
  for (int cy = 0; cy < a.geometry.height; ++cy) {
    for (int cx = 0; cx < a.geometry.width; ++cx) n += a.at(cx, cy) != b.at(cx, cy);
  }
  return n;
}

TEST(MapLog, LogDescriptionNamesBothMapFormatsWithUnits) {
  Rig r;
  LogDecoder dec(*r.ctl);
  const core::ParsedFormat& info = dec.format(kLogMapInfo);
  EXPECT_STREQ(info.name, "map_info");
  const char* info_fields[][2] = {{"width", "cells"}, {"height", "cells"}, {"resolution", "m"},
                                  {"origin_x", "m"},  {"origin_y", "m"},   {"goal_x", "m"},
                                  {"goal_y", "m"},    {"goal_yaw", "rad"}};
  ASSERT_EQ(info.n_fields, 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_STREQ(info.fields[i].name, info_fields[i][0]);
    EXPECT_STREQ(info.fields[i].unit, info_fields[i][1]);
  }
  const core::ParsedFormat& run = dec.format(kLogMapRun);
  EXPECT_STREQ(run.name, "map_run");
  const char* run_fields[][2] = {
      {"cy", "cell"}, {"cx0", "cell"}, {"length", "cells"}, {"value", ""}};
  ASSERT_EQ(run.n_fields, 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_STREQ(run.fields[i].name, run_fields[i][0]);
    EXPECT_STREQ(run.fields[i].unit, run_fields[i][1]);
  }
}

TEST(MapLog, RunsDecodedFromTheLogRebuildTheGridExactly) {
  Rig r;
  const auto grid = mixed_grid();
  ASSERT_EQ(r.ctl->set_map(*grid), nullptr);
  r.ctl->set_goal({2.0, 1.5, 0.25});
  LogDecoder dec(*r.ctl);
  MapRecords m;
  step_until_written(r, dec, m, 1000);
  ASSERT_FALSE(r.ctl->map_log().pending()) << "the map was not written in 1000 frames";
  ASSERT_EQ(m.infos.size(), 1u);
  const Record& info = m.infos[0];
  EXPECT_EQ(info.frame, 0u);  // in the first frame after set_map
  EXPECT_EQ(info.f.at("width"), 57);
  EXPECT_EQ(info.f.at("height"), 23);
  EXPECT_EQ(info.f.at("resolution"), 0.1);
  EXPECT_EQ(info.f.at("origin_x"), -1.3);
  EXPECT_EQ(info.f.at("origin_y"), 0.7);
  EXPECT_EQ(info.f.at("goal_x"), 2.0);
  EXPECT_EQ(info.f.at("goal_y"), 1.5);
  EXPECT_EQ(info.f.at("goal_yaw"), 0.25);
  const auto got = rebuild(m);
  EXPECT_EQ(differing_cells(*got, *grid), 0);
  // Runs are maximal: a run's neighbours in its row hold a different value.
  for (const MapRun& run : m.runs) {
    if (run.cx0 > 0) {
      EXPECT_NE(grid->at(run.cx0 - 1, run.cy), run.value);
    }
    if (run.cx0 + run.length < 57) {
      EXPECT_NE(grid->at(run.cx0 + run.length, run.cy), run.value);
    }
  }
  EXPECT_GT(m.frames, 1) << "the test map should need more than one frame";
  EXPECT_LE(m.max_runs_in_a_frame, kMapRunsPerFrame);
  EXPECT_FALSE(m.dropped);
  // Once written, the map is not written again.
  for (int i = 0; i < 50; ++i) {
    r.ctl->step(*r.in, *r.out);
    for (const Record& rec : dec.decode(*r.out)) {
      EXPECT_NE(rec.msg_id, kLogMapInfo);
      EXPECT_NE(rec.msg_id, kLogMapRun);
    }
  }
}

TEST(MapLog, WithoutAGoalTheGoalIsNaN) {
  Rig r;
  const auto grid = mixed_grid();
  ASSERT_EQ(r.ctl->set_map(*grid), nullptr);
  LogDecoder dec(*r.ctl);
  MapRecords m;
  step_until_written(r, dec, m, 1000);
  ASSERT_EQ(m.infos.size(), 1u);
  EXPECT_TRUE(std::isnan(m.infos[0].f.at("goal_x")));
  EXPECT_TRUE(std::isnan(m.infos[0].f.at("goal_y")));
  EXPECT_TRUE(std::isnan(m.infos[0].f.at("goal_yaw")));
  EXPECT_EQ(differing_cells(*rebuild(m), *grid), 0);
}

TEST(MapLog, WithoutAMapNothingIsWritten) {
  Rig r;
  r.ctl->set_goal({2.0, 1.5, 0.0});
  EXPECT_FALSE(r.ctl->map_log().pending());
  LogDecoder dec(*r.ctl);
  for (int i = 0; i < 200; ++i) {
    r.ctl->step(*r.in, *r.out);
    for (const Record& rec : dec.decode(*r.out)) {
      EXPECT_NE(rec.msg_id, kLogMapInfo);
      EXPECT_NE(rec.msg_id, kLogMapRun);
    }
  }
}

TEST(MapLog, ARefusedMapChangesNothing) {
  Rig r;
  auto bad = make_grid(nav::kMaxGridWidth + 1, 10, 0.05, 0.0, 0.0);
  EXPECT_NE(r.ctl->set_map(*bad), nullptr);
  EXPECT_FALSE(r.ctl->map_log().pending());
}

TEST(MapLog, ANewGoalStartsTheMapOverWithTheNewGoal) {
  Rig r;
  const auto grid = mixed_grid();
  ASSERT_EQ(r.ctl->set_map(*grid), nullptr);
  r.ctl->set_goal({2.0, 1.5, 0.0});
  LogDecoder dec(*r.ctl);
  MapRecords m;
  step_until_written(r, dec, m, 2);  // part of the map
  ASSERT_TRUE(r.ctl->map_log().pending());
  const std::size_t partial = m.runs.size();
  r.ctl->set_goal({3.0, 1.0, -0.5});
  step_until_written(r, dec, m, 1000);
  ASSERT_FALSE(r.ctl->map_log().pending());
  ASSERT_EQ(m.infos.size(), 2u);
  EXPECT_EQ(m.infos[1].frame, 2u);
  EXPECT_EQ(m.infos[1].f.at("goal_x"), 3.0);
  EXPECT_EQ(m.infos[1].f.at("goal_yaw"), -0.5);
  ASSERT_GT(m.runs.size(), partial);
  EXPECT_EQ(m.runs[partial].cy, 0);  // from the bottom row again
  EXPECT_EQ(m.runs[partial].cx0, 0);
  EXPECT_EQ(differing_cells(*rebuild(m), *grid), 0);  // the runs after the new map_info
}

// The densest map there is: 400 x 400 cells alternating occupied and unknown, every cell its
// own run (160000 runs). With a cycle record in every frame and a full 16-parameter commit
// every 100th frame, no frame's log area overflows and no record is ever dropped.
TEST(MapLog, WorstCaseCheckerboardNeverOverflowsTheLogArea) {
  Rig r;
  auto grid = make_grid(nav::kMaxGridWidth, nav::kMaxGridHeight, 0.05, 0.0, 0.0);
  for (int cy = 0; cy < nav::kMaxGridHeight; ++cy) {
    for (int cx = 0; cx < nav::kMaxGridWidth; ++cx) {
      grid->set(cx, cy, ((cx + cy) % 2) ? nav::kOccOccupied : nav::kOccUnknown);
    }
  }
  ASSERT_EQ(r.ctl->set_map(*grid), nullptr);
  r.ctl->set_goal({10.0, 10.0, 0.0});
  LogDecoder dec(*r.ctl);

  // Frame 0: a cycle record in every frame from now on.
  r.in->params.commit_id = 1;
  r.in->params.items.push_back(
      {static_cast<std::uint16_t>(core::ParamId::kLogCycleDivider), {core::ParamType::Int, 1.0}});
  // The batch for every 100th frame: 16 parameters outside log.* set to their defaults.
  core::FixedVector<core::ParamAssignment, core::kMaxParamBatch> batch;
  for (const core::ParamDef& d : core::kParamTable) {
    if (batch.full()) break;
    if (std::strncmp(d.name, "log.", 4) == 0) continue;
    batch.push_back({d.id, {d.type, d.def}});
  }
  ASSERT_EQ(batch.size(), core::kMaxParamBatch);

  MapRecords m;
  std::size_t param_changes = 0;
  std::uint32_t commit = 1;
  for (int frame = 0; frame < 20000 && r.ctl->map_log().pending(); ++frame) {
    if (frame > 0 && frame % 100 == 0) {
      r.in->params.commit_id = ++commit;
      r.in->params.items = batch;
    }
    r.ctl->step(*r.in, *r.out);
    r.in->params.commit_id = 0;
    r.in->params.items.clear();
    ++m.frames;
    ASSERT_LE(r.out->log.size(), kMaxLogBytes);
    ASSERT_EQ(r.out->telemetry.log_records_dropped, 0u) << "frame " << frame;
    const std::vector<Record> recs = dec.decode(*r.out);
    const auto count = [&](std::uint8_t id) {
      return static_cast<std::size_t>(
          std::count_if(recs.begin(), recs.end(), [&](const Record& x) { return x.msg_id == id; }));
    };
    ASSERT_EQ(count(kLogCycle), 1u) << "the map crowded out the cycle record in frame " << frame;
    param_changes += count(kLogParamChange);
    add_map_records(recs, m);
  }
  ASSERT_FALSE(r.ctl->map_log().pending()) << "the map was not written in 20000 frames";
  EXPECT_EQ(m.runs.size(), nav::kMaxCells);
  EXPECT_EQ(param_changes,
            1 + core::kMaxParamBatch * static_cast<std::size_t>((m.frames - 1) / 100));
  EXPECT_LE(m.max_runs_in_a_frame, kMapRunsPerFrame);
  EXPECT_EQ(differing_cells(*rebuild(m), *grid), 0);
}

// Scanning is bounded too: an empty 400 x 400 map with one occupied cell in the last corner
// takes as many frames as kMapCellsPerFrame (plus at most one row) allows.
TEST(MapLog, AnEmptyMapIsScannedInBoundedSlices) {
  Rig r;
  auto grid = make_grid(nav::kMaxGridWidth, nav::kMaxGridHeight, 0.05, 0.0, 0.0);
  grid->set(nav::kMaxGridWidth - 1, nav::kMaxGridHeight - 1, nav::kOccOccupied);
  ASSERT_EQ(r.ctl->set_map(*grid), nullptr);
  LogDecoder dec(*r.ctl);
  MapRecords m;
  step_until_written(r, dec, m, 1000);
  ASSERT_FALSE(r.ctl->map_log().pending());
  ASSERT_EQ(m.runs.size(), 1u);
  EXPECT_EQ(m.runs[0].cy, nav::kMaxGridHeight - 1);
  EXPECT_EQ(m.runs[0].cx0, nav::kMaxGridWidth - 1);
  EXPECT_EQ(m.runs[0].length, 1);
  const int cells = nav::kMaxGridWidth * nav::kMaxGridHeight;
  EXPECT_GE(m.frames, cells / (kMapCellsPerFrame + nav::kMaxGridWidth));
  EXPECT_LE(m.frames, cells / kMapCellsPerFrame + 1);
}

TEST(LogNames, FaultFlagsAreNamedBitByBit) {
  char b[128];
  EXPECT_STREQ(format_fault_flags(0, b, sizeof b), "none");
  EXPECT_STREQ(format_fault_flags(kFaultLraStateLost | kFaultBaseStopped, b, sizeof b),
               "LRA state lost, base stopped");
  EXPECT_STREQ(format_fault_flags(kFaultScanStale, b, sizeof b), "lidar scan stale");
  EXPECT_STREQ(format_fault_flags(1u << 9, b, sizeof b), "bit 9");
  char tiny[8];
  format_fault_flags(kFaultFraTorqueNonFinite, tiny, sizeof tiny);
  EXPECT_STREQ(tiny, "FRA tor");  // truncated, still terminated
}

TEST(LogNames, EveryNotificationHasItsOwnName) {
  std::set<std::string> names;
  for (int n = 0; n <= static_cast<int>(Notification::kBaseRunning); ++n) {
    const char* t = notification_name(static_cast<Notification>(n));
    ASSERT_NE(t, nullptr) << n;
    EXPECT_TRUE(names.insert(t).second) << t;
  }
  EXPECT_EQ(notification_name(static_cast<Notification>(200)), nullptr);
}

// The lidar layer's log: one pass writes exactly the marked cells, in bounded slices, never
// before kObstacleFirstPassFrame, and the next pass comes kObstaclePassFrames later.
TEST(ObstacleLog, APassWritesExactlyTheCellsTheLidarMarkedInBoundedSlices) {
  auto map = std::make_unique<nav::OccupancyGrid>();
  map->geometry.resolution_m = 0.05;
  map->geometry.width = 160;
  map->geometry.height = 100;
  for (int cy = 0; cy < 100; ++cy) {
    for (int cx = 0; cx < 160; ++cx) map->set(cx, cy, nav::kOccFree);
  }
  auto cm = std::make_unique<nav::Costmap>();
  cm->configure(nav::NavConfig{}, 0.375);
  ASSERT_EQ(cm->set_static_map(*map), nullptr);
  nav::WorkBudget b{1000000000};
  cm->step(b);
  nav::LidarRanges ranges{};
  for (int i = 0; i < 60; ++i) ranges[static_cast<std::size_t>(i)] = 1.5f;
  for (int i = 170; i < 200; ++i) ranges[static_cast<std::size_t>(i)] = 2.0f;
  cm->start_scan(ranges, nav::Pose2{4.0, 2.5, 0.3});
  b.remaining = 1000000000;
  cm->step(b);
  ASSERT_FALSE(cm->busy());
  std::set<std::pair<int, int>> marked, logged;
  for (int cy = 0; cy < 100; ++cy) {
    for (int cx = 0; cx < 160; ++cx) {
      if (cm->obstacle_marked(cx, cy)) marked.insert({cx, cy});
    }
  }
  ASSERT_GT(marked.size(), 20u);

  ObstacleLog ol;
  std::set<std::uint32_t> passes;
  auto run_frame = [&](std::uint64_t frame) {
    std::uint8_t buf[kMaxLogBytes];
    core::LogRecordWriter w(buf, sizeof buf);
    ol.write(w, frame, sizeof buf, *cm);
    EXPECT_EQ(w.dropped(), 0u);
    int runs = 0;
    for (std::size_t at = 0; at + core::kRecordHeaderSize <= w.size(); ++runs) {
      const std::size_t len = static_cast<std::size_t>(buf[at + 2] | (buf[at + 3] << 8));
      EXPECT_EQ(core::kRecordHeaderSize + len, kObstacleRunRecordBytes);
      EXPECT_EQ(buf[at + 1], kLogObstacleRun);
      core::ByteReader r(buf + at + core::kRecordHeaderSize, len);
      EXPECT_EQ(r.u64(), frame);
      passes.insert(r.u32());
      const int cy = static_cast<int>(r.u32()), cx0 = static_cast<int>(r.u32());
      const int n = static_cast<int>(r.u32());
      for (int cx = cx0; cx < cx0 + n; ++cx) EXPECT_TRUE(logged.insert({cx, cy}).second);
      at += core::kRecordHeaderSize + len;
    }
    EXPECT_LE(runs, kMapRunsPerFrame);
    return w.size();
  };
  for (std::uint64_t f = 0; f < kObstacleFirstPassFrame; ++f) ASSERT_EQ(run_frame(f), 0u);
  std::uint64_t f = kObstacleFirstPassFrame;
  for (; ol.active() || f == kObstacleFirstPassFrame; ++f) run_frame(f);
  EXPECT_EQ(logged, marked);
  EXPECT_EQ(passes, std::set<std::uint32_t>{1});
  EXPECT_LT(f - kObstacleFirstPassFrame, 10u);  // 16,000 cells in slices of about 4096
  for (; f < kObstacleFirstPassFrame + kObstaclePassFrames; ++f) ASSERT_EQ(run_frame(f), 0u);
  logged.clear();
  for (bool first = true; ol.active() || first; ++f, first = false) run_frame(f);
  EXPECT_EQ(logged, marked);
  EXPECT_EQ(ol.passes(), 2u);
}

}  // namespace
}  // namespace harmoni::app
