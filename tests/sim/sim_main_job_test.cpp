// The main job: `harmoni sim` runs the paper's task end to end, deterministically, and scenario
// files are checked field by field.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "hal/loop/trace_file.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/sim/map_loader.hpp"
#include "hal/sim/runner/sim_runner.hpp"
#include "hal/sim/scenario.hpp"

namespace harmoni::hal {
namespace {

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

SimSummary run(SimCondition c, std::uint64_t seed) {
  SimOptions o;
  o.scenario = paper_scenario();
  o.condition = c;
  o.seed = seed;
  return run_sim(o);
}

TEST(SimMainJob, PaperScenarioCompletesTheWholeTask) {
  const SimSummary s = run(SimCondition::kHaptic, 1);
  ASSERT_EQ(s.error, "");
  EXPECT_TRUE(s.completed) << s.outcome;
  EXPECT_GT(s.nav_time_s, 10.0);   // the base drove across the room
  EXPECT_GT(s.manip_time_s, 5.0);  // align, grasp, drop, return
  EXPECT_GT(s.min_obstacle_dist_m, 0.0) << "the base touched an obstacle";
  EXPECT_EQ(s.collisions, 0u) << "an arm touched the base, the stand or the other arm";
  EXPECT_LT(s.frames, 240000u);
  EXPECT_GE(s.mode_changes, 5u);  // NAV, ALIGN, MANIP, DROP, RETURN, NAV
  // The deviations are measured and plausible: the base stays near the reference line it is
  // pulled along (centimetres) and within a metre of the first global plan.
  EXPECT_GT(s.path_dev_mae_m, 0.0);
  EXPECT_LT(s.path_dev_mae_m, 0.05);
  EXPECT_GE(s.path_dev_max_m, s.path_dev_mae_m);
  EXPECT_GT(s.plan_dev_mae_m, 0.0);
  EXPECT_LT(s.plan_dev_max_m, 1.0);
  EXPECT_GE(s.plan_dev_max_m, s.plan_dev_mae_m);
  // No ground truth reaches the core after the initial pose: its particle filter keeps the
  // estimate within the goal (issue 14) against odometry that drifts.
  EXPECT_GT(s.loc_err_mean_m, 0.0);
  EXPECT_LE(s.loc_err_mean_m, 0.05);
  EXPECT_LE(s.loc_heading_err_mean_deg, 2.0);
  EXPECT_GE(s.loc_err_p95_m, s.loc_err_mean_m);
  EXPECT_GE(s.loc_err_max_m, s.loc_err_p95_m);
  EXPECT_EQ(s.loc_lost, 0u);
}

// --ground-truth-pose: the old fix every 100 ms, the filter off, to compare against.
TEST(SimMainJob, GroundTruthPoseRunFollowsTheFixes) {
  SimOptions o;
  o.scenario = paper_scenario();
  o.ground_truth_pose = true;
  const SimSummary s = run_sim(o);
  EXPECT_TRUE(s.completed) << s.outcome;
  EXPECT_EQ(s.collisions, 0u);
  EXPECT_LT(s.loc_err_max_m, 0.01);  // dead reckoning over 100 ms between fixes
  EXPECT_EQ(s.loc_lost, 0u);
}

// A kidnapped start: the initial pose 1 m off. The core says it is lost (and stops the base)
// rather than drive on a wrong pose.
TEST(SimMainJob, KidnappedStartIsReportedLost) {
  SimOptions o;
  o.scenario = paper_scenario();
  o.scenario.time_limit_s = 20.0;
  o.initial_pose_error_m = 1.0;
  const SimSummary s = run_sim(o);
  EXPECT_GE(s.loc_lost, 1u);
  EXPECT_EQ(s.collisions, 0u);
  EXPECT_GT(s.min_obstacle_dist_m, 0.0);
}

// Every condition, several seeds: the task completes without a single collision.
TEST(SimMainJob, EveryConditionCompletesForSeveralSeedsWithoutCollisions) {
  for (SimCondition c :
       {SimCondition::kHaptic, SimCondition::kNoHaptic, SimCondition::kDistraction}) {
    for (std::uint64_t seed : {11u, 12u}) {
      const SimSummary s = run(c, seed);
      EXPECT_TRUE(s.completed) << condition_name(c) << " seed " << seed << ": " << s.outcome;
      EXPECT_EQ(s.collisions, 0u) << condition_name(c) << " seed " << seed;
      EXPECT_GT(s.min_obstacle_dist_m, 0.0) << condition_name(c) << " seed " << seed;
      EXPECT_LE(s.loc_err_mean_m, 0.05) << condition_name(c) << " seed " << seed;
      EXPECT_EQ(s.loc_lost, 0u) << condition_name(c) << " seed " << seed;
    }
  }
}

// The input trace a run records, replayed through a fresh core, writes the same log byte for
// byte (DESIGN §3; the aarch64 half of this check runs in toolchain/dev.sh test).
TEST(SimMainJob, RecordedTraceReplaysToTheSameLog) {
  const std::string dir = ::testing::TempDir();
  SimOptions o;
  o.scenario = paper_scenario();
  o.seed = 4;
  o.log_path = dir + "harmoni_sim.hlog";
  o.trace_path = dir + "harmoni_sim.trace";
  ASSERT_TRUE(run_sim(o).completed);
  Trace trace;
  ASSERT_EQ(load_trace(o.trace_path, trace), "");
  ASSERT_NE(trace.init.map, nullptr);
  const ReplayResult r = replay_trace(trace, dir + "harmoni_replay.hlog");
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(read_bytes(o.log_path), read_bytes(dir + "harmoni_replay.hlog"));
  std::remove(o.trace_path.c_str());
}

TEST(SimMainJob, SameSeedGivesTheSameRun) {
  const SimSummary a = run(SimCondition::kNoHaptic, 3);
  const SimSummary b = run(SimCondition::kNoHaptic, 3);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.nav_time_s, b.nav_time_s);
  EXPECT_EQ(a.dev_mae_x_m, b.dev_mae_x_m);
  EXPECT_EQ(a.dev_mae_y_m, b.dev_mae_y_m);
  EXPECT_EQ(a.path_dev_mae_m, b.path_dev_mae_m);
  EXPECT_EQ(a.plan_dev_mae_m, b.plan_dev_mae_m);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.min_obstacle_dist_m, b.min_obstacle_dist_m);
}

