#pragma once
// The robot file's schema: one row per field (section, key, kind, range, unit, where it lives in
// RobotDescription). The loader, the differences and the tests walk this one table, so a field
// added to the struct and the table is checked, compared and required everywhere at once.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/robot/robot_description.hpp"

namespace harmoni::hal {

enum class RobotFieldKind : std::uint8_t {
  kNumber,      // a TOML float or integer, finite, in [min, max]
  kInteger,     // a TOML integer in [min, max]
  kIpv4,        // a string holding a dotted IPv4 address
  kInterface,   // a string holding a network interface name
  kDevicePath,  // a string holding a path under /dev/
  kDeviceList,  // an array of 1 to 4 such paths
  kJoints,      // an array of 7 numbers (joints 1 to 7), each finite and in [min, max]
  kCartesian,   // an array of 6 numbers (x y z R P Y), each finite and in [min, max]
  kFilePath,    // a string holding a file path, or "" for none
  kDictionary,  // a string naming an OpenCV predefined ArUco dictionary ("DICT_4X4_50")
};

// The OpenCV predefined ArUco dictionaries by name, in PREDEFINED_DICTIONARY_NAME order (the
// index is the enum's value; OpenCV 4.6 and later agree on it).
const char* const* aruco_dictionary_names(std::size_t& count);
int aruco_dictionary_index(const std::string& name);  // -1 when it names none
int aruco_dictionary_ids(int index);                  // ids 0 .. this - 1; 0 when unknown

struct RobotField {
  const char* section;
  const char* key;
  RobotFieldKind kind;
  // Range of a number or integer. When param_id is not 0 the range is that firmware parameter's
  // (the value is handed to it), so the file can never hold a value the firmware refuses.
  std::uint16_t param_id;
  double min, max;
  const char* unit;
  double* (*number)(RobotDescription&);  // kNumber; an array kind's first
  int* (*integer)(RobotDescription&);    // kInteger
  std::string* (*text)(
      RobotDescription&);  // kIpv4, kInterface, kDevicePath, kFilePath, kDictionary
  std::vector<std::string>* (*list)(RobotDescription&);  // kDeviceList
};

const RobotField* robot_fields(std::size_t& count);
// How many numbers an array kind holds (7, 6), else 1.
std::size_t robot_field_length(const RobotField& f);
// The field's range (the parameter's when it has one).
void robot_field_range(const RobotField& f, double& min, double& max);
// "expected a number in [-1.0, 1.5] m" and the like.
std::string robot_field_expectation(const RobotField& f);

}  // namespace harmoni::hal
