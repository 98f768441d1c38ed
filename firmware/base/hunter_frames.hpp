#pragma once
// The one table of AgileX Hunter 2.0 CAN frames (protocol V2, reference hunter-can.md §2-§3).
// The codec, the emulator and the DBC generator (host/dbcgen → generated/hunter.dbc) all read
// it; a frame or signal is changed here and nowhere else.
//
// Every multi-byte field is big-endian ("Motorola"): the field's first byte is its most
// significant. A signal is either whole bytes (bit = 0, bits = 8/16/32) or a bit field inside
// one byte (bit = position of its least significant bit, bit + bits <= 8).
// physical value = raw * scale (no offsets in this protocol).
#include <array>
#include <cstddef>
#include <cstdint>

namespace harmoni::base {

enum class Direction : std::uint8_t { kHostToBase, kBaseToHost };

struct ValueName {
  std::int32_t raw;
  const char* name;
};

struct SignalDef {
  const char* name = nullptr;
  std::uint8_t byte = 0;  // first (most significant) byte
  std::uint8_t bit = 0;   // lsb position for a bit field inside one byte, else 0
  std::uint8_t bits = 0;  // 1..8 inside a byte, or 16 / 32
  bool is_signed = false;
  double scale = 1.0;  // physical unit per raw count
  double min = 0.0;    // physical range (documented validity range where there is one)
  double max = 0.0;
  const char* unit = "";
  const ValueName* values = nullptr;  // enumerated raw values, for the DBC's VAL_
  std::uint8_t n_values = 0;
};

// How the codec treats a frame: decoded into a typed message, or only accepted and counted
// (frames the SDK knows but the Hunter 2.0 sheet does not document).
enum class FrameUse : std::uint8_t { kDecoded, kAcceptedOnly };

struct FrameDef {
  std::uint32_t id;
  const char* name;
  Direction dir;
  std::uint8_t dlc;         // what this firmware and the emulator send (commands: 8, zero-padded)
  std::uint8_t min_dlc;     // shortest frame accepted (the sheet documents DLC 1 for some commands)
  std::uint16_t period_ms;  // 0 = on demand
  FrameUse use;
  const SignalDef* const* signals;
  std::uint8_t n_signals;
  const char* comment;
};

// --- enumerations (§2.5, §3) ---
inline constexpr std::uint8_t kVehicleNormal = 0x00;
inline constexpr std::uint8_t kVehicleEstop = 0x01;
inline constexpr std::uint8_t kVehicleException = 0x02;
inline constexpr std::uint8_t kModeStandby = 0x00;
inline constexpr std::uint8_t kModeCan = 0x01;
inline constexpr std::uint8_t kModeRc = 0x02;  // Hunter sheet; the SDK enum (RC = 3) is wrong
inline constexpr std::uint8_t kBrakeReleased = 0x00;
inline constexpr std::uint8_t kBrakeLocked = 0x01;
inline constexpr std::uint8_t kSteerZeroRequest = 0xAA;  // §2.10: sheet value (SDK says 0xEE)
inline constexpr std::uint8_t kSteerZeroSuccess = 0xEE;

inline constexpr ValueName kVehicleStateValues[] = {
    {0, "normal"}, {1, "emergency_stop"}, {2, "system_exception"}};
inline constexpr ValueName kControlModeValues[] = {{0, "standby"}, {1, "can_command"}, {2, "rc"}};
inline constexpr ValueName kBrakeValues[] = {{0, "released"}, {1, "locked"}};
inline constexpr ValueName kSteerZeroReplyValues[] = {{0xEE, "success"}, {0xFF, "failure"}};

// --- signals ---
// 0x111 motion command: ±1500 mm/s, inner front-wheel angle ±576 mrad (§2.2).
inline constexpr SignalDef kSigCmdSpeed{"linear_velocity", 0, 0, 16, true, 0.001, -1.5, 1.5, "m/s"};
inline constexpr SignalDef kSigCmdSteer{"steering_angle", 6,     0,    16, true, 0.001,
                                        -0.576,           0.576, "rad"};
inline constexpr SignalDef kSigBrakeCmd{"brake", 0, 0, 8, false, 1, 0, 1, "", kBrakeValues, 2};
inline constexpr SignalDef kSigModeCmd{"control_mode",     0, 0, 8, false, 1, 0, 1, "",
                                       kControlModeValues, 2};
inline constexpr SignalDef kSigSteerZeroCmd{"steer_zero", 0, 0, 8, false, 1, 0, 255, ""};
inline constexpr SignalDef kSigFaultClear{"fault_clear_code", 0, 0, 8, false, 1, 0, 255, ""};
// 0x211 system state (§2.5)
inline constexpr SignalDef kSigVehicleState{"vehicle_state",     0, 0, 8, false, 1, 0, 2, "",
                                            kVehicleStateValues, 3};
inline constexpr SignalDef kSigControlMode{"control_mode",     1, 0, 8, false, 1, 0, 2, "",
                                           kControlModeValues, 3};
inline constexpr SignalDef kSigBattery{"battery_voltage", 2, 0, 16, false, 0.1, 0, 6553.5, "V"};
inline constexpr SignalDef kSigFaultWord{"fault_word", 4, 0, 16, false, 1, 0, 65535, ""};
inline constexpr SignalDef kSigBrakeState{"brake_state", 6, 0, 8, false, 1, 0, 1, "",
                                          kBrakeValues,  2};
inline constexpr SignalDef kSigCount{"count", 7, 0, 8, false, 1, 0, 255, ""};
// 0x221 motion state (§2.6)
inline constexpr SignalDef kSigSpeed{"linear_velocity", 0,      0,    16, true, 0.001,
                                     -32.768,           32.767, "m/s"};
inline constexpr SignalDef kSigSteer{"steering_angle", 6,      0,    16, true, 0.001,
                                     -32.768,          32.767, "rad"};
// 0x251-0x253 motor high-speed feedback (§2.7)
inline constexpr SignalDef kSigMotorRpm{"motor_speed", 0, 0, 16, true, 1, -32768, 32767, "rpm"};
inline constexpr SignalDef kSigMotorCurrent{"motor_current", 2,      0,  16, true, 0.1,
                                            -3276.8,         3276.7, "A"};
inline constexpr SignalDef kSigMotorPosition{
    "motor_position", 4, 0, 32, true, 1, -2147483648.0, 2147483647.0, "pulses"};
// 0x261-0x263 motor low-speed feedback (§2.8, status bits §3.2)
inline constexpr SignalDef kSigDriverVoltage{"driver_voltage", 0,  0, 16, false, 0.1, 0,
                                             6553.5,           "V"};
inline constexpr SignalDef kSigDriverTemp{
    "driver_temperature", 2, 0, 16, true, 1, -32768, 32767, "degC"};
inline constexpr SignalDef kSigMotorTemp{"motor_temperature", 4, 0, 8, true, 1, -128, 127, "degC"};
inline constexpr SignalDef kSigDriverStatus{"driver_status", 5, 0, 8, false, 1, 0, 255, ""};
// 0x43A steering-zero reply (§2.10)
inline constexpr SignalDef kSigSteerZeroReply{"steer_zero_result",   0, 0, 8, false, 1, 0, 255, "",
                                              kSteerZeroReplyValues, 2};
// Accepted-only frames (§2.9, §2.1), documented by the SDK / Scout only.
inline constexpr SignalDef kSigOdomLeft{"left_wheel_odometry", 0,   0, 32, true, 1, -2147483648.0,
                                        2147483647.0,          "mm"};
inline constexpr SignalDef kSigOdomRight{"right_wheel_odometry", 4,   0, 32, true, 1, -2147483648.0,
                                         2147483647.0,           "mm"};
inline constexpr SignalDef kSigBmsSoc{"soc", 0, 0, 8, false, 1, 0, 255, "%"};
inline constexpr SignalDef kSigBmsSoh{"soh", 1, 0, 8, false, 1, 0, 255, "%"};
inline constexpr SignalDef kSigBmsVoltage{"voltage", 2, 0, 16, true, 0.01, -327.68, 327.67, "V"};
inline constexpr SignalDef kSigBmsCurrent{"current", 4, 0, 16, true, 0.1, -3276.8, 3276.7, "A"};
inline constexpr SignalDef kSigBmsTemp{"temperature", 6, 0, 16, true, 0.1, -3276.8, 3276.7, "degC"};
inline constexpr SignalDef kSigBmsAlarm1{"alarm1", 0, 0, 8, false, 1, 0, 255, ""};
inline constexpr SignalDef kSigBmsAlarm2{"alarm2", 1, 0, 8, false, 1, 0, 255, ""};
inline constexpr SignalDef kSigBmsWarn1{"warn1", 2, 0, 8, false, 1, 0, 255, ""};
inline constexpr SignalDef kSigBmsWarn2{"warn2", 3, 0, 8, false, 1, 0, 255, ""};
inline constexpr SignalDef kSigRcSwa{"swa", 0, 0, 2, false, 1, 0, 3, ""};
inline constexpr SignalDef kSigRcSwb{"swb", 0, 2, 2, false, 1, 0, 3, ""};
inline constexpr SignalDef kSigRcSwc{"swc", 0, 4, 2, false, 1, 0, 3, ""};
inline constexpr SignalDef kSigRcSwd{"swd", 0, 6, 2, false, 1, 0, 3, ""};
inline constexpr SignalDef kSigRcRightH{"stick_right_h", 1, 0, 8, true, 1, -128, 127, ""};
inline constexpr SignalDef kSigRcRightV{"stick_right_v", 2, 0, 8, true, 1, -128, 127, ""};
inline constexpr SignalDef kSigRcLeftV{"stick_left_v", 3, 0, 8, true, 1, -128, 127, ""};
inline constexpr SignalDef kSigRcLeftH{"stick_left_h", 4, 0, 8, true, 1, -128, 127, ""};
inline constexpr SignalDef kSigRcVarA{"var_a", 5, 0, 8, true, 1, -128, 127, ""};
inline constexpr SignalDef kSigVerCtrlHw{"controller_hw", 0, 0, 16, false, 1, 0, 65535, ""};
inline constexpr SignalDef kSigVerDrvHw{"driver_hw", 2, 0, 16, false, 1, 0, 65535, ""};
inline constexpr SignalDef kSigVerCtrlSw{"controller_sw", 4, 0, 16, false, 1, 0, 65535, ""};
inline constexpr SignalDef kSigVerDrvSw{"driver_sw", 6, 0, 16, false, 1, 0, 65535, ""};

namespace detail {
inline constexpr const SignalDef* kMotionCommand[] = {&kSigCmdSpeed, &kSigCmdSteer};
inline constexpr const SignalDef* kBrakeCommand[] = {&kSigBrakeCmd};
inline constexpr const SignalDef* kModeCommand[] = {&kSigModeCmd};
inline constexpr const SignalDef* kSteerZeroCommand[] = {&kSigSteerZeroCmd};
inline constexpr const SignalDef* kFaultClearCommand[] = {&kSigFaultClear};
inline constexpr const SignalDef* kSystemState[] = {
    &kSigVehicleState, &kSigControlMode, &kSigBattery, &kSigFaultWord, &kSigBrakeState, &kSigCount};
inline constexpr const SignalDef* kMotionState[] = {&kSigSpeed, &kSigSteer};
inline constexpr const SignalDef* kMotorHigh[] = {&kSigMotorRpm, &kSigMotorCurrent,
                                                  &kSigMotorPosition};
inline constexpr const SignalDef* kMotorLow[] = {&kSigDriverVoltage, &kSigDriverTemp,
                                                 &kSigMotorTemp, &kSigDriverStatus};
inline constexpr const SignalDef* kSteerZeroReply[] = {&kSigSteerZeroReply};
inline constexpr const SignalDef* kOdometry[] = {&kSigOdomLeft, &kSigOdomRight};
inline constexpr const SignalDef* kBmsBasic[] = {&kSigBmsSoc, &kSigBmsSoh, &kSigBmsVoltage,
                                                 &kSigBmsCurrent, &kSigBmsTemp};
inline constexpr const SignalDef* kBmsAlarm[] = {&kSigBmsAlarm1, &kSigBmsAlarm2, &kSigBmsWarn1,
                                                 &kSigBmsWarn2};
inline constexpr const SignalDef* kRcState[] = {
    &kSigRcSwa,    &kSigRcSwb,   &kSigRcSwc,   &kSigRcSwd,  &kSigRcRightH,
    &kSigRcRightV, &kSigRcLeftV, &kSigRcLeftH, &kSigRcVarA, &kSigCount};
inline constexpr const SignalDef* kVersion[] = {&kSigVerCtrlHw, &kSigVerDrvHw, &kSigVerCtrlSw,
                                                &kSigVerDrvSw};
template <std::size_t N>
constexpr std::uint8_t count(const SignalDef* const (&)[N]) {
  return static_cast<std::uint8_t>(N);
}
}  // namespace detail

// Frame ids.
inline constexpr std::uint32_t kIdMotionCommand = 0x111;
inline constexpr std::uint32_t kIdBrakeCommand = 0x131;
inline constexpr std::uint32_t kIdSystemState = 0x211;
inline constexpr std::uint32_t kIdMotionState = 0x221;
inline constexpr std::uint32_t kIdRcState = 0x241;
inline constexpr std::uint32_t kIdMotorHigh1 = 0x251;  // +0 steering, +1 rear right, +2 rear left
inline constexpr std::uint32_t kIdMotorLow1 = 0x261;
inline constexpr std::uint32_t kIdOdometry = 0x311;
inline constexpr std::uint32_t kIdBmsBasic = 0x361;
inline constexpr std::uint32_t kIdBmsAlarm = 0x362;
inline constexpr std::uint32_t kIdVersionReply = 0x41A;
inline constexpr std::uint32_t kIdControlMode = 0x421;
inline constexpr std::uint32_t kIdSteerZero = 0x431;
inline constexpr std::uint32_t kIdSteerZeroReply = 0x43A;
inline constexpr std::uint32_t kIdFaultClear = 0x441;

#define HARMONI_SIGS(a) detail::a, detail::count(detail::a)
inline constexpr FrameDef kHunterFrames[] = {
    {kIdMotionCommand, "MotionCommand", Direction::kHostToBase, 8, 8, 20, FrameUse::kDecoded,
     HARMONI_SIGS(kMotionCommand),
     "Linear speed and inner front-wheel angle; positive angle = left turn. Base times out "
     "after 500 ms."},
    {kIdBrakeCommand, "BrakeCommand", Direction::kHostToBase, 8, 1, 0, FrameUse::kDecoded,
     HARMONI_SIGS(kBrakeCommand), "Parking brake: 0 release, 1 engage. Sheet DLC 1, sent as 8."},
    {kIdSystemState, "SystemState", Direction::kBaseToHost, 8, 8, 100, FrameUse::kDecoded,
     HARMONI_SIGS(kSystemState),
     "Fault word bits differ between the manual (layout A) and the sheet (layout B)."},
    {kIdMotionState, "MotionState", Direction::kBaseToHost, 8, 8, 20, FrameUse::kDecoded,
     HARMONI_SIGS(kMotionState), "Measured linear speed and inner front-wheel angle."},
    {kIdRcState, "RcState", Direction::kBaseToHost, 8, 8, 0, FrameUse::kAcceptedOnly,
     HARMONI_SIGS(kRcState), "RC transmitter state (SDK only, unverified for Hunter 2.0)."},
    {kIdMotorHigh1, "MotorHighSpeed1", Direction::kBaseToHost, 8, 8, 20, FrameUse::kDecoded,
     HARMONI_SIGS(kMotorHigh), "Steering motor driver: speed, current, position."},
    {kIdMotorHigh1 + 1, "MotorHighSpeed2", Direction::kBaseToHost, 8, 8, 20, FrameUse::kDecoded,
     HARMONI_SIGS(kMotorHigh), "Rear-right motor driver: speed, current, position."},
    {kIdMotorHigh1 + 2, "MotorHighSpeed3", Direction::kBaseToHost, 8, 8, 20, FrameUse::kDecoded,
     HARMONI_SIGS(kMotorHigh), "Rear-left motor driver: speed, current, position."},
    {kIdMotorLow1, "MotorLowSpeed1", Direction::kBaseToHost, 8, 8, 100, FrameUse::kDecoded,
     HARMONI_SIGS(kMotorLow), "Steering motor driver: voltage, temperatures, status bits."},
    {kIdMotorLow1 + 1, "MotorLowSpeed2", Direction::kBaseToHost, 8, 8, 100, FrameUse::kDecoded,
     HARMONI_SIGS(kMotorLow), "Rear-right motor driver: voltage, temperatures, status bits."},
    {kIdMotorLow1 + 2, "MotorLowSpeed3", Direction::kBaseToHost, 8, 8, 100, FrameUse::kDecoded,
     HARMONI_SIGS(kMotorLow), "Rear-left motor driver: voltage, temperatures, status bits."},
    {kIdOdometry, "Odometry", Direction::kBaseToHost, 8, 8, 20, FrameUse::kAcceptedOnly,
     HARMONI_SIGS(kOdometry), "Wheel odometry (Scout definition, unverified for Hunter 2.0)."},
    {kIdBmsBasic, "BmsBasic", Direction::kBaseToHost, 8, 8, 0, FrameUse::kAcceptedOnly,
     HARMONI_SIGS(kBmsBasic), "BMS state (SDK only; voltage unit 0.01 V per the SDK)."},
    {kIdBmsAlarm, "BmsAlarm", Direction::kBaseToHost, 8, 8, 0, FrameUse::kAcceptedOnly,
     HARMONI_SIGS(kBmsAlarm), "BMS alarm and warning bytes (SDK only)."},
    {kIdVersionReply, "VersionReply", Direction::kBaseToHost, 8, 8, 0, FrameUse::kAcceptedOnly,
     HARMONI_SIGS(kVersion), "Version reply: high byte major, low byte minor (Scout/SDK v2.x)."},
    {kIdControlMode, "ControlModeCommand", Direction::kHostToBase, 8, 1, 0, FrameUse::kDecoded,
     HARMONI_SIGS(kModeCommand), "0 standby, 1 CAN command mode. Sheet DLC 1, sent as 8."},
    {kIdSteerZero, "SteerZeroCommand", Direction::kHostToBase, 8, 1, 0, FrameUse::kDecoded,
     HARMONI_SIGS(kSteerZeroCommand),
     "Writes the current steering position as zero (0xAA per the sheet). Calibration only."},
    {kIdSteerZeroReply, "SteerZeroReply", Direction::kBaseToHost, 8, 1, 0, FrameUse::kDecoded,
     HARMONI_SIGS(kSteerZeroReply), "Reply to 0x431: 0xEE success."},
    {kIdFaultClear, "FaultClearCommand", Direction::kHostToBase, 8, 1, 0, FrameUse::kDecoded,
     HARMONI_SIGS(kFaultClearCommand),
     "Fault clear; the code tables disagree (0xFF sheet, 0x00 manual): a parameter."},
};
#undef HARMONI_SIGS
inline constexpr std::size_t kHunterFrameCount = sizeof(kHunterFrames) / sizeof(kHunterFrames[0]);

// Index of `id` in kHunterFrames, or kHunterFrameCount if the id is not a Hunter frame.
constexpr std::size_t frame_index(std::uint32_t id) {
  for (std::size_t i = 0; i < kHunterFrameCount; ++i)
    if (kHunterFrames[i].id == id) return i;
  return kHunterFrameCount;
}

// How many frames of the table travel in direction `d`.
constexpr std::size_t frame_count(Direction d) {
  std::size_t n = 0;
  for (const FrameDef& f : kHunterFrames) n += f.dir == d ? 1 : 0;
  return n;
}

// The ids of the frames travelling in direction D, in table order.
template <Direction D>
constexpr std::array<std::uint32_t, frame_count(D)> frame_ids() {
  std::array<std::uint32_t, frame_count(D)> ids{};
  std::size_t n = 0;
  for (const FrameDef& f : kHunterFrames) {
    if (f.dir == D) ids[n++] = f.id;
  }
  return ids;
}
// What the base sends: the host's CAN receive filter passes exactly these.
inline constexpr auto kBaseToHostIds = frame_ids<Direction::kBaseToHost>();
// What the host sends: the emulator's (the base side's) filter.
inline constexpr auto kHostToBaseIds = frame_ids<Direction::kHostToBase>();

// Checks the table's invariants (fields inside the DLC, no overlapping signals, ids unique).
// Returns nullptr if the table is sound, or a sentence naming the offending frame.
const char* validate_frame_table();

}  // namespace harmoni::base
