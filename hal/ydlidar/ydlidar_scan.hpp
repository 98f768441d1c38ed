#pragma once
// Revolutions from scan packets (reference §5, §8): the assembler collects corrected points
// between zero packets, and a revolution is binned into the core's LidarScan. Pure and
// allocation-free; the capture time is whatever clock the caller passes in.
#include <cstddef>
#include <cstdint>

#include "firmware/app/cycle_io.hpp"
#include "hal/ydlidar/ydlidar_protocol.hpp"

namespace harmoni::hal::ydlidar {

// 5000 samples/s at 6 Hz is 833 points; the buffer covers it with margin (reference §1).
inline constexpr std::size_t kMaxRevolutionPoints = 1024;
// Fewer points than this is not a whole revolution (a motor far too fast, or packets lost): at
// the X4's fastest 12 Hz a revolution has 417.
inline constexpr std::uint32_t kMinRevolutionPoints = 200;

struct Point {
  float angle_deg = 0.0f;  // clockwise, corrected, in [0, 360)
  float range_m = 0.0f;    // 0 = no return
};

struct Revolution {
  std::uint64_t seq = 0;         // 1, 2, ... per published revolution
  std::uint64_t capture_ns = 0;  // when its closing zero packet arrived (the caller's clock)
  std::uint32_t count = 0;       // points, valid or not
  std::uint32_t valid = 0;       // points with a return
  Point points[kMaxRevolutionPoints];
};

struct AssemblerStats {
  std::uint64_t revolutions = 0;  // published
  std::uint64_t partial = 0;      // discarded: the first after a reset
  std::uint64_t implausible = 0;  // discarded: too few or too many points
  std::uint64_t no_returns = 0;   // discarded: fewer than 2 valid points (laser fault, stall)
};

// A point of a packet: the first-level angle, then the X4's correction for returns, wrapped into
// [0, 360) (reference §5); range in metres, 0 for no return.
Point packet_point(const Packet& p, std::size_t i);

class Assembler {
 public:
  // Adds a packet received at now_ns. True when it closed a revolution that passed the checks:
  // `out` holds it (out is written only then). A zero packet closes the current revolution and
  // its own sample starts the next.
  bool add(const Packet& p, std::uint64_t now_ns, Revolution& out);
  // After a start, a reopen or a long gap: the revolution in progress is partial; drop it.
  void reset();
  const AssemblerStats& stats() const { return stats_; }

 private:
  void append(const Packet& p);
  Revolution cur_;
  bool started_ = false;  // a zero packet was seen since the reset
  bool overflow_ = false;
  std::uint64_t seq_ = 0;
  AssemblerStats stats_;
};

// Bins a revolution into the core's beams: beam i at i degrees counter-clockwise from the
// lidar's 0 (the X4 measures clockwise), the nearest return within half a degree, 0 where none.
void bin_revolution(const Revolution& r, app::LidarScan& out);

}  // namespace harmoni::hal::ydlidar
