#pragma once
// The YDLidar X4 serial protocol (../shared/reference/ydlidar-x4.md): a pure, allocation-free
// byte parser for the scan stream (header hunt, header checks, XOR check code, resynchronisation
// after garbage or a truncated packet) and for the command responses (the 7-byte descriptor and
// its payload). No I/O, no clocks: the driver (ydlidar_driver.hpp) and the fuzz target feed bytes.
#include <cstddef>
#include <cstdint>

namespace harmoni::hal::ydlidar {

// Commands (host -> lidar), two bytes each, no payload (reference §2).
inline constexpr std::uint8_t kCmdSync = 0xA5;
inline constexpr std::uint8_t kCmdScan = 0x60;
inline constexpr std::uint8_t kCmdStop = 0x65;
inline constexpr std::uint8_t kCmdInfo = 0x90;
inline constexpr std::uint8_t kCmdHealth = 0x91;
inline constexpr std::uint8_t kCmdHealthAlt = 0x92;  // what every SDK sends (reference §2)

// Response type codes (reference §3).
inline constexpr std::uint8_t kTypeInfo = 0x04;
inline constexpr std::uint8_t kTypeHealth = 0x06;
inline constexpr std::uint8_t kTypeScan = 0x81;
inline constexpr std::uint8_t kModelX4 = 6;

// Scan packets (reference §4).
inline constexpr std::uint16_t kPacketHeader = 0x55AA;  // bytes AA 55
inline constexpr std::size_t kHeaderBytes = 10;
inline constexpr std::size_t kMaxSamples = 80;  // the SDK's TRI_PACKMAXNODES
inline constexpr std::size_t kMaxPacketBytes = kHeaderBytes + 2 * kMaxSamples;

struct Packet {
  std::uint8_t ct = 0;   // bit 0: zero packet (first of a revolution)
  std::uint8_t lsn = 0;  // sample count
  std::uint16_t fsa = 0, lsa = 0, cs = 0;
  std::uint16_t samples[kMaxSamples] = {};  // quarter millimetres, 0 = no return
  bool zero() const { return (ct & 1u) != 0; }
};

// XOR of the packet's little-endian 16-bit words except the check code itself (reference §6).
// `bytes` holds a whole packet: kHeaderBytes + 2 * LSN bytes.
std::uint16_t check_code(const std::uint8_t* bytes, std::size_t n);

struct ParserStats {
  std::uint64_t packets = 0;        // good packets emitted
  std::uint64_t zero_packets = 0;   // of which zero packets
  std::uint64_t bad_checks = 0;     // packets dropped for a wrong check code
  std::uint64_t bad_headers = 0;    // AA 55 followed by an impossible header
  std::uint64_t resyncs = 0;        // times the stream lost sync (garbage after a good packet)
  std::uint64_t dropped_bytes = 0;  // bytes that belonged to no good packet
};

// The scan-stream parser. Hunts for AA 55, checks the header before trusting LSN (1 <= LSN <= 80,
// FSA and LSA bit 0 set, LSN = 1 in a zero packet), then the check code. On any rejection the hunt
// restarts at the byte after the rejected AA (a truncated packet followed by a good one loses only
// itself). Partial packets are kept across feeds in a fixed buffer.
class Parser {
 public:
  // Feeds n bytes; on_packet(const Packet&) is called for each good packet, in order.
  template <typename OnPacket>
  void feed(const std::uint8_t* data, std::size_t n, OnPacket&& on_packet) {
    for (std::size_t i = 0; i < n; ++i) {
      buf_[len_++] = data[i];
      settle(on_packet);
    }
  }
  // Drops a partial packet (a timeout or a reopen): its bytes count as dropped.
  void reset();
  const ParserStats& stats() const { return stats_; }
  std::size_t buffered() const { return len_; }

 private:
  enum class Verdict { kIncomplete, kBad, kBadCheck, kComplete };
  Verdict classify(std::size_t& packet_len) const;
  void drop(std::size_t n);
  void decode(Packet& p) const;

