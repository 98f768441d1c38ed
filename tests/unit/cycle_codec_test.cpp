#include "firmware/app/cycle_codec.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "hal/loop/trace_file.hpp"
#include "hal/replay/synthetic_input.hpp"

namespace harmoni::app {
namespace {

bool same_bytes(const CycleInput& a, const CycleInput& b) {
  std::uint8_t ba[kMaxEncodedInput], bb[kMaxEncodedInput];
  core::ByteWriter wa(ba, sizeof ba), wb(bb, sizeof bb);
  encode_input(a, wa);
  encode_input(b, wb);
  return wa.ok() && wb.ok() && wa.size() == wb.size() && std::memcmp(ba, bb, wa.size()) == 0;
}

TEST(CycleCodec, InputRoundTripsThroughATrace) {
  hal::SyntheticInput gen(3);
  hal::TraceWriter w;
  std::vector<CycleInput> sent;
  for (int i = 0; i < 1200; ++i) {
    CycleInput in;
    gen.next(in);
    if (i == 10) {
      core::CanFrame f;
      f.id = 0x221;
      f.dlc = 8;
      f.data[1] = 0x96;
      in.can_rx.push_back(f);
      in.has_marker = true;
      in.marker.marker_id = 7;
      in.marker.reproj_err_px = 0.75;
      in.marker.age_frames = 33;
      in.keys = kKeyGrasp;
    }
    sent.push_back(in);
    w.append(in);
  }
  hal::Trace back;
  ASSERT_EQ(hal::parse_trace(hal::serialize_trace(w), back), "");
  ASSERT_EQ(back.frames.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) ASSERT_TRUE(same_bytes(sent[i], back.frames[i]));
  EXPECT_EQ(back.frames[10].can_rx[0].id, 0x221u);
  EXPECT_EQ(back.frames[10].marker.marker_id, 7u);
  EXPECT_EQ(back.frames[10].marker.reproj_err_px, 0.75);
  EXPECT_EQ(back.frames[10].marker.age_frames, 33u);
}

// Version 3 records had no reprojection error or age in a marker detection: such a trace is
// refused with a sentence, never read with shifted fields.
TEST(CycleCodec, ATraceOfTheOldCodecVersionIsRefused) {
  hal::SyntheticInput gen(5);
  hal::TraceWriter w;
  CycleInput in;
  gen.next(in);
  w.append(in);
  auto bytes = hal::serialize_trace(w);
  ASSERT_EQ(kCycleCodecVersion, 4);
  bytes[8] = 3;  // the u16 codec version after the 8-byte magic, little-endian
  bytes[9] = 0;
  hal::Trace t;
  EXPECT_EQ(hal::parse_trace(bytes, t),
            "trace codec version 3, this build reads version 4 only: record it again with this "
            "build (harmoni sim --trace, harmoni trace synth)");
}

TEST(CycleCodec, DamagedTraceNamesTheFrame) {
  hal::SyntheticInput gen(3);
  hal::TraceWriter w;
  for (int i = 0; i < 10; ++i) {
    CycleInput in;
    gen.next(in);
    w.append(in);
  }
  auto bytes = hal::serialize_trace(w);
  auto flipped = bytes;
  flipped[flipped.size() - 20] ^= 1;
  hal::Trace t;
  EXPECT_NE(hal::parse_trace(flipped, t).find("CRC mismatch at frame 9"), std::string::npos);
  EXPECT_EQ(t.frames.size(), 9u);
  bytes.resize(bytes.size() - 3);
  EXPECT_NE(hal::parse_trace(bytes, t).find("truncated at frame 9"), std::string::npos);
  std::vector<std::uint8_t> junk(20, 0);
  EXPECT_EQ(hal::parse_trace(junk, t), "not a HARMONI input trace");
}

TEST(CycleCodec, RejectsCountsAboveCapacity) {
  std::uint8_t buf[kMaxEncodedInput];
  core::ByteWriter w(buf, sizeof buf);
  CycleInput in;
  encode_input(in, w);
  // The CAN count byte follows two arm states (2 * (3*7*8 + 1)) and the gripper (8 + 1 + 1).
  const std::size_t can_count_at = 2 * (3 * 7 * 8 + 1) + 10;
  buf[can_count_at] = kMaxCanRx + 1;
  core::ByteReader r(buf, w.size());
  CycleInput out;
  EXPECT_FALSE(decode_input(r, out));
}

}  // namespace
}  // namespace harmoni::app
