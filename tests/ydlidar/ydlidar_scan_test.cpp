// Angles (reference §5 and its table), the revolution assembler (zero packets, the partial first
// revolution, plausibility, laser faults) and binning into the core's beams.
#include "hal/ydlidar/ydlidar_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace harmoni::hal::ydlidar {
namespace {

Packet make(bool zero, double fsa_deg, double lsa_deg, std::vector<std::uint16_t> s) {
  std::uint8_t b[kMaxPacketBytes];
  const std::size_t n = encode_packet(zero, fsa_deg, lsa_deg, s.data(), s.size(), b);
  Packet out;
  Parser p;
  int got = 0;
  p.feed(b, n, [&](const Packet& k) {
    out = k;
    ++got;
  });
  EXPECT_EQ(got, 1);
  return out;
}

TEST(YdlidarAngles, CorrectionMatchesTheReferenceTable) {
  const double d[] = {120, 155.3, 500, 1000, 2500, 8000};
  const double c[] = {2.365, 0.0, -5.527, -6.762, -7.500, -7.837};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(angle_correction_deg(d[i]), c[i], 0.001) << d[i];
  EXPECT_NEAR(angle_correction_deg(1000), -6.7622, 1e-4);
  EXPECT_NEAR(angle_correction_deg(8000), -7.8374, 1e-4);
  EXPECT_NEAR(angle_correction_deg(1e9), -7.991, 0.001);
}

TEST(YdlidarAngles, FirstLevelAnglesOfTheVendorExample) {
  EXPECT_NEAR(first_level_angle_deg(0x6FE5, 0x79BD, 0, 2), 223.78, 0.01);
  EXPECT_NEAR(first_level_angle_deg(0x6FE5, 0x79BD, 1, 2), 243.47, 0.01);
  EXPECT_NEAR(first_level_angle_deg(0xAE53, 0xAE53, 0, 1), 348.640625, 1e-9);
}

TEST(YdlidarAngles, WorkedExampleAcrossZeroWrapsBothWays) {
  // §7: 359, 360, 361 raw; 1000 mm -> 352.238, no return -> dropped, 2500.25 mm -> 353.500.
  const Packet k = make(false, 359.0, 1.0, {4000, 0, 10001});
  const Point p0 = packet_point(k, 0), p1 = packet_point(k, 1), p2 = packet_point(k, 2);
  EXPECT_NEAR(p0.angle_deg, 352.238, 1e-3);
  EXPECT_NEAR(p0.range_m, 1.0, 1e-6);
  EXPECT_EQ(p1.range_m, 0.0f);
  EXPECT_NEAR(p1.angle_deg, 0.0, 1e-6);
  EXPECT_NEAR(p2.angle_deg, 353.500, 1e-3);
  EXPECT_NEAR(p2.range_m, 2.50025, 1e-6);
  // A short return near 0 degrees corrects upwards past 360; a long one near 0 goes negative.
  const Packet near0 = make(false, 0.0, 0.0, {480});  // 120 mm: +2.365
  EXPECT_NEAR(packet_point(near0, 0).angle_deg, 2.365, 1e-3);
  const Packet neg = make(false, 1.0, 1.0, {4000});  // 1000 mm: 1 - 6.762 -> 354.238
  EXPECT_NEAR(packet_point(neg, 0).angle_deg, 354.238, 1e-3);
}

// A whole revolution of n samples as the X4 sends it: a zero packet, then 40-sample packets.
std::vector<Packet> revolution(std::size_t n, std::uint16_t raw) {
  std::vector<Packet> out;
  out.push_back(make(true, 0.0, 0.0, {raw}));
  for (std::size_t k = 1; k < n; k += 40) {
    const std::size_t m = std::min<std::size_t>(40, n - k);
    const double step = 360.0 / static_cast<double>(n);
    out.push_back(make(false, static_cast<double>(k) * step, static_cast<double>(k + m - 1) * step,
                       std::vector<std::uint16_t>(m, raw)));
  }
  return out;
}

TEST(YdlidarAssembler, PublishesAtTheZeroPacketAndDiscardsTheFirstPartialOne) {
  Assembler a;
  Revolution r;
  // Start mid-revolution: a few packets before the first zero packet are partial.
  const std::vector<Packet> first = revolution(714, 4000);
  for (auto it = first.begin() + 5; it != first.end(); ++it) EXPECT_FALSE(a.add(*it, 10, r));
  int published = 0;
  for (int rev = 0; rev < 3; ++rev) {
    for (const Packet& p : revolution(714, 4000)) published += a.add(p, 100 + rev, r) ? 1 : 0;
  }
  // The zero packets of revolutions 1 and 2 close 0 (partial) and 1; revolution 3 is open.
  EXPECT_EQ(published, 2);
  EXPECT_EQ(a.stats().partial, 1u);
  EXPECT_EQ(r.seq, 2u);
  EXPECT_EQ(r.capture_ns, 102u);
  EXPECT_EQ(r.count, 714u);
  EXPECT_EQ(r.valid, 714u);
  // The zero packet's own sample starts the revolution: its point is the first.
  EXPECT_NEAR(r.points[0].angle_deg, wrap_360(angle_correction_deg(1000)), 1e-3);
}

TEST(YdlidarAssembler, TooFewPointsOrNoReturnsAreNotPublished) {
  Assembler a;
  Revolution r;
  for (const Packet& p : revolution(714, 4000)) EXPECT_FALSE(a.add(p, 1, r));  // opens one
  const std::vector<Packet> short_rev = revolution(100, 4000);
  EXPECT_TRUE(a.add(short_rev[0], 2, r));  // closes the whole one
  for (std::size_t i = 1; i < short_rev.size(); ++i) EXPECT_FALSE(a.add(short_rev[i], 2, r));
  for (const Packet& p : revolution(714, 0)) EXPECT_FALSE(a.add(p, 3, r));  // closes 100
  EXPECT_FALSE(a.add(revolution(714, 0)[0], 4, r));                         // closes zeros
  EXPECT_EQ(a.stats().revolutions, 1u);
  EXPECT_EQ(a.stats().implausible, 1u);
  EXPECT_EQ(a.stats().no_returns, 1u);
}

TEST(YdlidarAssembler, ResetMakesTheNextRevolutionPartial) {
  Assembler a;
  Revolution r;
  for (const Packet& p : revolution(714, 4000)) (void)a.add(p, 1, r);
  a.reset();
  int published = 0;
  for (const Packet& p : revolution(714, 4000)) published += a.add(p, 2, r) ? 1 : 0;
  EXPECT_EQ(published, 0);
  EXPECT_EQ(a.stats().partial, 1u);
}

TEST(YdlidarBinning, ClockwiseAnglesBecomeCounterClockwiseBeamsNearestReturnWins) {
  Revolution r;
  r.count = 5;
  r.points[0] = {90.0f, 2.0f};   // 90 deg clockwise = right = beam 270
  r.points[1] = {90.4f, 1.5f};   // same beam, nearer: wins
  r.points[2] = {359.8f, 3.0f};  // -0.2 deg: beam 0
  r.points[3] = {10.0f, 0.0f};   // no return
  r.points[4] = {0.0f, 4.0f};    // beam 0 as well, farther
  app::LidarScan s;
  s.range_m[5] = 9.0f;  // stale content is cleared
  bin_revolution(r, s);
  EXPECT_FLOAT_EQ(s.range_m[270], 1.5f);
  EXPECT_FLOAT_EQ(s.range_m[0], 3.0f);
  EXPECT_EQ(s.range_m[350], 0.0f);
  EXPECT_EQ(s.range_m[5], 0.0f);
}

}  // namespace
}  // namespace harmoni::hal::ydlidar