  template <typename OnPacket>
  void settle(OnPacket& on_packet) {
    while (len_ > 0) {
      std::size_t n = 0;
      const Verdict v = classify(n);
      if (v == Verdict::kIncomplete) return;
      if (v == Verdict::kComplete) {
        decode(packet_);
        ++stats_.packets;
        if (packet_.zero()) ++stats_.zero_packets;
        in_sync_ = true;
        shift(n);
        on_packet(static_cast<const Packet&>(packet_));
        continue;
      }
      if (v == Verdict::kBadCheck) ++stats_.bad_checks;
      if (v == Verdict::kBad && len_ >= kHeaderBytes) ++stats_.bad_headers;
      drop(1);  // restart the hunt at the byte after the rejected AA
    }
  }
  void shift(std::size_t n);

  std::uint8_t buf_[kMaxPacketBytes] = {};
  std::size_t len_ = 0;
  bool in_sync_ = false;
  Packet packet_;
  ParserStats stats_;
};

// Command responses: the descriptor A5 5A, u32 LE (bits 0-29 length, 30-31 mode), type, then
// `length` payload bytes (info and health; the scan descriptor has none that frame anything).
inline constexpr std::size_t kDescriptorBytes = 7;
inline constexpr std::size_t kMaxResponsePayload = 32;

struct Response {
  std::uint8_t type = 0;
  std::uint8_t mode = 0;        // 0 single, 1 continuous
  std::uint32_t length = 0;     // as declared
  std::size_t payload_len = 0;  // bytes in payload (0 for the scan descriptor)
  std::uint8_t payload[kMaxResponsePayload] = {};
};

class ResponseParser {
 public:
  // One byte; true when a whole response is in `out`. A continuous (mode 1) response ends at its
  // descriptor. A declared length above kMaxResponsePayload is refused (the hunt restarts).
  bool feed(std::uint8_t b, Response& out);
  void reset() { len_ = 0; }

 private:
  std::uint8_t buf_[kDescriptorBytes + kMaxResponsePayload] = {};
  std::size_t len_ = 0;
};

struct DeviceInfo {
  std::uint8_t model = 0;
  std::uint8_t firmware_major = 0, firmware_minor = 0;
  std::uint8_t hardware = 0;
  std::uint8_t serial[16] = {};
};
struct DeviceHealth {
  std::uint8_t status = 0;  // 0 ok, 1 warning, 2 error
  std::uint16_t error_code = 0;
};
// Decode the info (type 0x04, 20 bytes) and health (type 0x06, 3 bytes) payloads; false if the
// response is not one.
bool decode_info(const Response& r, DeviceInfo& out);
bool decode_health(const Response& r, DeviceHealth& out);

// Angles (reference §5). First level: the angle of sample i of n from FSA to LSA, degrees,
// not wrapped (it can exceed 360 across the wrap). Second level: the X4's distance-dependent
// correction, degrees, for d_mm > 0.
double first_level_angle_deg(std::uint16_t fsa, std::uint16_t lsa, std::size_t i, std::size_t n);
double angle_correction_deg(double d_mm);
double wrap_360(double deg);

// Building packets and responses (the emulator, the tests and the fuzz seeds). Returns the bytes
// written to out (kHeaderBytes + 2 * n), 0 if n is 0 or above kMaxSamples. FSA and LSA are given
// in degrees; the check code is computed unless bad_check (then it is deliberately wrong).
std::size_t encode_packet(bool zero, double fsa_deg, double lsa_deg, const std::uint16_t* samples,
                          std::size_t n, std::uint8_t* out, bool bad_check = false);
std::size_t encode_descriptor(std::uint8_t type, std::uint8_t mode, std::uint32_t length,
                              std::uint8_t* out);
std::uint16_t angle_field(double deg);  // (deg * 64) << 1 | 1

}  // namespace harmoni::hal::ydlidar
