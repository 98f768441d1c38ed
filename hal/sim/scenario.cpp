#include "hal/sim/scenario.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>

#include "hal/common/read_file.hpp"
#include "hal/common/toml_fields.hpp"

namespace harmoni::hal {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class Reader {
 public:
  explicit Reader(const TomlFields& doc) : doc_(doc) {}

  const TomlField* find(const std::string& key) const {
    for (const TomlField& f : doc_.values) {
      if (f.key == key) return &f;
    }
    return nullptr;
  }
  // Reads an optional number (an integer or a float); range-checked. Sets error_ on failure.
  void number(const std::string& key, double& out, double lo, double hi) {
    const TomlField* f = use(key);
    if (f == nullptr || !error_.empty()) return;
    if (!f->node->is_number()) {
      fail(*f, "must be a number");
      return;
    }
    const double v = toml_number(*f->node);
    if (!(v >= lo && v <= hi)) {
      fail(*f, "= " + fmt(v) + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    } else {
      out = v;
    }
  }
  void text(const std::string& key, std::string& out) {
    const TomlField* f = use(key);
    if (f == nullptr || !error_.empty()) return;
    if (!f->node->is_string()) {
      fail(*f, "must be a string in quotes");
    } else {
      out = *f->node->value<std::string>();
    }
  }
  // An optional whole number lo..hi: 7.5 or 7.0e0 is refused, not cut to 7.
  void whole(const std::string& key, unsigned& out, unsigned lo, unsigned hi) {
    const TomlField* f = use(key);
    if (f == nullptr || !error_.empty()) return;
    const std::optional<std::int64_t> v = f->node->value_exact<std::int64_t>();
    if (!f->node->is_integer() || !v) {
      fail(*f, "must be a whole number");
    } else if (*v < static_cast<std::int64_t>(lo) || *v > static_cast<std::int64_t>(hi)) {
      fail(*f, "= " + std::to_string(*v) + " is outside [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
    } else {
      out = static_cast<unsigned>(*v);
    }
  }
  // An array of finite numbers, each lo..hi.
  void array(const std::string& key, std::vector<double>& out, double lo, double hi) {
    const TomlField* f = use(key);
    if (f == nullptr || !error_.empty()) return;
    const toml::array* a = f->node->as_array();
    bool numbers = a != nullptr;
    std::vector<double> v;
    for (std::size_t i = 0; numbers && i < a->size(); ++i) {
      numbers = (*a)[i].is_number();
      v.push_back(toml_number((*a)[i]));
    }
    if (!numbers) {
      fail(*f, "must be an array of numbers");
      return;
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(v[i] >= lo && v[i] <= hi)) {
        fail(*f, "item " + std::to_string(i + 1) + " = " + fmt(v[i]) + " is outside [" + fmt(lo) +
                     ", " + fmt(hi) + "]");
        return;
      }
    }
    out = v;
  }
  void fail(const TomlField& f, const std::string& what) {
    if (error_.empty()) error_ = "line " + std::to_string(f.line) + ": " + f.key + " " + what;
  }
  void fail_plain(const std::string& what) {
    if (error_.empty()) error_ = what;
  }
  // Every key of the file must have been read: a misspelt key is an error, not a silent default.
  void check_unused() {
    for (const TomlField& f : doc_.values) {
      if (used_.count(f.key) == 0) fail(f, "is not a scenario field");
    }
  }
  const std::string& error() const { return error_; }

 private:
  const TomlField* use(const std::string& key) {
    used_.insert(key);
    return find(key);
  }
  static std::string fmt(double d) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", d);
    return b;
  }
  const TomlFields& doc_;
  std::set<std::string> used_;
  std::string error_;
};

}  // namespace

const char* obstacle_kind_name(ObstacleKind k) {
  switch (k) {
    case ObstacleKind::Known:
      return "known";
    case ObstacleKind::SemiKnown:
      return "semi_known";
    case ObstacleKind::Unknown:
      return "unknown";
  }
  return "?";
}

