#pragma once
// Reading a firmware log for the host tools (format in firmware/core/log_format.hpp): every
// record decoded by its format record, up to the first damage; the map the controller logged.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "firmware/core/log_format.hpp"
#include "firmware/core/log_reader.hpp"

namespace harmoni::cli {

// "harmoni log: MESSAGE" on stderr.
void log_err(const std::string& m);

struct Row {
  std::uint64_t frame = 0;
  std::vector<double> v;
};

// A dropout record: from `first` on, `lost` frames lost their records (frames without records
// are not counted); logging resumed with the records of frame `resume`, the next data record in
// the file (kNoResume when none follows).
struct Dropout {
  static constexpr std::uint64_t kNoResume = UINT64_MAX;
  std::uint64_t first = 0;
  std::uint32_t lost = 0;
  std::uint64_t resume = kNoResume;
};

struct Decoded {
  std::size_t file_size = 0;
  core::LogHeader header;
  std::map<int, core::ParsedFormat> formats;
  std::map<int, std::vector<Row>> rows;
  std::vector<std::pair<std::string, double>> params;  // the snapshot
  std::vector<Dropout> dropouts;
  std::uint64_t bad_records = 0;  // data records that do not match their format
  core::LogStatus status = core::LogStatus::kOk;
  std::size_t error_offset = 0;
  std::size_t blocks = 0;
  bool damaged() const { return status != core::LogStatus::kEnd; }
  std::string damage() const {
    return std::string(core::log_status_text(status)) + " at byte " + std::to_string(error_offset) +
           " of " + std::to_string(file_size);
  }
};

// The controller's static map as the log carries it (firmware/app/cycle_log.hpp): the last
// map_info record and the map_run records from its frame on. Free cells have no runs.
// The largest map the host tools take from a log: 2000 x 2000 cells (the planner's grid is
// 400 x 400); a map_info record claiming more is reported, not allocated for.
inline constexpr int kMaxLogMapSide = 2000;
inline constexpr std::size_t kMaxLogMapCells = 4000000;

struct LogMap {
  struct Run {
    int cy = 0, cx0 = 0, length = 0, value = 0;
  };
  int width = 0, height = 0;
  double resolution_m = 0, origin_x_m = 0, origin_y_m = 0;
  double goal_x_m = NAN, goal_y_m = NAN, goal_yaw_rad = NAN;
  std::vector<Run> runs;
  // The cells the lidar marked (obstacle_run records, every pass after the map), each cell once;
  // value: in how many of the seen_passes it was marked.
  std::vector<Run> seen;
  std::uint32_t seen_passes = 0;
  std::uint64_t first_frame = 0, last_frame = 0;  // the frames the map was written in
  std::size_t bad_runs = 0;                       // outside the map's geometry, not drawn
  std::string refused;  // find_map returned false on a map_info it would not take: why

  bool has_goal() const { return std::isfinite(goal_x_m) && std::isfinite(goal_y_m); }
  double width_m() const { return width * resolution_m; }
  double height_m() const { return height * resolution_m; }
};

std::string decode(const std::string& path, Decoded& d);
int field_index(const core::ParsedFormat& pf, const char* name);
const core::ParsedFormat* find_format(const Decoded& d, const char* name);
const std::vector<Row>& rows_of(const Decoded& d, const core::ParsedFormat& pf);
// A cell count or index read from a log; false if it is no such thing (a damaged field).
bool cell_number(double v, int& out);
// False when the log has no usable map_info record (older logs, runs without a map); when the
// record is there but claims more than kMaxLogMapSide per side, m.refused says so.
bool find_map(const Decoded& d, LogMap& m);
std::string map_summary(const LogMap& m);
std::string column_name(const core::ParsedField& f);
std::string number(double v, core::FieldType t);

}  // namespace harmoni::cli
