// libFuzzer target for the YDLidar X4 byte parser (hal/ydlidar/ydlidar_protocol, _scan): the
// input is the serial stream, cut into reads whose sizes come from the stream itself. Every
// byte ends up in a good packet, counted as dropped, or still buffered; every packet emitted has
// a header the parser promises (1..80 samples, check bits) and a check code that matches; every
// point of a published revolution has an angle in [0, 360) and a finite, non-negative range.
// The response parser gets the same bytes. Build with clang (tests/fuzz); the default suite runs
// the same entry point through mutation_main.cpp.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hal/ydlidar/ydlidar_protocol.hpp"
#include "hal/ydlidar/ydlidar_scan.hpp"

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni::hal::ydlidar;
  static auto* rev = new Revolution();
  static auto* scan = new harmoni::app::LidarScan();
  Parser parser;
  Assembler assembler;
  std::size_t in_packets = 0;
  std::uint64_t t = 0;
  std::size_t off = 0;
  while (off < size) {
    // A read of 1..64 bytes, its size from the byte before it.
    const std::size_t chunk = 1 + (off > 0 ? data[off - 1] % 64 : 0);
    const std::size_t n = chunk < size - off ? chunk : size - off;
    parser.feed(data + off, n, [&](const Packet& p) {
      check(p.lsn >= 1 && p.lsn <= kMaxSamples);
      check((p.fsa & 1u) != 0 && (p.lsa & 1u) != 0);
      check(!p.zero() || p.lsn == 1);
      std::uint8_t again[kMaxPacketBytes];
      const std::size_t len = kHeaderBytes + 2u * p.lsn;
      in_packets += len;
      // The packet as it was on the wire: its check code must be the XOR of its words.
      again[0] = 0xAA;
      again[1] = 0x55;
      again[2] = p.ct;
      again[3] = p.lsn;
      again[4] = static_cast<std::uint8_t>(p.fsa & 0xFF);
      again[5] = static_cast<std::uint8_t>(p.fsa >> 8);
      again[6] = static_cast<std::uint8_t>(p.lsa & 0xFF);
      again[7] = static_cast<std::uint8_t>(p.lsa >> 8);
      again[8] = again[9] = 0;
      for (std::size_t i = 0; i < p.lsn; ++i) {
        again[kHeaderBytes + 2 * i] = static_cast<std::uint8_t>(p.samples[i] & 0xFF);
        again[kHeaderBytes + 2 * i + 1] = static_cast<std::uint8_t>(p.samples[i] >> 8);
      }
      check(check_code(again, len) == p.cs);
      if (assembler.add(p, ++t, *rev)) {
        check(rev->count >= kMinRevolutionPoints && rev->count <= kMaxRevolutionPoints);
        check(rev->valid >= 2 && rev->valid <= rev->count);
        for (std::uint32_t i = 0; i < rev->count; ++i) {
          const Point& pt = rev->points[i];
          check(pt.angle_deg >= 0.0f && pt.angle_deg < 360.0f);
          check(std::isfinite(pt.range_m) && pt.range_m >= 0.0f);
        }
        bin_revolution(*rev, *scan);
        for (float r : scan->range_m) check(std::isfinite(r) && r >= 0.0f);
      }
    });
    off += n;
  }
  const ParserStats& s = parser.stats();
  check(in_packets + s.dropped_bytes + parser.buffered() == size);
  check(s.zero_packets <= s.packets);
  check(parser.buffered() < kMaxPacketBytes);

  ResponseParser rp;
  Response r;
  for (std::size_t i = 0; i < size; ++i) {
    if (!rp.feed(data[i], r)) continue;
    check(r.payload_len <= kMaxResponsePayload);
    check(r.mode != 0 || r.payload_len == r.length);
    DeviceInfo info;
    DeviceHealth health;
    (void)decode_info(r, info);
    (void)decode_health(r, health);
  }
  return 0;
}
