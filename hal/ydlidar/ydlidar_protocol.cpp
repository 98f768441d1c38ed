#include "hal/ydlidar/ydlidar_protocol.hpp"

#include <cmath>
#include <cstring>

namespace harmoni::hal::ydlidar {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint16_t le16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<unsigned>(p[1]) << 8));
}
void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFF);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}

}  // namespace

std::uint16_t check_code(const std::uint8_t* bytes, std::size_t n) {
  std::uint16_t cs = 0;
  for (std::size_t off = 0; off + 1 < n; off += 2) {
    if (off == 8) continue;  // the check code itself
    cs = static_cast<std::uint16_t>(cs ^ le16(bytes + off));
  }
  return cs;
}

void Parser::reset() {
  if (len_ > 0) {
    stats_.dropped_bytes += len_;
    len_ = 0;
  }
  in_sync_ = false;
}

Parser::Verdict Parser::classify(std::size_t& packet_len) const {
  if (buf_[0] != 0xAA) return Verdict::kBad;
  if (len_ < 2) return Verdict::kIncomplete;
  if (buf_[1] != 0x55) return Verdict::kBad;
  if (len_ < kHeaderBytes) return Verdict::kIncomplete;
  const std::uint8_t ct = buf_[2];
  const std::uint8_t lsn = buf_[3];
  const std::uint16_t fsa = le16(buf_ + 4);
  const std::uint16_t lsa = le16(buf_ + 6);
  if (lsn == 0 || lsn > kMaxSamples) return Verdict::kBad;
  if ((fsa & 1u) == 0 || (lsa & 1u) == 0) return Verdict::kBad;
  if ((ct & 1u) != 0 && lsn != 1) return Verdict::kBad;
  const std::size_t total = kHeaderBytes + 2u * lsn;
  if (len_ < total) return Verdict::kIncomplete;
  if (check_code(buf_, total) != le16(buf_ + 8)) return Verdict::kBadCheck;
  packet_len = total;
  return Verdict::kComplete;
}

void Parser::shift(std::size_t n) {
  if (n >= len_) {
    len_ = 0;
    return;
  }
  std::memmove(buf_, buf_ + n, len_ - n);
  len_ -= n;
}

void Parser::drop(std::size_t n) {
  stats_.dropped_bytes += n;
  if (in_sync_) {
    ++stats_.resyncs;
    in_sync_ = false;
  }
  shift(n);
}

void Parser::decode(Packet& p) const {
  p.ct = buf_[2];
  p.lsn = buf_[3];
  p.fsa = le16(buf_ + 4);
  p.lsa = le16(buf_ + 6);
  p.cs = le16(buf_ + 8);
  for (std::size_t i = 0; i < p.lsn; ++i) p.samples[i] = le16(buf_ + kHeaderBytes + 2 * i);
}

bool ResponseParser::feed(std::uint8_t b, Response& out) {
  buf_[len_++] = b;
  for (;;) {
    bool bad = false;
    if (len_ >= 1 && buf_[0] != 0xA5) bad = true;
    if (!bad && len_ >= 2 && buf_[1] != 0x5A) bad = true;
    std::uint32_t word = 0;
    if (!bad && len_ >= 6) {
      word = static_cast<std::uint32_t>(buf_[2]) | (static_cast<std::uint32_t>(buf_[3]) << 8) |
             (static_cast<std::uint32_t>(buf_[4]) << 16) |
             (static_cast<std::uint32_t>(buf_[5]) << 24);
      const std::uint32_t length = word & 0x3FFFFFFFu;
      const std::uint8_t mode = static_cast<std::uint8_t>(word >> 30);
      if (mode == 0 && length > kMaxResponsePayload) bad = true;
    }
    if (bad) {
      std::memmove(buf_, buf_ + 1, len_ - 1);
      --len_;
      if (len_ == 0) return false;
      continue;
    }
    if (len_ < kDescriptorBytes) return false;
    const std::uint32_t length = word & 0x3FFFFFFFu;
    const auto mode = static_cast<std::uint8_t>(word >> 30);
    const std::size_t payload = mode == 0 ? length : 0;
    if (len_ < kDescriptorBytes + payload) return false;
    out.type = buf_[6];
    out.mode = mode;
    out.length = length;
    out.payload_len = payload;
    std::memcpy(out.payload, buf_ + kDescriptorBytes, payload);
    len_ = 0;
    return true;
  }
}

bool decode_info(const Response& r, DeviceInfo& out) {
  if (r.type != kTypeInfo || r.payload_len != 20) return false;
  out.model = r.payload[0];
  out.firmware_major = r.payload[1];
  out.firmware_minor = r.payload[2];
  out.hardware = r.payload[3];
  std::memcpy(out.serial, r.payload + 4, 16);
  return true;
}

bool decode_health(const Response& r, DeviceHealth& out) {
  if (r.type != kTypeHealth || r.payload_len != 3) return false;
  out.status = r.payload[0];
  out.error_code = le16(r.payload + 1);
  return true;
}

double first_level_angle_deg(std::uint16_t fsa, std::uint16_t lsa, std::size_t i, std::size_t n) {
  const double a_f = static_cast<double>(fsa >> 1) / 64.0;
  const double a_l = static_cast<double>(lsa >> 1) / 64.0;
  double diff = a_l - a_f;
  if (diff < 0.0) diff += 360.0;
  if (n <= 1) return a_f;
  return a_f + diff * static_cast<double>(i) / static_cast<double>(n - 1);
}

double angle_correction_deg(double d_mm) {
  return std::atan(21.8 * (155.3 - d_mm) / (155.3 * d_mm)) * 180.0 / kPi;
}

double wrap_360(double deg) {
  double a = std::fmod(deg, 360.0);
  if (a < 0.0) a += 360.0;
  if (a >= 360.0) a -= 360.0;
  return a;
}

std::uint16_t angle_field(double deg) {
  long q = std::lround(wrap_360(deg) * 64.0);
  if (q >= 360 * 64) q -= 360 * 64;
  return static_cast<std::uint16_t>((static_cast<unsigned>(q) << 1) | 1u);
}

std::size_t encode_packet(bool zero, double fsa_deg, double lsa_deg, const std::uint16_t* samples,
                          std::size_t n, std::uint8_t* out, bool bad_check) {
  if (n == 0 || n > kMaxSamples) return 0;
  const std::size_t total = kHeaderBytes + 2 * n;
  put16(out, kPacketHeader);
  out[2] = zero ? 1 : 0;
  out[3] = static_cast<std::uint8_t>(n);
  put16(out + 4, angle_field(fsa_deg));
  put16(out + 6, angle_field(lsa_deg));
  for (std::size_t i = 0; i < n; ++i) put16(out + kHeaderBytes + 2 * i, samples[i]);
  std::uint16_t cs = check_code(out, total);
  if (bad_check) cs = static_cast<std::uint16_t>(cs ^ 0x0100u);
  put16(out + 8, cs);
  return total;
}

std::size_t encode_descriptor(std::uint8_t type, std::uint8_t mode, std::uint32_t length,
                              std::uint8_t* out) {
  const std::uint32_t word = (length & 0x3FFFFFFFu) | (static_cast<std::uint32_t>(mode) << 30);
  out[0] = 0xA5;
  out[1] = 0x5A;
  for (int i = 0; i < 4; ++i) out[2 + i] = static_cast<std::uint8_t>(word >> (8 * i));
  out[6] = type;
  return kDescriptorBytes;
}

}  // namespace harmoni::hal::ydlidar
