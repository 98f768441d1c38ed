// Scenario and map files (hal/sim/scenario, hal/sim/map_loader) refuse layouts that cannot be
// run, naming the field: the start off the room or inside an obstacle, a map that does not
// cover the room, a goal that cannot be reached; whole numbers stay whole; PGM pixels above the
// header's maximum; a UTF-8 byte order mark is read.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hal/sim/map_loader.hpp"
#include "hal/sim/runner/sim_runner.hpp"
#include "hal/sim/scenario.hpp"

namespace harmoni::hal {
namespace {

std::string parse_error(const std::string& text) {
  Scenario s;
  return parse_scenario(text, ".", s);
}

// The map and goal the simulator would use for s.
std::string map_error(const Scenario& s) {
  auto grid = std::make_unique<nav::OccupancyGrid>();
  if (std::string e = scenario_map(s, *grid); !e.empty()) return e;
  double gx = 0, gy = 0, gyaw = 0;
  pregrasp_pose(s, gx, gy, gyaw);
  return check_scenario_map(s, *grid, gx, gy);
}

TEST(ScenarioChecks, TheBuiltInAndShippedScenariosPass) {
  EXPECT_EQ(check_scenario_layout(paper_scenario()), "");
  EXPECT_EQ(map_error(paper_scenario()), "");
  Scenario file;
  ASSERT_EQ(load_scenario(std::string(HARMONI_SOURCE_DIR) + "/hal/sim/scenarios/paper.toml", file),
            "");
  EXPECT_EQ(map_error(file), "");
}

TEST(ScenarioChecks, StartOffTheRoomIsRefusedNamingStart) {
  EXPECT_EQ(parse_error("name = \"x\"\n[start]\nx = 9.5\n"),
            "start.x, start.y = (9.5, 2.5) is outside the room [0, 8] x [0, 5]");
  EXPECT_EQ(parse_error("name = \"x\"\n[object]\ny = -1\n"),
            "object.x, object.y = (7, -1) is outside the room [0, 8] x [0, 5]");
}

TEST(ScenarioChecks, StartInsideAnObstacleIsRefusedNamingIt) {
  EXPECT_EQ(parse_error("name = \"x\"\n[obstacles.crate]\nx = 1.1\ny = 2.4\n"),
            "start.x, start.y = (1, 2.5) is inside obstacles.crate");
}

TEST(ScenarioChecks, ObjectBelowTheFloorIsRefused) {
  EXPECT_EQ(parse_error("name = \"x\"\n[object]\nz = -0.1\n"),
            "line 3: object.z = -0.1 is outside [0, 1]");
}

TEST(ScenarioChecks, MarkerIdMustBeAWholeNumberNotCutToOne) {
  EXPECT_EQ(parse_error("name = \"x\"\n[object]\nmarker_id = 7.5\n"),
            "line 3: object.marker_id must be a whole number");
  EXPECT_EQ(parse_error("name = \"x\"\n[object]\nmarker_id = 2000\n"),
            "line 3: object.marker_id = 2000 is outside [0, 1023]");
  EXPECT_EQ(parse_error("name = \"x\"\n[object]\nmarker_id = nan\n"),
            "line 3: object.marker_id must be a whole number");
  Scenario s;
  ASSERT_EQ(parse_scenario("name = \"x\"\n[object]\nmarker_id = 12\n", ".", s), "");
  EXPECT_EQ(s.marker_id, 12u);
}

TEST(ScenarioChecks, OperatorPathRefusesNanAndInfinity) {
  EXPECT_EQ(parse_error("name = \"x\"\n[operator]\npath = [1, 2, nan, 3]\n"),
            "line 3: operator.path item 3 = nan is outside [-100, 100]");
  EXPECT_EQ(parse_error("name = \"x\"\n[operator]\npath = [1, inf]\n"),
            "line 3: operator.path item 2 = inf is outside [-100, 100]");
}

TEST(ScenarioChecks, AGoalWalledOffFromTheStartIsUnreachable) {
  Scenario s = paper_scenario();
  s.obstacles.push_back({"wall", ObstacleKind::Known, 5.8, 2.5, 0.2, 5.2, 1.0});
  const std::string e = map_error(s);
  EXPECT_NE(e.find("the goal (the pre-grasp pose"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot be reached from start.x, start.y"), std::string::npos) << e;
}

TEST(ScenarioChecks, AGoalInsideAKnownObstacleIsRefused) {
  Scenario s = paper_scenario();
  double gx = 0, gy = 0, gyaw = 0;
  pregrasp_pose(s, gx, gy, gyaw);
  s.obstacles.push_back({"block", ObstacleKind::Known, gx, gy, 0.4, 0.4, 1.0});
  EXPECT_NE(map_error(s).find("is in an occupied cell of the map"), std::string::npos)
      << map_error(s);
}

TEST(ScenarioChecks, AMapThatDoesNotCoverTheRoomIsRefused) {
  Scenario s = paper_scenario();
  auto grid = std::make_unique<nav::OccupancyGrid>();
  ASSERT_EQ(scenario_map(s, *grid), "");
  s.room_x_m = 12.0;  // the map was made for 8 m
  const std::string e = check_scenario_map(s, *grid, 5.0, 2.5);
  EXPECT_NE(e.find("not the whole room (room.size_x = 12"), std::string::npos) << e;
}

TEST(ScenarioChecks, StartInAnOccupiedMapCellIsRefused) {
  // A map file's wall where the scenario's start is (the layout alone cannot see it).
  Scenario s = paper_scenario();
  auto grid = std::make_unique<nav::OccupancyGrid>();
  ASSERT_EQ(scenario_map(s, *grid), "");
  int cx = 0, cy = 0;
  grid->geometry.world_to_cell(s.start_x_m, s.start_y_m, cx, cy);
  grid->set(cx, cy, nav::kOccOccupied);
  EXPECT_EQ(check_scenario_map(s, *grid, 5.0, 2.5),
            "start.x, start.y = (1, 2.5) is in an occupied cell of the map");
}

TEST(ScenarioChecks, AUtf8ByteOrderMarkIsRead) {
  Scenario s;
  EXPECT_EQ(parse_scenario("\xEF\xBB\xBFname = \"bom\"\n", ".", s), "");
  EXPECT_EQ(s.name, "bom");
  MapYaml m;
  const MapLoadResult r = parse_map_yaml(
      "\xEF\xBB\xBFimage: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      m);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(m.image, "a.pgm");
}

TEST(ScenarioChecks, NonAsciiOutsideStringsIsRefusedBeforeToml) {
  // toml++ 3.3 reaches TOML_UNREACHABLE on these (found by tests/fuzz/fuzz_scenario).
  EXPECT_EQ(parse_error("\xCB\xB1"), "line 1: a non-ASCII byte outside a string or comment");
  EXPECT_EQ(parse_error("name = \"x\"\n\xC2\xA7 = 1\n"),
            "line 2: a non-ASCII byte outside a string or comment");
  EXPECT_EQ(parse_error("name = \"x\"\nnote = \"\"\"\\\n\xC2\xA7\"\"\"\n")
                .rfind("line 3: a line-ending", 0),
            0u);
  // In strings and comments they are fine.
  Scenario s;
  EXPECT_EQ(parse_scenario("# DESIGN \xC2\xA7"
                           "6\nname = \"caf\xC3\xA9\" # \xC3\x97\n",
                           ".", s),
            "");
  EXPECT_EQ(s.name, "caf\xC3\xA9");
}

TEST(MapLoaderChecks, BinaryPgmPixelAboveMaxvalIsRefused) {
  MapYaml m;
  m.resolution_m = 0.05;
  auto g = std::make_unique<nav::OccupancyGrid>();
  const MapLoadResult r = decode_pgm(std::string("P5\n2 1\n100\n\x05\xC8", 13), m, *g);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "PGM pixel 1 is 200, above the header's maximum value 100");
  EXPECT_TRUE(decode_pgm(std::string("P5\n2 1\n100\n\x05\x64", 13), m, *g).ok);
}

}  // namespace
}  // namespace harmoni::hal
