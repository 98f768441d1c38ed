#include "hal/robot/robot_fields.hpp"

#include <cmath>
#include <cstdio>

#include "firmware/core/params.hpp"

namespace harmoni::hal {
namespace {

using core::ParamId;
using K = RobotFieldKind;

constexpr std::uint16_t P(ParamId id) { return static_cast<std::uint16_t>(id); }

// clang-format off
const RobotField kFields[] = {
    {"base", "wheelbase_m", K::kNumber, P(ParamId::kBaseWheelbase), 0, 0, "m", [](RobotDescription& r) { return &r.base.wheelbase_m; }, nullptr, nullptr, nullptr},
    {"base", "track_m", K::kNumber, P(ParamId::kBaseTrack), 0, 0, "m", [](RobotDescription& r) { return &r.base.track_m; }, nullptr, nullptr, nullptr},
    {"base", "max_central_steer_rad", K::kNumber, P(ParamId::kBaseMaxCentralSteer), 0, 0, "rad", [](RobotDescription& r) { return &r.base.max_central_steer_rad; }, nullptr, nullptr, nullptr},
    {"base", "max_inner_steer_rad", K::kNumber, P(ParamId::kBaseMaxInnerSteer), 0, 0, "rad", [](RobotDescription& r) { return &r.base.max_inner_steer_rad; }, nullptr, nullptr, nullptr},
    {"base", "footprint_length_m", K::kNumber, P(ParamId::kNavFootprintLength), 0, 0, "m", [](RobotDescription& r) { return &r.base.footprint_length_m; }, nullptr, nullptr, nullptr},
    {"base", "footprint_width_m", K::kNumber, P(ParamId::kNavFootprintWidth), 0, 0, "m", [](RobotDescription& r) { return &r.base.footprint_width_m; }, nullptr, nullptr, nullptr},
    {"base", "footprint_rear_m", K::kNumber, P(ParamId::kNavFootprintRear), 0, 0, "m", [](RobotDescription& r) { return &r.base.footprint_rear_m; }, nullptr, nullptr, nullptr},
    {"lidar", "x_m", K::kNumber, P(ParamId::kNavLidarX), 0, 0, "m", [](RobotDescription& r) { return &r.lidar.x_m; }, nullptr, nullptr, nullptr},
    {"lidar", "y_m", K::kNumber, P(ParamId::kNavLidarY), 0, 0, "m", [](RobotDescription& r) { return &r.lidar.y_m; }, nullptr, nullptr, nullptr},
    {"lidar", "z_m", K::kNumber, 0, 0.05, 2.0, "m", [](RobotDescription& r) { return &r.lidar.z_m; }, nullptr, nullptr, nullptr},
    {"lidar", "yaw_rad", K::kNumber, P(ParamId::kNavLidarYaw), 0, 0, "rad", [](RobotDescription& r) { return &r.lidar.yaw_rad; }, nullptr, nullptr, nullptr},
    {"fra", "x_m", K::kNumber, 0, -1.0, 1.5, "m", [](RobotDescription& r) { return &r.fra.x_m; }, nullptr, nullptr, nullptr},
    {"fra", "y_m", K::kNumber, 0, -1.0, 1.0, "m", [](RobotDescription& r) { return &r.fra.y_m; }, nullptr, nullptr, nullptr},
    {"fra", "z_m", K::kNumber, 0, 0.1, 1.5, "m", [](RobotDescription& r) { return &r.fra.z_m; }, nullptr, nullptr, nullptr},
    {"camera", "x_m", K::kNumber, P(ParamId::kArmFraCameraX), 0, 0, "m", [](RobotDescription& r) { return &r.camera.x_m; }, nullptr, nullptr, nullptr},
    {"camera", "y_m", K::kNumber, P(ParamId::kArmFraCameraY), 0, 0, "m", [](RobotDescription& r) { return &r.camera.y_m; }, nullptr, nullptr, nullptr},
    {"camera", "z_m", K::kNumber, P(ParamId::kArmFraCameraZ), 0, 0, "m", [](RobotDescription& r) { return &r.camera.z_m; }, nullptr, nullptr, nullptr},
    {"camera", "fx_px", K::kNumber, 0, 1.0, 20000.0, "px", [](RobotDescription& r) { return &r.camera.fx_px; }, nullptr, nullptr, nullptr},
    {"camera", "fy_px", K::kNumber, 0, 1.0, 20000.0, "px", [](RobotDescription& r) { return &r.camera.fy_px; }, nullptr, nullptr, nullptr},
    {"camera", "cx_px", K::kNumber, 0, 0.0, 20000.0, "px", [](RobotDescription& r) { return &r.camera.cx_px; }, nullptr, nullptr, nullptr},
    {"camera", "cy_px", K::kNumber, 0, 0.0, 20000.0, "px", [](RobotDescription& r) { return &r.camera.cy_px; }, nullptr, nullptr, nullptr},
    {"camera", "width_px", K::kInteger, 0, 1, 20000, "px", nullptr, [](RobotDescription& r) { return &r.camera.width_px; }, nullptr, nullptr},
    {"camera", "height_px", K::kInteger, 0, 1, 20000, "px", nullptr, [](RobotDescription& r) { return &r.camera.height_px; }, nullptr, nullptr},
    {"camera", "calibration_file", K::kFilePath, 0, 0, 0, "", nullptr, nullptr, [](RobotDescription& r) { return &r.camera.calibration_file; }, nullptr},
    {"bin", "x_m", K::kNumber, 0, -1.0, 1.5, "m", [](RobotDescription& r) { return &r.bin.x_m; }, nullptr, nullptr, nullptr},
    {"bin", "y_m", K::kNumber, 0, -1.0, 1.0, "m", [](RobotDescription& r) { return &r.bin.y_m; }, nullptr, nullptr, nullptr},
    {"marker", "id", K::kInteger, P(ParamId::kModesMarkerId), 0, 0, "", nullptr, [](RobotDescription& r) { return &r.marker.id; }, nullptr, nullptr},
    {"marker", "size_m", K::kNumber, 0, 0.005, 1.0, "m", [](RobotDescription& r) { return &r.marker.size_m; }, nullptr, nullptr, nullptr},
    {"marker", "dictionary", K::kDictionary, 0, 0, 0, "", nullptr, nullptr, [](RobotDescription& r) { return &r.marker.dictionary; }, nullptr},
    {"franka", "cutoff_hz", K::kNumber, 0, 10.0, 1000.0, "Hz", [](RobotDescription& r) { return &r.franka.cutoff_hz; }, nullptr, nullptr, nullptr},
    {"franka", "lower_torque_Nm", K::kJoints, 0, 1.0, 200.0, "Nm", [](RobotDescription& r) { return r.franka.lower_torque_Nm.data(); }, nullptr, nullptr, nullptr},
    {"franka", "upper_torque_Nm", K::kJoints, 0, 1.0, 200.0, "Nm", [](RobotDescription& r) { return r.franka.upper_torque_Nm.data(); }, nullptr, nullptr, nullptr},
    {"franka", "lower_force_N", K::kCartesian, 0, 1.0, 200.0, "N (Nm for R P Y)", [](RobotDescription& r) { return r.franka.lower_force_N.data(); }, nullptr, nullptr, nullptr},
    {"franka", "upper_force_N", K::kCartesian, 0, 1.0, 200.0, "N (Nm for R P Y)", [](RobotDescription& r) { return r.franka.upper_force_N.data(); }, nullptr, nullptr, nullptr},
    {"franka", "rt_priority", K::kInteger, 0, 1, 99, "", nullptr, [](RobotDescription& r) { return &r.franka.rt_priority; }, nullptr, nullptr},
    {"franka", "command_timeout_ms", K::kInteger, 0, 1, 100, "ms", nullptr, [](RobotDescription& r) { return &r.franka.command_timeout_ms; }, nullptr, nullptr},
    {"hand", "speed_mps", K::kNumber, 0, 0.001, 0.1, "m/s", [](RobotDescription& r) { return &r.hand.speed_mps; }, nullptr, nullptr, nullptr},
    {"hand", "force_N", K::kNumber, 0, 1.0, 70.0, "N", [](RobotDescription& r) { return &r.hand.force_N; }, nullptr, nullptr, nullptr},
    {"hand", "epsilon_inner_m", K::kNumber, 0, 0.0, 0.08, "m", [](RobotDescription& r) { return &r.hand.epsilon_inner_m; }, nullptr, nullptr, nullptr},
    {"hand", "epsilon_outer_m", K::kNumber, 0, 0.0, 0.08, "m", [](RobotDescription& r) { return &r.hand.epsilon_outer_m; }, nullptr, nullptr, nullptr},
    {"devices", "leader_fci", K::kIpv4, 0, 0, 0, "", nullptr, nullptr, [](RobotDescription& r) { return &r.devices.leader_fci; }, nullptr},
    {"devices", "follower_fci", K::kIpv4, 0, 0, 0, "", nullptr, nullptr, [](RobotDescription& r) { return &r.devices.follower_fci; }, nullptr},
    {"devices", "can", K::kInterface, 0, 0, 0, "", nullptr, nullptr, [](RobotDescription& r) { return &r.devices.can; }, nullptr},
    {"devices", "can_bitrate", K::kInteger, 0, 10000, 1000000, "bit/s", nullptr, [](RobotDescription& r) { return &r.devices.can_bitrate; }, nullptr, nullptr},
    {"devices", "lidar_serial", K::kDevicePath, 0, 0, 0, "", nullptr, nullptr, [](RobotDescription& r) { return &r.devices.lidar_serial; }, nullptr},
    {"devices", "cameras", K::kDeviceList, 0, 0, 0, "", nullptr, nullptr, nullptr, [](RobotDescription& r) { return &r.devices.cameras; }},
};
// clang-format on

const char* const kDictionaries[] = {
    "DICT_4X4_50",         "DICT_4X4_100",       "DICT_4X4_250",       "DICT_4X4_1000",
    "DICT_5X5_50",         "DICT_5X5_100",       "DICT_5X5_250",       "DICT_5X5_1000",
    "DICT_6X6_50",         "DICT_6X6_100",       "DICT_6X6_250",       "DICT_6X6_1000",
    "DICT_7X7_50",         "DICT_7X7_100",       "DICT_7X7_250",       "DICT_7X7_1000",
    "DICT_ARUCO_ORIGINAL", "DICT_APRILTAG_16h5", "DICT_APRILTAG_25h9", "DICT_APRILTAG_36h10",
    "DICT_APRILTAG_36h11"};
// How many ids each holds (../shared/reference/aruco-opencv46.md §4).
const int kDictionaryIds[] = {50,   100, 250, 1000, 50,   100,  250, 1000, 50,   100, 250,
                              1000, 50,  100, 250,  1000, 1024, 30,  35,   2320, 587};

// "1.5", "-1.0", "0.05": a number with at least one decimal, so a range reads as metres.
std::string decimal(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  std::string s = b;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

const char* const* aruco_dictionary_names(std::size_t& count) {
  count = sizeof kDictionaries / sizeof kDictionaries[0];
  return kDictionaries;
}

int aruco_dictionary_index(const std::string& name) {
  std::size_t n = 0;
  const char* const* names = aruco_dictionary_names(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (name == names[i]) return static_cast<int>(i);
  }
  return -1;
}

int aruco_dictionary_ids(int index) {
  return index >= 0 && index < static_cast<int>(sizeof kDictionaryIds / sizeof kDictionaryIds[0])
             ? kDictionaryIds[index]
             : 0;
}

const RobotField* robot_fields(std::size_t& count) {
  count = sizeof kFields / sizeof kFields[0];
  return kFields;
}

std::size_t robot_field_length(const RobotField& f) {
  return f.kind == K::kJoints ? 7 : f.kind == K::kCartesian ? 6 : 1;
}

void robot_field_range(const RobotField& f, double& min, double& max) {
  min = f.min;
  max = f.max;
  if (f.param_id != 0) {
    const core::ParamDef* d = core::find_param(f.param_id);
    min = d->min;
    max = d->max;
  }
}

std::string robot_field_expectation(const RobotField& f) {
  double lo = 0, hi = 0;
  robot_field_range(f, lo, hi);
  const std::string unit = *f.unit ? std::string(" ") + f.unit : std::string();
  switch (f.kind) {
    case K::kNumber:
      return "expected a number in [" + decimal(lo) + ", " + decimal(hi) + "]" + unit;
    case K::kInteger:
      return "expected an integer in [" + std::to_string(std::lround(lo)) + ", " +
             std::to_string(std::lround(hi)) + "]" + unit;
    case K::kIpv4:
      return "expected an IPv4 address such as \"172.16.0.2\"";
    case K::kInterface:
      return "expected a network interface name such as \"can0\" (1 to 15 characters, no '/' "
             "or spaces)";
    case K::kDevicePath:
      return "expected a device path under /dev/, such as \"/dev/ttyUSB0\"";
    case K::kDeviceList:
      return "expected an array of 1 to 4 device paths under /dev/, such as [\"/dev/video0\"]";
    case K::kJoints:
      return "expected an array of 7 numbers (joints 1 to 7), each in [" + decimal(lo) + ", " +
             decimal(hi) + "]" + unit;
    case K::kCartesian:
      return "expected an array of 6 numbers (x y z R P Y), each in [" + decimal(lo) + ", " +
             decimal(hi) + "]" + unit;
    case K::kFilePath:
      return "expected a file path as a string, or \"\" for none";
    case K::kDictionary:
      return "expected an OpenCV predefined ArUco dictionary such as \"DICT_4X4_50\" "
             "(DICT_4X4_50 ... DICT_7X7_1000, DICT_ARUCO_ORIGINAL, DICT_APRILTAG_16h5 ... "
             "DICT_APRILTAG_36h11)";
  }
  return "?";
}

}  // namespace harmoni::hal
