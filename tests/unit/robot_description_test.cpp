// The robot file (hal/robot): the shipped file is the built-in description, every field is
// required and checked with the line and key named, unknown names get the nearest known one.
#include "hal/robot/robot_description.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "firmware/core/params.hpp"
#include "hal/robot/robot_fields.hpp"
#include "hal/robot/robot_params.hpp"

namespace harmoni::hal {
namespace {

const std::string kFile = std::string(HARMONI_SOURCE_DIR) + "/hal/robot/hunter-panda.toml";

std::string shipped_text() {
  std::ifstream f(kFile);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The shipped text with the first line that starts with `key =` replaced (or removed when
// `line` is empty); the 1-based number of that line in `at`.
std::string with_line(const std::string& key, const std::string& line, int* at = nullptr) {
  std::istringstream in(shipped_text());
  std::string out, l;
  int n = 0;
  bool done = false;
  while (std::getline(in, l)) {
    ++n;
    if (!done && l.rfind(key + " =", 0) == 0) {
      done = true;
      if (at) *at = n;
      if (!line.empty()) out += line + "\n";
      continue;
    }
    out += l + "\n";
  }
  EXPECT_TRUE(done) << key;
  return out;
}

TEST(RobotFile, ShippedFileIsTheBuiltInDescriptionFieldByField) {
  const RobotLoad r = load_robot_file(kFile);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(robot_differences(r.robot, builtin_robot()).empty());
  for (const std::string& d : robot_differences(r.robot, builtin_robot())) ADD_FAILURE() << d;
}

TEST(RobotFile, DifferencesNameEveryChangedField) {
  RobotDescription b = builtin_robot();
  b.lidar.x_m = 0.40;
  b.franka.upper_force_N[5] = 30.0;
  b.hand.epsilon_inner_m = 0.02;
  b.devices.cameras.push_back("/dev/video2");
  const auto d = robot_differences(builtin_robot(), b);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0], "lidar.x_m");
  EXPECT_EQ(d[1], "franka.upper_force_N");
  EXPECT_EQ(d[2], "hand.epsilon_inner_m");
  EXPECT_EQ(d[3], "devices.cameras");
}

TEST(RobotFile, EveryFieldIsRequired) {
  std::size_t n = 0;
  const RobotField* f = robot_fields(n);
  ASSERT_GT(n, 30u);
  for (std::size_t i = 0; i < n; ++i) {
    // Remove the field's line from its section.
    std::istringstream in(shipped_text());
    std::string text, l, section;
    bool removed = false;
    while (std::getline(in, l)) {
      if (!l.empty() && l[0] == '[') section = l.substr(1, l.find(']') - 1);
      if (!removed && section == f[i].section && l.rfind(std::string(f[i].key) + " =", 0) == 0) {
        removed = true;
        continue;
      }
      text += l + "\n";
    }
    ASSERT_TRUE(removed) << f[i].section << "." << f[i].key;
    const RobotLoad r = parse_robot(text, "hunter-panda.toml");
    EXPECT_FALSE(r.ok);
    const std::string want = std::string(f[i].section) + "." + f[i].key + ": missing (expected";
    EXPECT_NE(r.error.find(want), std::string::npos) << r.error;
  }
}

TEST(RobotFile, WrongTypeNamesTheLineAndTheKey) {
  int line = 0;
  const std::string text = with_line("x_m", "x_m = \"abc\"", &line);  // [base] has none: lidar
  const RobotLoad r = parse_robot(text, "hunter-panda.toml");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error, "hunter-panda.toml:" + std::to_string(line) +
                         ": lidar.x_m: expected a number in [-1.0, 1.5] m, got 'abc'");
}

TEST(RobotFile, OutOfRangeUsesTheFirmwareParameterRange) {
  int line = 0;
  const RobotLoad r =
      parse_robot(with_line("max_central_steer_rad", "max_central_steer_rad = 0.6", &line), "f");
  ASSERT_FALSE(r.ok);
  const core::ParamDef* d = core::find_param("base.max_central_steer");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->max, 0.461);
  EXPECT_EQ(r.error, "f:" + std::to_string(line) +
                         ": base.max_central_steer_rad: expected a number in [0.05, 0.461] rad, "
                         "got 0.6");
}