// The deviation metric compares the base with the reference the cue pulled it to, as long ago
// as that pose lies ahead: lookahead_steps poses at the trajectory's spacing, in 10 ms samples
// (it used to assume 10 ms poses and take the step count as the lag).
TEST(SimDeviation, LagIsTheLookaheadTimesTheTrajectorySpacing) {
  EXPECT_EQ(deviation_lag_samples(40, 0.01), 40u);  // the defaults: 0.4 s
  EXPECT_EQ(deviation_lag_samples(40, 0.02), 80u);
  EXPECT_EQ(deviation_lag_samples(40, 0.005), 20u);
  EXPECT_EQ(deviation_lag_samples(30, 0.025), 75u);
  EXPECT_EQ(deviation_lag_samples(1, 0.005), 1u);  // half a sample rounds up
}

TEST(Scenario, ExampleFileEqualsTheBuiltInPaperScenario) {
  Scenario file;
  ASSERT_EQ(load_scenario(std::string(HARMONI_SOURCE_DIR) + "/hal/sim/scenarios/paper.toml", file),
            "");
  const Scenario built = paper_scenario();
  EXPECT_EQ(file.name, built.name);
  EXPECT_EQ(file.start_x_m, built.start_x_m);
  EXPECT_EQ(file.object_x_m, built.object_x_m);
  EXPECT_EQ(file.marker_id, built.marker_id);
  ASSERT_EQ(file.obstacles.size(), built.obstacles.size());
  for (std::size_t i = 0; i < file.obstacles.size(); ++i) {
    EXPECT_EQ(file.obstacles[i].name, built.obstacles[i].name);
    EXPECT_EQ(file.obstacles[i].kind, built.obstacles[i].kind);
    EXPECT_EQ(file.obstacles[i].x_m, built.obstacles[i].x_m);
    EXPECT_EQ(file.obstacles[i].height_m, built.obstacles[i].height_m);
  }
  ASSERT_EQ(file.operator_path.size(), built.operator_path.size());
  EXPECT_EQ(file.operator_path.back().x_m, built.operator_path.back().x_m);
  // Its map_server map is the built-in rasterised map, cell for cell.
  ASSERT_NE(file.map_yaml, "");
  auto from_file = std::make_unique<nav::OccupancyGrid>();
  auto rasterised = std::make_unique<nav::OccupancyGrid>();
  ASSERT_EQ(scenario_map(file, *from_file), "");
  ASSERT_EQ(scenario_map(built, *rasterised), "");
  ASSERT_EQ(from_file->geometry.width, rasterised->geometry.width);
  ASSERT_EQ(from_file->geometry.height, rasterised->geometry.height);
  EXPECT_NEAR(from_file->geometry.origin_x_m, rasterised->geometry.origin_x_m, 1e-9);
  EXPECT_TRUE(from_file->cells == rasterised->cells);
}

