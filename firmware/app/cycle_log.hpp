#pragma once
// The firmware's log messages: their formats (field names with units) and the functions that
// write one record each, plus MapLog, which writes the static map over several frames. Host
// tools decode them from the format records alone.
#include <cstddef>
#include <cstdint>

#include "firmware/app/cycle_io.hpp"
#include "firmware/core/log_format.hpp"
#include "firmware/nav/costmap.hpp"
#include "firmware/nav/nav_types.hpp"

namespace harmoni::app {

// Log message ids (stable: host tools decode by these).
enum LogMsg : std::uint8_t {
  kLogCycle = 1,
  kLogParamChange = 2,
  kLogEvent = 3,
  kLogMode = 4,
  kLogMapInfo = 5,
  kLogMapRun = 6,
  kLogObstacleRun = 7,
};

const core::LogFormat& cycle_format();
const core::LogFormat& param_change_format();
const core::LogFormat& event_format();
const core::LogFormat& mode_format();
const core::LogFormat& map_info_format();
const core::LogFormat& map_run_format();
const core::LogFormat& obstacle_run_format();

// Whole records, what a writer must have room for: header, frame, then the fields (map_info:
// 2 u32 and 6 f64; map_run: 3 u32 and a u8).
inline constexpr std::size_t kMapInfoRecordBytes = core::kRecordHeaderSize + 8 + 56;
inline constexpr std::size_t kMapRunRecordBytes = core::kRecordHeaderSize + 8 + 13;
inline constexpr std::size_t kObstacleRunRecordBytes = core::kRecordHeaderSize + 8 + 16;

// The cycle record: the columns of cycle.csv (issue 8).
void log_cycle(core::LogRecordWriter& log, std::uint64_t frame, const CycleInput& in,
               const CycleOutput& out);
void log_param_change(core::LogRecordWriter& log, std::uint64_t frame, std::uint16_t id,
                      double value);
void log_event(core::LogRecordWriter& log, std::uint64_t frame, Notification n,
               std::uint32_t fault_flags);
void log_mode_change(core::LogRecordWriter& log, std::uint64_t frame, std::uint8_t from,
                     std::uint8_t to, std::uint8_t reason);
// The map's geometry and the goal pose (NaN when none is set).
void log_map_info(core::LogRecordWriter& log, std::uint64_t frame, const nav::GridGeometry& g,
                  bool has_goal, const nav::Pose2& goal);
// Cells cx0 .. cx0 + length - 1 of row cy all hold `value` (never kOccFree).
void log_map_run(core::LogRecordWriter& log, std::uint64_t frame, int cy, int cx0, int length,
                 std::uint8_t value);

// Cells cx0 .. cx0 + length - 1 of row cy were marked by the lidar in pass `pass`.
void log_obstacle_run(core::LogRecordWriter& log, std::uint64_t frame, std::uint32_t pass, int cy,
                      int cx0, int length);

// At most this many map_run records per frame, and about this many cells scanned (one row
// more at most), so the map costs fixed work per frame however dense it is.
inline constexpr int kMapRunsPerFrame = 32;
inline constexpr int kMapCellsPerFrame = 4096;

// A resumable row-major scan of a grid into runs of equal cells, bottom row first, with the
// per-frame bounds above: at most kMapRunsPerFrame runs written and about kMapCellsPerFrame
// cells scanned per call. Runs whose value is `skip` are passed over; each written run needs
// `record_bytes` of the room left, and a run that does not fit leads the next call.
class GridRunScan {
 public:
  void restart() {
    cx_ = 0;
    cy_ = 0;
  }
  bool done(int height) const { return cy_ >= height; }

  // value(cx, cy) -> std::uint8_t; emit(cy, cx0, length, value) writes one record.
  template <typename Value, typename Emit>
  void step(int width, int height, std::uint8_t skip, std::size_t record_bytes,
            std::size_t room_bytes, Value&& value, Emit&& emit) {
    int runs = 0;
    int cells = 0;
    while (cy_ < height && runs < kMapRunsPerFrame && cells < kMapCellsPerFrame) {
      const std::uint8_t v = value(cx_, cy_);
      int end = cx_ + 1;
      while (end < width && value(end, cy_) == v) ++end;
      if (v != skip) {
        if (room_bytes < record_bytes) return;
        emit(cy_, cx_, end - cx_, v);
        room_bytes -= record_bytes;
        ++runs;
      }
      cells += end - cx_;
      cx_ = end;
      if (cx_ == width) {
        cx_ = 0;
        ++cy_;
      }
    }
  }

 private:
  int cx_ = 0;  // the next cell to scan
  int cy_ = 0;
};

// The static map the controller was given, written into the log as one map_info record and
// then its non-free runs row by row, bottom row first, in the frames after set_map(). Free
// cells are not written. A new map or goal starts the map over with a new map_info record, so
// a reader takes the runs after the last map_info.
class MapLog {
 public:
  void set_map(const nav::OccupancyGrid& map);  // copies it
  void set_goal(const nav::Pose2& goal);
  // Writes the next records that fit in `room_bytes` of this frame's log area, never more.
  void write(core::LogRecordWriter& log, std::uint64_t frame, std::size_t room_bytes);
  // True while part of the map has not been written.
  bool pending() const { return pending_; }

 private:
  void restart();

  nav::OccupancyGrid map_{};
  bool has_map_ = false;
  bool has_goal_ = false;
  nav::Pose2 goal_{};
  bool pending_ = false;
  bool info_written_ = false;
  GridRunScan scan_;
};

// The costmap's lidar layer (the cells the lidar marked as obstacles), written into the log in
// passes: a pass starts at kObstacleFirstPassFrame and then every kObstaclePassFrames frames
// while the costmap has a map, and writes
// the marked runs row by row with the map's per-frame bounds, in the room the frame's other
// records left. A reader shows what the robot saw, e.g. the union of the passes.
inline constexpr std::uint64_t kObstaclePassFrames = 5000;
inline constexpr std::uint64_t kObstacleFirstPassFrame = 1000;  // after the first scans

class ObstacleLog {
 public:
  void write(core::LogRecordWriter& log, std::uint64_t frame, std::size_t room_bytes,
             const nav::Costmap& costmap);
  std::uint32_t passes() const { return pass_; }
  bool active() const { return active_; }

 private:
  bool active_ = false;
  std::uint32_t pass_ = 0;
  std::uint64_t next_pass_frame_ = kObstacleFirstPassFrame;
  GridRunScan scan_;
};

}  // namespace harmoni::app
