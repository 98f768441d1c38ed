#pragma once
// Recorded input traces: every CycleInput of a run, so the same core can be fed the same frames
// again (DESIGN §4, replay backend).
//
//   file   := "HRMNTR2\0" u16 codec_version u32 frame_count init u32 crc32(header, init)
//             record*                                       (trace format 2)
//   init   := u8 flags (1: map, 2: goal) [goal: 3 f64] [map: i32 w, i32 h, 3 f64 (res, origin),
//             w*h cells] — the Controller's init-time inputs, so a replay starts the same way
// Format 1 ("HRMNTRC\0", no CRC over the header and init) is refused with a sentence saying so.
// frame_count is checked against the file's length before anything is allocated for it, and a
// trace file is read only up to kMaxTraceBytes.
//   record := u32 len, encoded CycleInput (cycle_codec), u32 crc32(encoded)
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/nav/nav_types.hpp"

namespace harmoni::hal {

// The largest trace read: 4 GiB (harmoni trace synth's 10^7 frames are about 3.8 GB).
inline constexpr std::size_t kMaxTraceBytes = std::size_t{4} << 30;

// What the Controller was given at init (Controller::set_map / set_goal).
struct TraceInit {
  std::shared_ptr<const nav::OccupancyGrid> map;  // null: no map
  bool has_goal = false;
  nav::Pose2 goal;
};

class TraceWriter {
 public:
  void set_init(const TraceInit& init) { init_ = init; }
  const TraceInit& init() const { return init_; }
  // Starts an empty trace in memory; save() writes it out.
  void append(const app::CycleInput& in);
  std::size_t frames() const { return frames_; }
  const std::vector<std::uint8_t>& bytes() const { return body_; }
  // Returns an empty string on success, else what went wrong.
  std::string save(const std::string& path) const;

 private:
  TraceInit init_;
  std::vector<std::uint8_t> body_;
  std::uint32_t frames_ = 0;
};

struct Trace {
  TraceInit init;
  std::vector<app::CycleInput> frames;
};

// Loads a whole trace. Returns an empty string on success, else a sentence naming the file and
// the frame where it is damaged (the frames before it are still in `out`).
std::string load_trace(const std::string& path, Trace& out);
std::string parse_trace(const std::vector<std::uint8_t>& bytes, Trace& out);
std::vector<std::uint8_t> serialize_trace(const TraceWriter& w);

}  // namespace harmoni::hal