std::string parse_error(const std::string& text) {
  Scenario s;
  return parse_scenario(text, ".", s);
}

TEST(Scenario, BadFilesGetAnErrorNamingLineAndField) {
  EXPECT_EQ(parse_error("name = \"x\"\n[start]\nx = 1\nyaw = 3\n"),
            "line 4: start.yaw is not a scenario field");
  EXPECT_EQ(parse_error("name = \"x\"\n[start]\nx = \"far\"\n"),
            "line 3: start.x must be a number");
  EXPECT_EQ(parse_error("name = \"x\"\n[object]\nz = 7\n"),
            "line 3: object.z = 7 is outside [0, 1]");
  EXPECT_EQ(parse_error("name = \"x\"\n[obstacles.b]\nkind = \"wall\"\n"),
            "line 3: obstacles.b.kind must be \"known\", \"semi_known\" or \"unknown\"");
  EXPECT_EQ(parse_error("name = \"x\"\n[operator]\npath = [1, 2, 3]\n"),
            "operator.path must hold x, y pairs");
  // A TOML syntax error: the line and toml++'s description.
  EXPECT_EQ(parse_error("name = \"x\"\n[start\n"),
            "line 2: Error while parsing table header: expected ']', saw '\\n'");
  EXPECT_EQ(parse_error("name = \"x\"\n[start]\nx = 1\nx = 2\n").rfind("line 4: ", 0), 0u);
  // Obstacles are tables, [obstacles.NAME]; an array of tables is refused where it starts.
  EXPECT_EQ(parse_error("name = \"x\"\n[[obstacles]]\nx = 1\n"),
            "line 2: obstacles must be one table per obstacle: [obstacles.NAME]");
  EXPECT_EQ(parse_error("[start]\nx = 1\n"), "the scenario has no name (name = \"...\")");
  Scenario s;
  EXPECT_NE(load_scenario("/no/such/file.toml", s).find("cannot open scenario"), std::string::npos);
}

TEST(Scenario, ObstaclesKeepTheFilesOrderAndIntegersAreNumbers) {
  Scenario s;
  ASSERT_EQ(parse_scenario("name = \"x\"\n[obstacles.zz]\nx = 1\nsize_x = 2\n"
                           "[obstacles.aa]\nkind = \"unknown\"\n",
                           ".", s),
            "");
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].name, "zz");
  EXPECT_EQ(s.obstacles[0].x_m, 1.0);
  EXPECT_EQ(s.obstacles[0].size_x_m, 2.0);
  EXPECT_EQ(s.obstacles[1].name, "aa");
  EXPECT_EQ(s.obstacles[1].kind, ObstacleKind::Unknown);
}

TEST(Scenario, AFilesErrorNamesTheFileTheLineAndTheField) {
  const std::string path = ::testing::TempDir() + "harmoni_bad_scenario.toml";
  {
    std::ofstream f(path);
    f << "name = \"bad\"\n\n[obstacles.box]\nx = 1.0\nsize_x = \"wide\"\n";
  }
  Scenario s;
  EXPECT_EQ(load_scenario(path, s), path + ": line 5: obstacles.box.size_x must be a number");
  std::remove(path.c_str());
}

TEST(Scenario, WrittenMapReadsBackCellForCellAndBadPathsSayWhy) {
  auto built = std::make_unique<nav::OccupancyGrid>();
  ASSERT_EQ(scenario_map(paper_scenario(), *built), "");
  const std::string yaml = ::testing::TempDir() + "harmoni_written_map.yaml";
  ASSERT_EQ(write_ros_map(*built, yaml), "");
  auto back = std::make_unique<nav::OccupancyGrid>();
  const MapLoadResult r = load_ros_map(yaml, *back);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(back->geometry.width, built->geometry.width);
  ASSERT_EQ(back->geometry.height, built->geometry.height);
  EXPECT_EQ(back->cells, built->cells);
  EXPECT_DOUBLE_EQ(back->geometry.resolution_m, built->geometry.resolution_m);
  const std::string e = write_ros_map(*built, "/no/such/dir/map.yaml");
  EXPECT_NE(e.find("cannot write '/no/such/dir/map.pgm': No such file or directory"),
            std::string::npos)
      << e;
  std::remove(yaml.c_str());
  std::remove((::testing::TempDir() + "harmoni_written_map.pgm").c_str());
}

}  // namespace
}  // namespace harmoni::hal