std::string parse_scenario(const std::string& text, const std::string& base_dir, Scenario& out) {
  TomlFields doc;
  const std::string perr = parse_toml_fields(text, "scenario", doc);
  if (!perr.empty()) return "line " + perr;
  Scenario s = paper_scenario();  // fields a file leaves out keep the paper's values
  s.name.clear();
  s.obstacles.clear();
  Reader r(doc);
  r.text("name", s.name);
  r.number("room.size_x", s.room_x_m, 2.0, 100.0);
  r.number("room.size_y", s.room_y_m, 2.0, 100.0);
  r.number("room.resolution", s.map_resolution_m, 0.01, 0.5);
  r.text("map.yaml", s.map_yaml);
  if (!s.map_yaml.empty() && s.map_yaml.front() != '/') s.map_yaml = base_dir + "/" + s.map_yaml;
  double yaw_deg = s.start_yaw_rad / kDegToRad;
  r.number("start.x", s.start_x_m, -100.0, 100.0);
  r.number("start.y", s.start_y_m, -100.0, 100.0);
  r.number("start.yaw_deg", yaw_deg, -360.0, 360.0);
  s.start_yaw_rad = yaw_deg * kDegToRad;
  r.number("object.x", s.object_x_m, -100.0, 100.0);
  r.number("object.y", s.object_y_m, -100.0, 100.0);
  r.number("object.z", s.object_z_m, 0.0, 1.0);  // the top of its stand: not below the floor
  r.whole("object.marker_id", s.marker_id, 0, 1023);
  // One table per obstacle, [obstacles.NAME], in file order.
  for (const TomlField& table : doc.tables) {
    if (table.key.rfind("obstacles.", 0) != 0) continue;
    const std::string name = table.key.substr(std::strlen("obstacles."));
    // A table inside an obstacle is none: its fields are refused as unknown below.
    if (name.find('.') != std::string::npos) continue;
    const std::string p = table.key + ".";
    Obstacle o;
    o.name = name;
    std::string kind = "known";
    r.text(p + "kind", kind);
    if (kind == "known") {
      o.kind = ObstacleKind::Known;
    } else if (kind == "semi_known") {
      o.kind = ObstacleKind::SemiKnown;
    } else if (kind == "unknown") {
      o.kind = ObstacleKind::Unknown;
    } else {
      r.fail(*r.find(p + "kind"), "must be \"known\", \"semi_known\" or \"unknown\"");
    }
    r.number(p + "x", o.x_m, -100.0, 100.0);
    r.number(p + "y", o.y_m, -100.0, 100.0);
    r.number(p + "size_x", o.size_x_m, 0.01, 20.0);
    r.number(p + "size_y", o.size_y_m, 0.01, 20.0);
    r.number(p + "height", o.height_m, 0.01, 5.0);
    s.obstacles.push_back(o);
  }
  if (const TomlField* f = r.find("obstacles")) {  // [[obstacles]] or obstacles = [...]
    r.fail(*f, "must be one table per obstacle: [obstacles.NAME]");
  }
  std::vector<double> path;
  r.array("operator.path", path, -100.0, 100.0);
  if (!path.empty()) {
    if (path.size() % 2 != 0) r.fail_plain("operator.path must hold x, y pairs");
    s.operator_path.clear();
    for (std::size_t i = 0; i + 1 < path.size(); i += 2)
      s.operator_path.push_back({path[i], path[i + 1]});
  }
  r.number("operator.delay_s", s.operator_delay_s, 0.0, 2.0);
  r.number("operator.noise", s.operator_noise, 0.0, 1.0);
  r.number("time_limit_s", s.time_limit_s, 1.0, 3600.0);
  r.check_unused();
  if (!r.error().empty()) return r.error();
  if (s.name.empty()) return "the scenario has no name (name = \"...\")";
  if (std::string e = check_scenario_layout(s); !e.empty()) return e;
  out = s;
  return {};
}

std::string check_scenario_layout(const Scenario& s) {
  const auto in_room = [&s](double x, double y) {
    return x >= 0.0 && x <= s.room_x_m && y >= 0.0 && y <= s.room_y_m;
  };
  char b[256];
  if (!in_room(s.start_x_m, s.start_y_m)) {
    std::snprintf(b, sizeof b, "start.x, start.y = (%g, %g) is outside the room [0, %g] x [0, %g]",
                  s.start_x_m, s.start_y_m, s.room_x_m, s.room_y_m);
    return b;
  }
  if (!in_room(s.object_x_m, s.object_y_m)) {
    std::snprintf(b, sizeof b,
                  "object.x, object.y = (%g, %g) is outside the room [0, %g] x [0, %g]",
                  s.object_x_m, s.object_y_m, s.room_x_m, s.room_y_m);
    return b;
  }
  for (const Obstacle& o : s.obstacles) {
    if (std::fabs(s.start_x_m - o.x_m) <= o.size_x_m / 2 &&
        std::fabs(s.start_y_m - o.y_m) <= o.size_y_m / 2) {
      std::snprintf(b, sizeof b, "start.x, start.y = (%g, %g) is inside obstacles.%s", s.start_x_m,
                    s.start_y_m, o.name.c_str());
      return b;
    }
  }
  return {};
}

