#pragma once
// The pieces of the `harmoni log report` page (log_report.cpp puts them together), drawn with the
// SVG kit of svg_plot.hpp:
//   log_report_tables.cpp   names for the numbers in the records; records as tables
//   log_report_summary.cpp  the summary table; which cycle columns a figure spec names
//   log_report_figures.cpp  the map with the trajectories, the mode timeline, the flags strip
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/core/log_format.hpp"
#include "host/cli/log_decode.hpp"
#include "host/cli/svg_plot.hpp"

namespace harmoni::cli::report {

// ---- names for the numbers in the records (log_report_tables.cpp)

// An integral value in [0, max], else -1 (a damaged field or one from another build).
int small_int(double v, double max);
// A value modes::mode_name names.
bool is_mode(int m);
std::string mode_label(double v);
// Fault flags fill a u32; small_int() cannot hold every one.
bool is_u32(double v);
// "0x00000010 (base stopped)": the bits by name, from the firmware's FaultFlag constants.
std::string fault_label(double v);

// A heading and the message's records as a table, "" if the log has no such message.
std::string table_section(const Decoded& d, const char* heading, const char* message);

// ---- the summary (log_report_summary.cpp)

// "q_lra_3" -> "q_lra"; "base_x" -> "base_x".
std::string group_of(const std::string& field);
// The fields a spec names: one column by name, or a numbered family ("tau_lra_*").
std::vector<int> spec_columns(const core::ParsedFormat& pf, const char* spec);
// The session at a glance: how long, in which modes, faults, the peaks a person looks for.
std::string summary_section(const Decoded& d, const core::ParsedFormat* cycle,
                            const svg::TimeAxis& ta);

// ---- figures (log_report_figures.cpp)

// The mode timeline from ta.spans: one row per mode the firmware names (and any other value the
// log holds).
std::string mode_timeline(const svg::TimeAxis& ta);

struct Lane {
  std::string name;
  const std::vector<double>* y = nullptr;
  bool hex = false;  // fault flags: the value written into its spans
};
// The flags strip: one thin lane per flag, shaded where it is non-zero.
std::string flag_strip(const std::vector<double>& t, const std::vector<Lane>& lanes,
                       const svg::TimeAxis& ta);

struct Track {
  std::string name;
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  const std::vector<char>* valid = nullptr;  // drawn where set; null: every sample
  const std::vector<double>* t = nullptr;    // the samples' times: no line across a dropout
};
// The map view, equal axes so a trajectory keeps its shape: with a map, the plot spans the
// whole map and draws it (cells, the lidar's marks, the goal) under the tracks.
std::string map_plot(const std::string& title, const std::vector<Track>& tracks, const LogMap* map,
                     const svg::TimeAxis& ta);

}  // namespace harmoni::cli::report
