#include "hal/robot/robot_description.hpp"

#include <arpa/inet.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "hal/common/read_file.hpp"
#include "hal/common/toml_fields.hpp"
#include "hal/robot/robot_fields.hpp"

namespace harmoni::hal {
namespace {

using K = RobotFieldKind;

// The built-in description; hal/robot/hunter-panda.toml says where each value comes from.
RobotDescription make_builtin() {
  RobotDescription r;
  r.base = {0.650, 0.605, 0.461, 0.576, 0.98, 0.75, 0.21};
  r.lidar = {0.25, 0.0, 0.30, 0.0};
  r.fra = {0.62, -0.25, 0.35};
  r.camera = {0.05, 0.0, 0.0, 920.0, 920.0, 640.0, 360.0, 1280, 720, ""};
  r.bin = {0.422, 0.33};
  r.marker = {7, 0.03, "DICT_4X4_50"};
  // Franka's examples' collision thresholds (lower = upper: contact and reflex at once).
  r.franka.cutoff_hz = 100.0;
  r.franka.lower_torque_Nm = {20.0, 20.0, 18.0, 18.0, 16.0, 14.0, 12.0};
  r.franka.upper_torque_Nm = r.franka.lower_torque_Nm;
  r.franka.lower_force_N = {20.0, 20.0, 20.0, 25.0, 25.0, 25.0};
  r.franka.upper_force_N = r.franka.lower_force_N;
  r.franka.rt_priority = 80;
  r.franka.command_timeout_ms = 5;
  r.hand = {0.1, 40.0, 0.01, 0.04};
  r.devices = {"172.16.0.2", "172.16.1.2", "can0", 500000, "/dev/ttyUSB0", {"/dev/video0"}};
  return r;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearest(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

// What the file holds, for "got ...": strings quoted, numbers as written, else the kind.
std::string shown(const toml::node& n) {
  if (const auto* s = n.as_string()) return "'" + s->get() + "'";
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) {
    std::ostringstream o;
    o << f->get();
    return o.str();
  }
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  return "a date or time";
}

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

bool is_interface(const std::string& s) {
  return !s.empty() && s.size() <= 15 && s != "." && s != ".." &&
         s.find_first_of("/ \t\n:") == std::string::npos;
}

bool is_device(const std::string& s) { return s.size() > 5 && s.compare(0, 5, "/dev/") == 0; }

bool is_path_or_empty(const std::string& s) {
  return s.size() < 4096 && s.find('\0') == std::string::npos;
}

template <std::size_t N>
bool lower_le_upper(const std::array<double, N>& lower, const std::array<double, N>& upper) {
  for (std::size_t i = 0; i < N; ++i) {
    if (lower[i] > upper[i]) return false;
  }
  return true;
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  // Reads one field from its section's table into r; false (error_ set) when it is wrong.
  bool field(const RobotField& f, const toml::table& sec, int sec_line, RobotDescription& r) {
    const std::string name = std::string(f.section) + "." + f.key;
    const toml::node* n = sec.get(f.key);
    if (n == nullptr) {
      return fail(sec_line, name + ": missing (" + robot_field_expectation(f) + ")");
    }
    const int line = static_cast<int>(n->source().begin.line);
    const std::string bad = name + ": " + robot_field_expectation(f) + ", got " + shown(*n);
    double lo = 0, hi = 0;
    robot_field_range(f, lo, hi);
    switch (f.kind) {
      case K::kNumber: {
        if (!n->is_number()) return fail(line, bad);
        const double v = n->value<double>().value_or(NAN);
        if (!std::isfinite(v) || v < lo || v > hi) return fail(line, bad);
        *f.number(r) = v;
        return true;
      }
      case K::kInteger: {
        if (!n->is_integer()) return fail(line, bad);
        const auto v = n->as_integer()->get();
        if (static_cast<double>(v) < lo || static_cast<double>(v) > hi) return fail(line, bad);
        *f.integer(r) = static_cast<int>(v);
        return true;
      }
      case K::kIpv4:
      case K::kInterface:
      case K::kDevicePath:
      case K::kFilePath:
      case K::kDictionary: {
        const auto* s = n->as_string();
        if (s == nullptr) return fail(line, bad);
        const std::string& v = s->get();
        const bool ok = f.kind == K::kIpv4         ? is_ipv4(v)
                        : f.kind == K::kInterface  ? is_interface(v)
                        : f.kind == K::kFilePath   ? is_path_or_empty(v)
                        : f.kind == K::kDictionary ? aruco_dictionary_index(v) >= 0
                                                   : is_device(v);
        if (!ok) return fail(line, bad);
        *f.text(r) = v;
        return true;
      }
      case K::kDeviceList: {
        const auto* a = n->as_array();
        if (a == nullptr || a->empty() || a->size() > 4) return fail(line, bad);
        std::vector<std::string> out;
        for (const toml::node& e : *a) {
          const auto* s = e.as_string();
          if (s == nullptr || !is_device(s->get())) {
            return fail(static_cast<int>(e.source().begin.line),
                        name + ": " + robot_field_expectation(f) + ", got " + shown(e));
          }
          out.push_back(s->get());
        }
        *f.list(r) = std::move(out);
        return true;
      }
      case K::kJoints:
      case K::kCartesian: {
        const auto* a = n->as_array();
        if (a == nullptr || a->size() != robot_field_length(f)) return fail(line, bad);
        double* out = f.number(r);
        for (std::size_t i = 0; i < a->size(); ++i) {
          const toml::node& e = *a->get(i);
          const double v = e.is_number() ? e.value<double>().value_or(NAN) : NAN;
          if (!std::isfinite(v) || v < lo || v > hi) {
            return fail(static_cast<int>(e.source().begin.line),
                        name + "[" + std::to_string(i + 1) + "]: " + robot_field_expectation(f) +
                            ", got " + shown(e));
          }
          out[i] = v;
        }
        return true;
      }
    }
    return fail(line, bad);
  }

  bool fail(int line, const std::string& what) {
    error_ = source_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what;
    return false;
  }

  const std::string& error() const { return error_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::string error_;
};

}  // namespace

double RobotDescription::min_turn_radius_m() const {
  return base.wheelbase_m / std::tan(base.max_central_steer_rad);
}
double RobotDescription::footprint_center_offset_m() const {
  return base.footprint_length_m / 2 - base.footprint_rear_m;
}
int RobotDescription::Marker::dictionary_index() const {
  return aruco_dictionary_index(dictionary);
}
double RobotDescription::camera_hfov_rad() const {
  return 2.0 * std::atan(camera.width_px / (2.0 * camera.fx_px));
}
double RobotDescription::camera_vfov_rad() const {
  return 2.0 * std::atan(camera.height_px / (2.0 * camera.fy_px));
}

const RobotDescription& builtin_robot() {
  static const RobotDescription r = make_builtin();
  return r;
}

RobotLoad parse_robot(const std::string& text, const std::string& source) {
  RobotLoad out;
  Reader rd(source);
  // Text toml++ 3.3 cannot be trusted with is refused before it sees it (toml_fields.hpp).
  if (std::string e = toml_text_check(text); !e.empty()) {
    out.error = source + ":" + e;
    return out;
  }
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    rd.fail(static_cast<int>(e.source().begin.line), std::string(e.description()));
    out.error = rd.error();
    return out;
  }
  std::size_t count = 0;
  const RobotField* fields = robot_fields(count);
  std::vector<std::string> sections;
  for (std::size_t i = 0; i < count; ++i) {
    if (std::find(sections.begin(), sections.end(), fields[i].section) == sections.end())
      sections.emplace_back(fields[i].section);
  }
  // Unknown sections and keys first, in file order, each with the nearest known name.
  for (const auto& [sk, sv] : doc) {
    const std::string s(sk.str());
    const int line = static_cast<int>(sk.source().begin.line);
    if (std::find(sections.begin(), sections.end(), s) == sections.end() || !sv.is_table()) {
      rd.fail(line, s + ": unknown " + (sv.is_table() ? "section" : "key") + " (did you mean [" +
                        nearest(s, sections) + "]?)");
      out.error = rd.error();
      return out;
    }
    std::vector<std::string> keys;
    for (std::size_t i = 0; i < count; ++i) {
      if (s == fields[i].section) keys.emplace_back(fields[i].key);
    }
    for (const auto& [k, v] : *sv.as_table()) {
      const std::string key(k.str());
      if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
      rd.fail(static_cast<int>(k.source().begin.line),
              s + "." + key + ": unknown key (did you mean " + s + "." + nearest(key, keys) + "?)");
      out.error = rd.error();
      return out;
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    const RobotField& f = fields[i];
    const toml::table* sec = doc[f.section].as_table();
    if (sec == nullptr) {
      rd.fail(0, std::string("[") + f.section + "] is missing");
      out.error = rd.error();
      return out;
    }
    if (!rd.field(f, *sec, static_cast<int>(sec->source().begin.line), out.robot)) {
      out.error = rd.error();
      return out;
    }
  }
  // Facts that only make sense together.
  const RobotDescription& r = out.robot;
  const char* cross = nullptr;
  std::string id_cross;
  if (r.base.footprint_rear_m >= r.base.footprint_length_m) {
    cross =
        "base.footprint_rear_m must be less than base.footprint_length_m (the footprint "
        "would lie wholly behind the rear axle)";
  } else if (r.camera.cx_px > r.camera.width_px || r.camera.cy_px > r.camera.height_px) {
    cross = "camera.cx_px and camera.cy_px must lie inside the image (width_px x height_px)";
  } else if (r.marker.id >= aruco_dictionary_ids(r.marker.dictionary_index())) {
    id_cross = "marker.id " + std::to_string(r.marker.id) + " is not in " + r.marker.dictionary +
               " (ids 0 to " +
               std::to_string(aruco_dictionary_ids(r.marker.dictionary_index()) - 1) + ")";
    cross = id_cross.c_str();
  } else if (!lower_le_upper(r.franka.lower_torque_Nm, r.franka.upper_torque_Nm)) {
    cross =
        "franka.lower_torque_Nm must not exceed franka.upper_torque_Nm for any joint (the "
        "contact flag comes before the collision reflex)";
  } else if (!lower_le_upper(r.franka.lower_force_N, r.franka.upper_force_N)) {
    cross =
        "franka.lower_force_N must not exceed franka.upper_force_N for any axis (the contact "
        "flag comes before the collision reflex)";
  }
  if (cross != nullptr) {
    rd.fail(0, cross);
    out.error = rd.error();
    return out;
  }
  out.ok = true;
  return out;
}

RobotLoad load_robot_file(const std::string& path) {
  std::string text;
  if (std::string e = read_regular_file(path, kMaxTextFileBytes, text, "robot file"); !e.empty()) {
    RobotLoad out;
    out.error = e;
    return out;
  }
  return parse_robot(text, path);
}

std::vector<std::string> robot_differences(const RobotDescription& a, const RobotDescription& b) {
  RobotDescription x = a, y = b;
  std::vector<std::string> out;
  std::size_t count = 0;
  const RobotField* fields = robot_fields(count);
  for (std::size_t i = 0; i < count; ++i) {
    const RobotField& f = fields[i];
    bool same = true;
    switch (f.kind) {
      case K::kNumber:
        same = *f.number(x) == *f.number(y);
        break;
      case K::kInteger:
        same = *f.integer(x) == *f.integer(y);
        break;
      case K::kIpv4:
      case K::kInterface:
      case K::kDevicePath:
      case K::kFilePath:
      case K::kDictionary:
        same = *f.text(x) == *f.text(y);
        break;
      case K::kDeviceList:
        same = *f.list(x) == *f.list(y);
        break;
      case K::kJoints:
      case K::kCartesian:
        same = std::equal(f.number(x), f.number(x) + robot_field_length(f), f.number(y));
        break;
    }
    if (!same) out.push_back(std::string(f.section) + "." + f.key);
  }
  return out;
}

}  // namespace harmoni::hal