std::string check_scenario_map(const Scenario& s, const nav::OccupancyGrid& map, double goal_x_m,
                               double goal_y_m) {
  const nav::GridGeometry& g = map.geometry;
  char b[320];
  const double x1 = g.origin_x_m + g.width * g.resolution_m;
  const double y1 = g.origin_y_m + g.height * g.resolution_m;
  if (g.origin_x_m > 0.0 || g.origin_y_m > 0.0 || x1 < s.room_x_m || y1 < s.room_y_m) {
    std::snprintf(b, sizeof b,
                  "the map covers [%g, %g] x [%g, %g] m, not the whole room (room.size_x = %g, "
                  "room.size_y = %g)",
                  g.origin_x_m, x1, g.origin_y_m, y1, s.room_x_m, s.room_y_m);
    return b;
  }
  int sx = 0, sy = 0, gx = 0, gy = 0;
  g.world_to_cell(s.start_x_m, s.start_y_m, sx, sy);
  g.world_to_cell(goal_x_m, goal_y_m, gx, gy);
  if (!g.contains(sx, sy)) return "start.x, start.y is off the map";
  if (map.at(sx, sy) == nav::kOccOccupied) {
    std::snprintf(b, sizeof b, "start.x, start.y = (%g, %g) is in an occupied cell of the map",
                  s.start_x_m, s.start_y_m);
    return b;
  }
  std::snprintf(b, sizeof b,
                "the goal (the pre-grasp pose (%g, %g) for object.x, object.y = (%g, %g)) ",
                goal_x_m, goal_y_m, s.object_x_m, s.object_y_m);
  const std::string goal = b;
  if (!g.contains(gx, gy)) return goal + "is off the map";
  if (map.at(gx, gy) == nav::kOccOccupied) return goal + "is in an occupied cell of the map";
  // Flood fill from the start through cells that are not occupied.
  std::vector<bool> seen(static_cast<std::size_t>(g.cells()), false);
  std::vector<int> todo{g.index(sx, sy)};
  seen[static_cast<std::size_t>(todo.back())] = true;
  const int dx[] = {1, -1, 0, 0};
  const int dy[] = {0, 0, 1, -1};
  while (!todo.empty()) {
    const int i = todo.back();
    todo.pop_back();
    if (i == g.index(gx, gy)) return {};
    const int cx = i % g.width;
    const int cy = i / g.width;
    for (int k = 0; k < 4; ++k) {
      const int nx = cx + dx[k];
      const int ny = cy + dy[k];
      if (!g.contains(nx, ny) || map.at(nx, ny) == nav::kOccOccupied) continue;
      const auto n = static_cast<std::size_t>(g.index(nx, ny));
      if (seen[n]) continue;
      seen[n] = true;
      todo.push_back(static_cast<int>(n));
    }
  }
  return goal + "cannot be reached from start.x, start.y on the map: occupied cells close it off";
}

std::string load_scenario(const std::string& path, Scenario& out) {
  std::string text;
  if (std::string e = read_regular_file(path, kMaxTextFileBytes, text, "scenario"); !e.empty()) {
    return e;
  }
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string err = parse_scenario(text, dir, out);
  return err.empty() ? err : path + ": " + err;
}

Scenario paper_scenario() {
  // DESIGN §6: an 8 m x 5 m room, start (1.0, 2.5, 0), the object on a 0.4 m stand at (7.0, 2.5)
  // with marker 7, a known box in the map, a semi-known box the lidar sees, an unknown low box.
  Scenario s;
  s.name = "paper";
  s.obstacles = {
      {"known_box", ObstacleKind::Known, 3.5, 2.3, 1.0, 0.6, 0.8},
      {"semi_known_box", ObstacleKind::SemiKnown, 5.2, 3.9, 0.5, 0.5, 0.6},
      {"unknown_box", ObstacleKind::Unknown, 5.3, 1.6, 0.4, 0.4, 0.10},
      {"object_stand", ObstacleKind::SemiKnown, 7.0, 2.5, 0.12, 0.12, 0.4},
  };
  // The operator's own route: around the known box on its far side, between the semi-known and
  // the unknown box, then straight at the object, stopping short of it.
  s.operator_path = {{1.0, 2.5}, {2.4, 3.2}, {4.2, 3.2}, {5.2, 2.8}, {6.06, 2.75}};
  return s;
}

}  // namespace harmoni::hal