TEST(RobotFile, RefusesNonFiniteNumbersFloatIdsAndBadDevices) {
  EXPECT_NE(parse_robot(with_line("wheelbase_m", "wheelbase_m = nan"), "f")
                .error.find("base.wheelbase_m: expected a number in [0.3, 1.5] m, got nan"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("id", "id = 7.0"), "f")
                .error.find("marker.id: expected an integer in [0, 1023], got 7"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("leader_fci", "leader_fci = \"172.16.0\""), "f")
                .error.find("devices.leader_fci: expected an IPv4 address"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("can", "can = \"can/0\""), "f")
                .error.find("devices.can: expected a network interface name"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("lidar_serial", "lidar_serial = \"ttyUSB0\""), "f")
                .error.find("devices.lidar_serial: expected a device path under /dev/"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("cameras", "cameras = []"), "f")
                .error.find("devices.cameras: expected an array of 1 to 4 device paths"),
            std::string::npos);
  // An integer is a number: 1 m is fine where 1.0 m is.
  EXPECT_TRUE(parse_robot(with_line("footprint_length_m", "footprint_length_m = 1"), "f").ok);
}

TEST(RobotFile, UnknownKeysAndSectionsGetTheNearestName) {
  int line = 0;
  RobotLoad r = parse_robot(with_line("yaw_rad", "yaw_rad = 0.0\nyaw_deg = 0.0", &line), "f");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error, "f:" + std::to_string(line + 1) +
                         ": lidar.yaw_deg: unknown key (did you mean lidar.yaw_rad?)");
  r = parse_robot(shipped_text() + "\n[lidr]\nx_m = 0.1\n", "f");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find(": lidr: unknown section (did you mean [lidar]?)"), std::string::npos)
      << r.error;
}

TEST(RobotFile, SyntaxErrorsAndMissingFilesSaySo) {
  const RobotLoad r = parse_robot("[base]\nwheelbase_m = = 1\n", "f.toml");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.rfind("f.toml:2: ", 0), 0u) << r.error;
  const RobotLoad m = load_robot_file("/nonexistent/robot.toml");
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.error, "cannot open robot file '/nonexistent/robot.toml': No such file or directory");
}

TEST(RobotFile, FactsThatOnlyMakeSenseTogether) {
  const RobotLoad r = parse_robot(with_line("footprint_rear_m", "footprint_rear_m = 1.0"), "f");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("base.footprint_rear_m must be less than base.footprint_length_m"),
            std::string::npos)
      << r.error;
}

TEST(RobotFile, MarkerDictionaryAndCalibrationFile) {
  EXPECT_EQ(builtin_robot().marker.dictionary_index(), 0);  // DICT_4X4_50
  EXPECT_EQ(builtin_robot().camera.calibration_file, "");
  const RobotLoad five = parse_robot(with_line("dictionary", "dictionary = \"DICT_5X5_100\""), "f");
  ASSERT_TRUE(five.ok) << five.error;
  EXPECT_EQ(five.robot.marker.dictionary_index(), 5);
  int line = 0;
  const RobotLoad bad =
      parse_robot(with_line("dictionary", "dictionary = \"DICT_4x4_50\"", &line), "f");
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("f:" + std::to_string(line) +
                           ": marker.dictionary: expected an OpenCV predefined ArUco dictionary"),
            std::string::npos)
      << bad.error;
  EXPECT_NE(parse_robot(with_line("dictionary", "dictionary = 4"), "f")
                .error.find("marker.dictionary: expected"),
            std::string::npos);
  // The id must exist in the dictionary: DICT_4X4_50 has ids 0 to 49.
  const RobotLoad far = parse_robot(with_line("id", "id = 50"), "f");
  EXPECT_FALSE(far.ok);
  EXPECT_NE(far.error.find("marker.id 50 is not in DICT_4X4_50 (ids 0 to 49)"), std::string::npos)
      << far.error;
  const RobotLoad cal =
      parse_robot(with_line("calibration_file", "calibration_file = \"cam.yaml\""), "f");
  ASSERT_TRUE(cal.ok) << cal.error;
  EXPECT_EQ(cal.robot.camera.calibration_file, "cam.yaml");
  EXPECT_NE(parse_robot(with_line("calibration_file", "calibration_file = 3"), "f")
                .error.find("camera.calibration_file: expected a file path as a string"),
            std::string::npos);
}

TEST(RobotFile, FrankaArraysNeedTheirLengthAndEveryEntryInRange) {
  RobotLoad r = parse_robot(with_line("lower_torque_Nm", "lower_torque_Nm = [20.0, 20.0]"), "f");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find(": franka.lower_torque_Nm: expected an array of 7 numbers (joints 1 to "
                         "7), each in [1.0, 200.0] Nm, got an array"),
            std::string::npos)
      << r.error;
  int line = 0;
  r = parse_robot(
      with_line("upper_force_N", "upper_force_N = [20.0, 20.0, 20.0, 25.0, 25.0, inf]", &line),
      "f");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error, "f:" + std::to_string(line) +
                         ": franka.upper_force_N[6]: expected an array of 6 numbers (x y z R P Y), "
                         "each in [1.0, 200.0] N (Nm for R P Y), got inf");
  r = parse_robot(with_line("lower_force_N", "lower_force_N = [20, 20, 20, 25, 25, \"25\"]"), "f");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("franka.lower_force_N[6]: "), std::string::npos) << r.error;
  // Integers are numbers here too.
  r = parse_robot(with_line("upper_torque_Nm", "upper_torque_Nm = [30, 30, 30, 30, 20, 20, 20]"),
                  "f");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.robot.franka.upper_torque_Nm[6], 20.0);
}

