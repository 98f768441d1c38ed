#include "firmware/base/hunter_codec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace harmoni::base {
namespace {

void expect_bytes(const CanFrame& f, std::initializer_list<int> bytes) {
  ASSERT_EQ(f.dlc, bytes.size());
  int i = 0;
  for (int b : bytes) {
    EXPECT_EQ(f.data[i], b) << "byte " << i;
    ++i;
  }
}

CanFrame frame(std::uint32_t id, std::uint8_t dlc, std::initializer_list<int> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  int i = 0;
  for (int b : bytes) f.data[i++] = static_cast<std::uint8_t>(b);
  return f;
}

TEST(HunterFrameTable, IsConsistent) { EXPECT_EQ(validate_frame_table(), nullptr); }

TEST(HunterFrameTable, ListsEveryFrameOfTheProtocolSheetAndTheAcceptedOnes) {
  for (std::uint32_t id :
       {0x111u, 0x131u, 0x211u, 0x221u, 0x251u, 0x252u, 0x253u, 0x261u, 0x262u, 0x263u, 0x421u,
        0x431u, 0x43Au, 0x441u, 0x311u, 0x361u, 0x362u, 0x241u, 0x41Au})
    EXPECT_LT(frame_index(id), kHunterFrameCount) << std::hex << id;
  EXPECT_EQ(frame_index(0x151), kHunterFrameCount);  // protocol V1 feedback is not ours
}

bool lists(const std::uint32_t* b, const std::uint32_t* e, std::uint32_t id) {
  return std::find(b, e, id) != e;
}

TEST(HunterFrameTable, ReceiveFilterIdsAreExactlyTheBaseToHostFrames) {
  std::vector<std::uint32_t> from_base;
  std::vector<std::uint32_t> to_base;
  for (const FrameDef& f : kHunterFrames)
    (f.dir == Direction::kBaseToHost ? from_base : to_base).push_back(f.id);
  EXPECT_EQ(std::vector<std::uint32_t>(kBaseToHostIds.begin(), kBaseToHostIds.end()), from_base);
  EXPECT_EQ(std::vector<std::uint32_t>(kHostToBaseIds.begin(), kHostToBaseIds.end()), to_base);
  for (const std::uint32_t id : to_base) {
    EXPECT_FALSE(lists(kBaseToHostIds.begin(), kBaseToHostIds.end(), id))
        << std::hex << "host-to-base id 0x" << id << " is in the host's receive filter";
  }
  // The hand copy this replaced listed 0x431 (steering-zero command, host to base).
  EXPECT_FALSE(lists(kBaseToHostIds.begin(), kBaseToHostIds.end(), kIdSteerZero));
  EXPECT_TRUE(lists(kBaseToHostIds.begin(), kBaseToHostIds.end(), kIdSteerZeroReply));
  EXPECT_EQ(kBaseToHostIds.size() + kHostToBaseIds.size(), kHunterFrameCount);
}

TEST(HunterCodec, SpeedCommandMatchesTheDocumentedExample) {
  const CanFrame f = encode_motion_command({0.15, 0.0});
  EXPECT_EQ(f.id, 0x111u);
  expect_bytes(f, {0x00, 0x96, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
}

TEST(HunterCodec, SteeringCommandMatchesTheDocumentedExample) {
  expect_bytes(encode_motion_command({0.0, 0.2}), {0, 0, 0, 0, 0, 0, 0x00, 0xC8});
}

TEST(HunterCodec, NegativeSteeringIsBigEndianTwosComplement) {
  expect_bytes(encode_motion_command({0.0, -0.2}), {0, 0, 0, 0, 0, 0, 0xFF, 0x38});
}

TEST(HunterCodec, CommandsAreClampedTo1500mmpsAnd576mrad) {
  bool clamped = false;
  expect_bytes(encode_motion_command({3.0, 1.0}, &clamped), {0x05, 0xDC, 0, 0, 0, 0, 0x02, 0x40});
  EXPECT_TRUE(clamped);
  expect_bytes(encode_motion_command({-3.0, -1.0}, &clamped), {0xFA, 0x24, 0, 0, 0, 0, 0xFD, 0xC0});
  EXPECT_TRUE(clamped);
  encode_motion_command({1.5, 0.576}, &clamped);
  EXPECT_FALSE(clamped);
}

TEST(HunterCodec, NonFiniteCommandsBecomeZero) {
  bool clamped = false;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_bytes(encode_motion_command({nan, std::numeric_limits<double>::infinity()}, &clamped),
               {0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(clamped);
}

TEST(HunterCodec, RoundsToTheNearestCountInsteadOfTruncating) {
  // The SDK's cast would send 99 mm/s and 1 mrad here.
  const CanFrame f = encode_motion_command({0.0999996, 0.0016});
  EXPECT_EQ(f.data[1], 100);
  EXPECT_EQ(f.data[7], 2);
}

TEST(HunterCodec, OneByteCommandsGoOutAsEightByteZeroPaddedFrames) {
  expect_bytes(encode_control_mode(kModeCan), {1, 0, 0, 0, 0, 0, 0, 0});
  expect_bytes(encode_brake(kBrakeReleased), {0, 0, 0, 0, 0, 0, 0, 0});
  expect_bytes(encode_brake(kBrakeLocked), {1, 0, 0, 0, 0, 0, 0, 0});
  expect_bytes(encode_steer_zero(), {0xAA, 0, 0, 0, 0, 0, 0, 0});
  expect_bytes(encode_fault_clear(0xFF), {0xFF, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(encode_control_mode(kModeCan).id, 0x421u);
  EXPECT_EQ(encode_brake(0).id, 0x131u);
  EXPECT_EQ(encode_steer_zero().id, 0x431u);
  EXPECT_EQ(encode_fault_clear(0).id, 0x441u);
}

TEST(HunterCodec, DecodesTheSystemStateOfTheSheet) {
  HunterMessage m;
  ASSERT_EQ(decode_frame(frame(0x211, 8, {0x01, 0x01, 0x00, 0xFC, 0x12, 0x08, 0x00, 0x2A}), m),
            DecodeStatus::kOk);
  ASSERT_EQ(m.kind, FrameKind::kSystemState);
  EXPECT_EQ(m.system.vehicle_state, kVehicleEstop);
  EXPECT_EQ(m.system.control_mode, kModeCan);
  EXPECT_DOUBLE_EQ(m.system.battery_V, 25.2);
  EXPECT_EQ(m.system.fault_word, 0x1208);  // byte 4 is the high byte
  EXPECT_EQ(m.system.brake_state, kBrakeReleased);
  EXPECT_EQ(m.system.count, 42);
}

TEST(HunterCodec, DecodesSignedMotorFeedback) {
  HunterMessage m;
  ASSERT_EQ(decode_frame(frame(0x253, 8, {0xFF, 0x9C, 0xFF, 0xF6, 0xFF, 0xFF, 0xFF, 0xFE}), m),
            DecodeStatus::kOk);
  ASSERT_EQ(m.kind, FrameKind::kMotorHighSpeed);
  EXPECT_EQ(m.motor_high.motor, 2);
  EXPECT_EQ(m.motor_high.rpm, -100);
  EXPECT_DOUBLE_EQ(m.motor_high.current_A, -1.0);  // signed (AGX reads it unsigned)
  EXPECT_EQ(m.motor_high.position_pulses, -2);
}

TEST(HunterCodec, EveryTypedFrameRoundTrips) {
  HunterMessage m;
  ASSERT_EQ(decode_frame(encode_motion_command({-1.234, 0.321}), m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, FrameKind::kMotionCommand);
  EXPECT_NEAR(m.motion_command.v_mps, -1.234, 1e-12);
  EXPECT_NEAR(m.motion_command.steer_inner_rad, 0.321, 1e-12);

  struct OneByte {
    CanFrame f;
    FrameKind kind;
    std::uint8_t v;
  };
  for (const OneByte& c :
       {OneByte{encode_brake(1), FrameKind::kBrakeCommand, 1},
        OneByte{encode_control_mode(1), FrameKind::kControlModeCommand, 1},
        OneByte{encode_steer_zero(), FrameKind::kSteerZeroCommand, 0xAA},
        OneByte{encode_fault_clear(0x05), FrameKind::kFaultClearCommand, 5},
        OneByte{encode_steer_zero_reply(0xEE), FrameKind::kSteerZeroReply, 0xEE}}) {
    ASSERT_EQ(decode_frame(c.f, m), DecodeStatus::kOk);
    EXPECT_EQ(m.kind, c.kind);
    EXPECT_EQ(m.byte0, c.v);
  }

  SystemState s;
  s.vehicle_state = kVehicleException;
  s.control_mode = kModeRc;
  s.battery_V = 27.3;
  s.fault_word = 0xBEEF;
  s.brake_state = kBrakeReleased;
  s.count = 255;
  ASSERT_EQ(decode_frame(encode_system_state(s), m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, FrameKind::kSystemState);
  EXPECT_EQ(m.system.vehicle_state, s.vehicle_state);
  EXPECT_EQ(m.system.control_mode, s.control_mode);
  EXPECT_NEAR(m.system.battery_V, 27.3, 1e-9);
  EXPECT_EQ(m.system.fault_word, s.fault_word);
  EXPECT_EQ(m.system.brake_state, s.brake_state);
  EXPECT_EQ(m.system.count, s.count);

  ASSERT_EQ(decode_frame(encode_motion_state({-0.75, -0.5}), m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, FrameKind::kMotionState);
  EXPECT_NEAR(m.motion.v_mps, -0.75, 1e-12);
  EXPECT_NEAR(m.motion.steer_inner_rad, -0.5, 1e-12);

  for (std::uint8_t motor = 0; motor < 3; ++motor) {
    MotorHighSpeed h;
    h.motor = motor;
    h.rpm = -1234;
    h.current_A = -12.5;
    h.position_pulses = -2000000000;
    const CanFrame hf = encode_motor_high(h);
    EXPECT_EQ(hf.id, 0x251u + motor);
    ASSERT_EQ(decode_frame(hf, m), DecodeStatus::kOk);
    EXPECT_EQ(m.kind, FrameKind::kMotorHighSpeed);
    EXPECT_EQ(m.motor_high.motor, motor);
    EXPECT_EQ(m.motor_high.rpm, h.rpm);
    EXPECT_NEAR(m.motor_high.current_A, h.current_A, 1e-9);
    EXPECT_EQ(m.motor_high.position_pulses, h.position_pulses);

    MotorLowSpeed l;
    l.motor = motor;
    l.driver_V = 24.7;
    l.driver_temp_C = -20;
    l.motor_temp_C = -5;
    l.status = 0x41;
    const CanFrame lf = encode_motor_low(l);
    EXPECT_EQ(lf.id, 0x261u + motor);
    ASSERT_EQ(decode_frame(lf, m), DecodeStatus::kOk);
    EXPECT_EQ(m.kind, FrameKind::kMotorLowSpeed);
    EXPECT_EQ(m.motor_low.motor, motor);
    EXPECT_NEAR(m.motor_low.driver_V, 24.7, 1e-9);
    EXPECT_EQ(m.motor_low.driver_temp_C, -20);
    EXPECT_EQ(m.motor_low.motor_temp_C, -5);
    EXPECT_EQ(m.motor_low.status, 0x41);
  }
}

TEST(HunterCodec, EveryDecodedTableFrameHasItsOwnDecoder) {
  HunterMessage m;
  for (const FrameDef& d : kHunterFrames) {
    ASSERT_EQ(decode_frame(blank_frame(d), m), DecodeStatus::kOk) << d.name;
    EXPECT_EQ(m.id, d.id);
    if (d.use == FrameUse::kDecoded)
      EXPECT_NE(m.kind, FrameKind::kAcceptedOnly) << d.name << " is in the table but not decoded";
    else
      EXPECT_EQ(m.kind, FrameKind::kAcceptedOnly) << d.name;
  }
}

TEST(HunterCodec, SignalsRoundTripThroughTheTableAtTheirExtremes) {
  for (const FrameDef& d : kHunterFrames) {
    for (std::size_t k = 0; k < d.n_signals; ++k) {
      const SignalDef& s = *d.signals[k];
      const std::int64_t lo = s.is_signed ? -(std::int64_t{1} << (s.bits - 1)) : 0;
      const std::int64_t hi =
          s.is_signed ? (std::int64_t{1} << (s.bits - 1)) - 1 : (std::int64_t{1} << s.bits) - 1;
      for (std::int64_t raw : {lo, hi, std::int64_t{1}, std::int64_t{0}}) {
        CanFrame f = blank_frame(d);
        for (auto& b : f.data) b = 0x5A;  // neighbours must survive a write
        put_raw(f, s, raw);
        EXPECT_EQ(get_raw(f, s), raw) << d.name << "." << s.name;
        for (std::size_t j = 0; j < d.n_signals; ++j) {
          if (j == k || d.signals[j]->bits >= 8 || s.bits >= 8) continue;
          if (d.signals[j]->byte != s.byte) continue;
          CanFrame g = blank_frame(d);
          for (auto& b : g.data) b = 0x5A;
          EXPECT_EQ(get_raw(f, *d.signals[j]), get_raw(g, *d.signals[j]))
              << "writing " << s.name << " changed " << d.signals[j]->name;
        }
      }
    }
  }
}

TEST(HunterCodec, RcSwitchesAreTwoBitFields) {
  CanFrame f = frame(0x241, 8, {0b11011010, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(get_raw(f, kSigRcSwa), 0b10);
  EXPECT_EQ(get_raw(f, kSigRcSwb), 0b10);
  EXPECT_EQ(get_raw(f, kSigRcSwc), 0b01);
  EXPECT_EQ(get_raw(f, kSigRcSwd), 0b11);
}

TEST(HunterDecoder, AcceptsAndCountsTheSdkOnlyFrames) {
  HunterDecoder d;
  HunterMessage m;
  for (std::uint32_t id : {0x311u, 0x361u, 0x362u, 0x241u, 0x41Au}) {
    EXPECT_EQ(d.decode(frame(id, 8, {1, 2, 3, 4, 5, 6, 7, 8}), m), DecodeStatus::kOk);
    EXPECT_EQ(m.kind, FrameKind::kAcceptedOnly);
    EXPECT_EQ(d.counters().per_frame[frame_index(id)], 1u);
  }
  EXPECT_EQ(d.counters().accepted_only, 5u);
  EXPECT_EQ(d.counters().unknown_id, 0u);
}

TEST(HunterDecoder, CountsAndIgnoresUnknownIds) {
  HunterDecoder d;
  HunterMessage m;
  EXPECT_EQ(d.decode(frame(0x151, 8, {}), m), DecodeStatus::kUnknownId);
  EXPECT_EQ(d.decode(frame(0x7FF, 0, {}), m), DecodeStatus::kUnknownId);
  EXPECT_EQ(m.kind, FrameKind::kNone);
  EXPECT_EQ(d.counters().unknown_id, 2u);
  EXPECT_EQ(d.counters().last_unknown_id, 0x7FFu);
  EXPECT_STREQ(decode_status_name(DecodeStatus::kUnknownId), "unknown id");
}

TEST(HunterDecoder, RejectsAndCountsAWrongDlc) {
  HunterDecoder d;
  HunterMessage m;
  EXPECT_EQ(d.decode(frame(0x211, 7, {}), m), DecodeStatus::kWrongDlc);
  EXPECT_EQ(m.kind, FrameKind::kNone);
  EXPECT_EQ(d.decode(frame(0x221, 9, {}), m), DecodeStatus::kWrongDlc);
  EXPECT_EQ(d.decode(frame(0x421, 0, {}), m), DecodeStatus::kWrongDlc);
  EXPECT_EQ(d.counters().wrong_dlc, 3u);
  EXPECT_EQ(d.counters().last_wrong_dlc_id, 0x421u);
  EXPECT_EQ(d.counters().per_frame[frame_index(0x211)], 0u);
  // The sheet's DLC-1 form of the one-byte commands is valid.
  EXPECT_EQ(d.decode(frame(0x421, 1, {1}), m), DecodeStatus::kOk);
  EXPECT_EQ(m.byte0, 1);
}

TEST(HunterDecoder, ExtendedRemoteAndErrorFramesAreNotHunterFrames) {
  HunterDecoder d;
  HunterMessage m;
  for (std::uint8_t flag : {core::kCanExtended, core::kCanRemote, core::kCanError}) {
    CanFrame f = encode_motion_state({0.1, 0.0});
    f.flags = flag;
    EXPECT_EQ(d.decode(f, m), DecodeStatus::kNotStandard);
  }
  EXPECT_EQ(d.counters().not_standard, 3u);
  EXPECT_EQ(d.counters().per_frame[frame_index(0x221)], 0u);
}

TEST(HunterFaultWord, BitsBothLayoutsShareAreCertain) {
  const FaultInfo i = decode_fault_word(0x0001 | 0x0008 | 0x0010 | 0x0020);
  EXPECT_EQ(i.certain, kFaultBatteryUnderVoltage | kFaultSteerDriverComm |
                           kFaultRearRightDriverComm | kFaultRearLeftDriverComm);
  EXPECT_EQ(i.layout_a, i.certain);
  EXPECT_EQ(i.layout_b, i.certain);
}

TEST(HunterFaultWord, DisputedBitsAreReadUnderBothLayouts) {
  FaultInfo i = decode_fault_word(0x0200);
  EXPECT_TRUE(i.any());
  EXPECT_EQ(i.certain, 0u);
  EXPECT_EQ(i.layout_a, kFaultHostCommLost);
  EXPECT_EQ(i.layout_b, kFaultSteerEncoder);
  i = decode_fault_word(0x1000);
  EXPECT_EQ(i.layout_a, kFaultReservedBit);  // reserved in A, still reported as a fault
  EXPECT_EQ(i.layout_b, kFaultHostCommLost);
  i = decode_fault_word(0x0080);
  EXPECT_EQ(i.layout_a, kFaultSteerEncoder);
  EXPECT_EQ(i.layout_b, kFaultMotorOverCurrent);
  EXPECT_EQ(fault_bit(kFaultHostCommLost, FaultLayout::kA), 0x0200);
  EXPECT_EQ(fault_bit(kFaultHostCommLost, FaultLayout::kB), 0x1000);
  EXPECT_STREQ(fault_condition_name(kFaultHostCommLost), "host communication lost");
}

}  // namespace
}  // namespace harmoni::base
