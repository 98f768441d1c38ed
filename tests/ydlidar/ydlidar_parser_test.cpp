// The X4 byte parser against the reference's own byte streams (../shared/reference/ydlidar-x4.md
// §6, §7) and hand-built garbage: every packet type, the check code, resynchronisation after
// noise and after a truncated packet, header rejection, the response descriptors.
#include <gtest/gtest.h>

#include <vector>

#include "hal/ydlidar/ydlidar_protocol.hpp"

namespace harmoni::hal::ydlidar {
namespace {

// §7: a normal packet, 3 samples, crossing 0 degrees; and the vendor's zero packet.
const std::vector<std::uint8_t> kNormal = {0xAA, 0x55, 0x00, 0x03, 0x81, 0xB3, 0x81, 0x00,
                                           0x1B, 0xCD, 0xA0, 0x0F, 0x00, 0x00, 0x11, 0x27};
const std::vector<std::uint8_t> kZero = {0xAA, 0x55, 0x01, 0x01, 0x53, 0xAE,
                                         0x53, 0xAE, 0xAB, 0x54, 0x00, 0x00};

struct Collect {
  std::vector<Packet> got;
  Parser p;
  void feed(const std::vector<std::uint8_t>& b) {
    p.feed(b.data(), b.size(), [this](const Packet& k) { got.push_back(k); });
  }
};

std::vector<std::uint8_t> cat(std::initializer_list<std::vector<std::uint8_t>> parts) {
  std::vector<std::uint8_t> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

TEST(YdlidarParser, CheckCodeOfTheWorkedExamples) {
  EXPECT_EQ(check_code(kNormal.data(), kNormal.size()), 0xCD1B);
  EXPECT_EQ(check_code(kZero.data(), kZero.size()), 0x54AB);
}

TEST(YdlidarParser, DecodesTheNormalPacketOfTheReference) {
  Collect c;
  c.feed(kNormal);
  ASSERT_EQ(c.got.size(), 1u);
  const Packet& k = c.got[0];
  EXPECT_FALSE(k.zero());
  EXPECT_EQ(k.lsn, 3);
  EXPECT_EQ(k.fsa, 0xB381);
  EXPECT_EQ(k.lsa, 0x0081);
  EXPECT_EQ(k.samples[0], 4000);
  EXPECT_EQ(k.samples[1], 0);
  EXPECT_EQ(k.samples[2], 10001);
  EXPECT_EQ(c.p.stats().packets, 1u);
  EXPECT_EQ(c.p.stats().dropped_bytes, 0u);
}

TEST(YdlidarParser, DecodesTheVendorsZeroPacket) {
  Collect c;
  c.feed(kZero);
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_TRUE(c.got[0].zero());
  EXPECT_EQ(c.got[0].lsn, 1);
  EXPECT_EQ(c.got[0].fsa, 0xAE53);
  EXPECT_EQ(c.p.stats().zero_packets, 1u);
}

TEST(YdlidarParser, ZeroPacketWithFrequencyBitsIsStillAZeroPacket) {
  std::vector<std::uint8_t> z = kZero;
  z[2] = static_cast<std::uint8_t>((70 << 1) | 1);  // 7.0 Hz in bits 7..1
  const std::uint16_t cs = check_code(z.data(), z.size());
  z[8] = static_cast<std::uint8_t>(cs & 0xFF);
  z[9] = static_cast<std::uint8_t>(cs >> 8);
  Collect c;
  c.feed(z);
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_TRUE(c.got[0].zero());
}

TEST(YdlidarParser, PacketsSplitAcrossFeedsByteByByte) {
  Collect c;
  const auto s = cat({kZero, kNormal, kNormal});
  for (std::uint8_t b : s) c.feed({b});
  ASSERT_EQ(c.got.size(), 3u);
  EXPECT_TRUE(c.got[0].zero());
  EXPECT_EQ(c.p.buffered(), 0u);
}

TEST(YdlidarParser, BadCheckCodeDropsThePacketAndCountsIt) {
  std::vector<std::uint8_t> bad = kNormal;
  bad[12] ^= 0x01;  // a sample bit flipped on the line
  Collect c;
  c.feed(cat({kNormal, bad, kNormal}));
  ASSERT_EQ(c.got.size(), 2u);
  EXPECT_EQ(c.p.stats().bad_checks, 1u);
  EXPECT_EQ(c.p.stats().dropped_bytes, bad.size());
  EXPECT_EQ(c.p.stats().resyncs, 1u);
  for (const Packet& k : c.got) EXPECT_EQ(k.samples[0], 4000);  // never the bad one's points
}

TEST(YdlidarParser, NoiseBetweenPacketsIsSkippedAndCounted) {
  const std::vector<std::uint8_t> noise = {0x00, 0xAA, 0x13, 0xAA, 0xAA, 0x12, 0x55, 0xFF};
  Collect c;
  c.feed(cat({kNormal, noise, kNormal}));
  ASSERT_EQ(c.got.size(), 2u);
  EXPECT_EQ(c.p.stats().dropped_bytes, noise.size());
  EXPECT_EQ(c.p.stats().resyncs, 1u);
}

TEST(YdlidarParser, RepeatedAaKeepsTheHuntAtTheSecondByte) {
  Collect c;
  c.feed(cat({{0xAA, 0xAA, 0xAA}, kNormal}));
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_EQ(c.p.stats().dropped_bytes, 3u);
}

TEST(YdlidarParser, TruncatedPacketLosesOnlyItself) {
  // A packet cut after 7 bytes (a reset, a lost USB frame), then good ones: the truncated one's
  // claimed length swallows the next packet's bytes, fails its check, and the hunt restarts at
  // the byte after its AA, finding the next header inside what was swallowed.
  std::vector<std::uint8_t> cut(kNormal.begin(), kNormal.begin() + 7);
  std::vector<std::uint8_t> longer(10 + 2 * 40, 0);
  std::uint16_t samples[40];
  for (int i = 0; i < 40; ++i) samples[i] = static_cast<std::uint16_t>(4000 + i);
  ASSERT_EQ(encode_packet(false, 10.0, 30.0, samples, 40, longer.data()), longer.size());
  std::vector<std::uint8_t> cut_long(longer.begin(), longer.begin() + 30);
  Collect c;
  c.feed(cat({cut_long, kNormal, kZero, kNormal, cut, kNormal}));
  ASSERT_EQ(c.got.size(), 4u);
  EXPECT_EQ(c.got[0].lsn, 3);
  EXPECT_TRUE(c.got[1].zero());
  EXPECT_EQ(c.p.stats().dropped_bytes, cut.size() + cut_long.size());
  EXPECT_GE(c.p.stats().bad_checks, 1u);
}

TEST(YdlidarParser, ImpossibleHeadersAreRejectedBeforeTrustingTheCount) {
  auto with = [](std::size_t at, std::uint8_t v) {
    std::vector<std::uint8_t> b = kNormal;
    b[at] = v;
    return b;
  };
  const std::vector<std::vector<std::uint8_t>> bad = {
      with(3, 0),     // LSN 0
      with(3, 81),    // LSN above 80
      with(4, 0x80),  // FSA check bit clear
      with(6, 0x80),  // LSA check bit clear
      with(2, 0x01),  // a zero packet with 3 samples
  };
  for (const auto& b : bad) {
    Collect c;
    c.feed(cat({b, kNormal}));
    ASSERT_EQ(c.got.size(), 1u);
    EXPECT_EQ(c.got[0].lsn, 3);
    EXPECT_EQ(c.p.stats().bad_headers, 1u);
    EXPECT_EQ(c.p.stats().dropped_bytes, b.size());
  }
}

TEST(YdlidarParser, ResetDropsAPartialPacket) {
  Collect c;
  c.feed(std::vector<std::uint8_t>(kNormal.begin(), kNormal.begin() + 9));
  EXPECT_EQ(c.p.buffered(), 9u);
  c.p.reset();
  EXPECT_EQ(c.p.buffered(), 0u);
  EXPECT_EQ(c.p.stats().dropped_bytes, 9u);
  c.feed(kNormal);
  EXPECT_EQ(c.got.size(), 1u);
}

TEST(YdlidarParser, EncoderRoundTripsAndMarksBadChecks) {
  std::uint16_t s[2] = {1234, 0};
  std::uint8_t b[kMaxPacketBytes];
  const std::size_t n = encode_packet(false, 359.0, 1.0, s, 2, b);
  ASSERT_EQ(n, 14u);
  EXPECT_EQ(b[4] | (b[5] << 8), 0xB381);
  Collect c;
  c.feed(std::vector<std::uint8_t>(b, b + n));
  ASSERT_EQ(c.got.size(), 1u);
  encode_packet(false, 359.0, 1.0, s, 2, b, /*bad_check=*/true);
  c.feed(std::vector<std::uint8_t>(b, b + n));
  EXPECT_EQ(c.got.size(), 1u);
  EXPECT_EQ(c.p.stats().bad_checks, 1u);
  EXPECT_EQ(encode_packet(false, 0, 0, s, 0, b), 0u);
  EXPECT_EQ(encode_packet(false, 0, 0, s, kMaxSamples + 1, b), 0u);
}

TEST(YdlidarResponses, ScanDescriptorInfoAndHealth) {
  ResponseParser rp;
  Response r;
  const std::vector<std::uint8_t> scan = {0x12, 0xA5, 0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81};
  int done = 0;
  for (std::uint8_t b : scan) done += rp.feed(b, r) ? 1 : 0;
  ASSERT_EQ(done, 1);
  EXPECT_EQ(r.type, kTypeScan);
  EXPECT_EQ(r.mode, 1);
  EXPECT_EQ(r.length, 5u);
  EXPECT_EQ(r.payload_len, 0u);

  std::vector<std::uint8_t> info = {0xA5, 0x5A, 0x14, 0x00, 0x00, 0x00, 0x04, 6, 1, 5, 2};
  for (int i = 0; i < 16; ++i) info.push_back(static_cast<std::uint8_t>('A' + i));
  done = 0;
  for (std::uint8_t b : info) done += rp.feed(b, r) ? 1 : 0;
  ASSERT_EQ(done, 1);
  DeviceInfo di;
  ASSERT_TRUE(decode_info(r, di));
  EXPECT_EQ(di.model, kModelX4);
  EXPECT_EQ(di.firmware_major, 1);
  EXPECT_EQ(di.firmware_minor, 5);
  EXPECT_EQ(di.hardware, 2);
  EXPECT_EQ(di.serial[15], 'P');
  DeviceHealth dh;
  EXPECT_FALSE(decode_health(r, dh));

  const std::vector<std::uint8_t> health = {0xA5, 0x5A, 0x03, 0x00, 0x00,
                                            0x00, 0x06, 2,    0x34, 0x12};
  done = 0;
  for (std::uint8_t b : health) done += rp.feed(b, r) ? 1 : 0;
  ASSERT_EQ(done, 1);
  ASSERT_TRUE(decode_health(r, dh));
  EXPECT_EQ(dh.status, 2);
  EXPECT_EQ(dh.error_code, 0x1234);
}

TEST(YdlidarResponses, OversizedDeclaredLengthIsRefused) {
  ResponseParser rp;
  Response r;
  const std::vector<std::uint8_t> huge = {0xA5, 0x5A, 0xFF, 0x00, 0x00, 0x00, 0x04};
  for (std::uint8_t b : huge) EXPECT_FALSE(rp.feed(b, r));
  const std::vector<std::uint8_t> health = {0xA5, 0x5A, 0x03, 0x00, 0x00, 0x00, 0x06, 0, 0, 0};
  int done = 0;
  for (std::uint8_t b : health) done += rp.feed(b, r) ? 1 : 0;
  EXPECT_EQ(done, 1);
}

}  // namespace
}  // namespace harmoni::hal::ydlidar
