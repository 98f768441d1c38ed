#include "hal/ydlidar/ydlidar_scan.hpp"

#include <cmath>

namespace harmoni::hal::ydlidar {

Point packet_point(const Packet& p, std::size_t i) {
  Point pt;
  const double d_mm = static_cast<double>(p.samples[i]) / 4.0;
  double a = first_level_angle_deg(p.fsa, p.lsa, i, p.lsn);
  if (d_mm > 0.0) a += angle_correction_deg(d_mm);
  pt.angle_deg = static_cast<float>(wrap_360(a));
  if (pt.angle_deg >= 360.0f) pt.angle_deg = 0.0f;  // a float rounding up to 360
  pt.range_m = static_cast<float>(d_mm / 1000.0);
  return pt;
}

void Assembler::reset() {
  if (started_ && cur_.count > 0) ++stats_.partial;
  started_ = false;
  overflow_ = false;
  cur_.count = 0;
  cur_.valid = 0;
}

void Assembler::append(const Packet& p) {
  for (std::size_t i = 0; i < p.lsn; ++i) {
    if (cur_.count >= kMaxRevolutionPoints) {
      overflow_ = true;
      return;
    }
    const Point pt = packet_point(p, i);
    cur_.points[cur_.count++] = pt;
    if (pt.range_m > 0.0f) ++cur_.valid;
  }
}

bool Assembler::add(const Packet& p, std::uint64_t now_ns, Revolution& out) {
  bool published = false;
  if (p.zero()) {
    if (!started_) {
      if (cur_.count > 0) ++stats_.partial;
    } else if (overflow_ || cur_.count < kMinRevolutionPoints) {
      ++stats_.implausible;
    } else if (cur_.valid < 2) {
      ++stats_.no_returns;
    } else {
      cur_.seq = ++seq_;
      cur_.capture_ns = now_ns;
      out.seq = cur_.seq;
      out.capture_ns = cur_.capture_ns;
      out.count = cur_.count;
      out.valid = cur_.valid;
      for (std::uint32_t i = 0; i < cur_.count; ++i) out.points[i] = cur_.points[i];
      ++stats_.revolutions;
      published = true;
    }
    started_ = true;
    overflow_ = false;
    cur_.count = 0;
    cur_.valid = 0;
  }
  append(p);
  return published;
}

void bin_revolution(const Revolution& r, app::LidarScan& out) {
  for (float& v : out.range_m) v = 0.0f;
  for (std::uint32_t i = 0; i < r.count && i < kMaxRevolutionPoints; ++i) {
    const Point& pt = r.points[i];
    if (!(pt.range_m > 0.0f)) continue;
    const double ccw = 360.0 - static_cast<double>(pt.angle_deg);
    long beam = std::lround(ccw);
    beam %= static_cast<long>(app::kLidarBeams);
    if (beam < 0) beam += static_cast<long>(app::kLidarBeams);
    float& slot = out.range_m[static_cast<std::size_t>(beam)];
    if (slot == 0.0f || pt.range_m < slot) slot = pt.range_m;
  }
}

}  // namespace harmoni::hal::ydlidar