TEST(RobotFile, CollisionLowerThresholdsMayNotExceedTheUpperOnes) {
  RobotLoad r = parse_robot(
      with_line("lower_torque_Nm", "lower_torque_Nm = [20, 20, 18, 18, 16, 14, 13]"), "f");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("franka.lower_torque_Nm must not exceed franka.upper_torque_Nm"),
            std::string::npos)
      << r.error;
  r = parse_robot(with_line("lower_force_N", "lower_force_N = [21, 20, 20, 25, 25, 25]"), "f");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("franka.lower_force_N must not exceed franka.upper_force_N"),
            std::string::npos)
      << r.error;
}

TEST(RobotFile, FrankaHandAndDeviceScalarsAreRangeChecked) {
  EXPECT_NE(parse_robot(with_line("cutoff_hz", "cutoff_hz = 5.0"), "f")
                .error.find("franka.cutoff_hz: expected a number in [10.0, 1000.0] Hz, got 5"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("rt_priority", "rt_priority = 0"), "f")
                .error.find("franka.rt_priority: expected an integer in [1, 99], got 0"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("command_timeout_ms", "command_timeout_ms = 5.5"), "f")
                .error.find("franka.command_timeout_ms: expected an integer in [1, 100] ms"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("force_N", "force_N = 100.0"), "f")
                .error.find("hand.force_N: expected a number in [1.0, 70.0] N, got 100"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("epsilon_outer_m", "epsilon_outer_m = -0.01"), "f")
                .error.find("hand.epsilon_outer_m: expected a number in [0.0, 0.08] m"),
            std::string::npos);
  EXPECT_NE(parse_robot(with_line("can_bitrate", "can_bitrate = 5000"), "f")
                .error.find("devices.can_bitrate: expected an integer in [10000, 1000000] bit/s"),
            std::string::npos);
}

TEST(RobotFile, TheBuiltInFrankaSettingsAreTheAdaptersDefaults) {
  const RobotDescription& r = builtin_robot();
  EXPECT_EQ(r.franka.cutoff_hz, 100.0);
  EXPECT_EQ(r.franka.rt_priority, 80);
  EXPECT_EQ(r.franka.command_timeout_ms, 5);
  const std::array<double, 7> tau = {20.0, 20.0, 18.0, 18.0, 16.0, 14.0, 12.0};
  EXPECT_EQ(r.franka.lower_torque_Nm, tau);
  EXPECT_EQ(r.franka.upper_torque_Nm, tau);
  const std::array<double, 6> force = {20.0, 20.0, 20.0, 25.0, 25.0, 25.0};
  EXPECT_EQ(r.franka.lower_force_N, force);
  EXPECT_EQ(r.franka.upper_force_N, force);
  EXPECT_EQ(r.hand.speed_mps, 0.1);
  EXPECT_EQ(r.hand.force_N, 40.0);
  EXPECT_EQ(r.devices.can_bitrate, 500000);
}

TEST(RobotFile, DerivedValuesAreDerived) {
  const RobotDescription& r = builtin_robot();
  EXPECT_NEAR(r.min_turn_radius_m(), 0.650 / std::tan(0.461), 1e-12);
  EXPECT_NEAR(r.min_turn_radius_m(), 1.309, 0.001);  // hunter-can.md §5.1: about 1.31 m
  EXPECT_NEAR(r.footprint_center_offset_m(), 0.28, 1e-12);
  EXPECT_NEAR(r.camera_hfov_rad(), 2 * std::atan(640.0 / 920.0), 1e-12);
}

// The table's defaults are the built-in robot's values, so harmoni-fw without a robot file
// runs the built-in geometry and the simulator needs no init frame for it.
TEST(RobotFile, ParameterDefaultsAreTheBuiltInRobot) {
  const core::ParamStore defaults;
  for (const core::ParamAssignment& a : robot_param_assignments(builtin_robot())) {
    EXPECT_EQ(a.value.value, defaults.value_at(core::param_index(a.id)))
        << core::find_param(a.id)->name;
  }
}

}  // namespace
}  // namespace harmoni::hal
