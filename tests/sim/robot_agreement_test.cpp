// One robot description (DESIGN §4a): the firmware's geometry (its parameters after the robot
// file is applied) and the simulator's world (lidar and camera models, the footprint of the
// collision metrics, the emulated Hunter, the MuJoCo scene) must never disagree. Before this,
// the simulated lidar sat 0.25 m ahead of the rear axle while the firmware projected scans
// from 0.40 m, and the footprints differed by 3.5 cm; TheOldMismatchIsCaught pins that down.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "firmware/base/base_supervisor.hpp"
#include "firmware/modes/poses.hpp"
#include "firmware/nav/nav_config.hpp"
#include "generated/panda_kinematics.hpp"
#include "hal/loop/trace_file.hpp"
#include "hal/replay/replay_runner.hpp"
#include "hal/robot/robot_params.hpp"
#include "hal/robot/robot_world.hpp"
#include "hal/sim/mujoco/arm_plant.hpp"
#include "hal/sim/runner/sim_runner.hpp"
#include "hal/sim/scenario.hpp"

namespace harmoni::hal {
namespace {

using core::ParamId;

// Every geometry fact both sides use, in the base frame (rear-axle midpoint) or on the flange.
struct GeometryView {
  double lidar_x_m, lidar_y_m, lidar_yaw_rad;
  double footprint_rear_x_m, footprint_front_x_m, footprint_half_width_m;
  double wheelbase_m, track_m, max_central_rad, max_inner_rad, min_turn_radius_m;
  double camera_x_m, camera_y_m, camera_z_m;
  int marker_id;
};

// The firmware's view: what its own config functions make of the parameter store.
GeometryView firmware_view(const core::ParamStore& p) {
  const nav::NavConfig n = nav::nav_config_from_params(p);
  const base::AckermannLimits k = base::base_config_from_params(p).kin;
  GeometryView v{};
  v.lidar_x_m = n.lidar_x_m;
  v.lidar_y_m = n.lidar_y_m;
  v.lidar_yaw_rad = n.lidar_yaw_rad;
  v.footprint_rear_x_m = n.footprint_center_offset_m() - n.footprint_length_m / 2;
  v.footprint_front_x_m = n.footprint_center_offset_m() + n.footprint_length_m / 2;
  v.footprint_half_width_m = n.footprint_width_m / 2;
  v.wheelbase_m = k.wheelbase_m;
  v.track_m = k.track_m;
  v.max_central_rad = k.max_central_rad;
  v.max_inner_rad = k.max_inner_rad;
  v.min_turn_radius_m = n.min_turn_radius_m();
  // The DWA and the base supervisor must agree with each other too.
  EXPECT_EQ(n.wheelbase_m, k.wheelbase_m);
  EXPECT_EQ(n.max_steer_rad(), k.max_central_rad);
  v.camera_x_m = p.get(ParamId::kArmFraCameraX);
  v.camera_y_m = p.get(ParamId::kArmFraCameraY);
  v.camera_z_m = p.get(ParamId::kArmFraCameraZ);
  v.marker_id = p.get_int(ParamId::kModesMarkerId);
  return v;
}

GeometryView firmware_view(const RobotDescription& r) {
  core::ParamStore p;
  EXPECT_EQ(robot_param_store(r, p), "");
  return firmware_view(p);
}

// The simulator's view: the models run_sim builds, and the MuJoCo scene itself.
GeometryView sim_view(const RobotDescription& r, const Scenario& sc) {
  const LidarModel lidar = lidar_model(r);
  const BaseFootprint fp = base_footprint(r);
  const base::AckermannLimits g = hunter_geometry(r);
  GeometryView v{};
  v.lidar_x_m = lidar.mount_x_m;
  v.lidar_y_m = lidar.mount_y_m;
  v.lidar_yaw_rad = lidar.mount_yaw_rad;
  v.footprint_rear_x_m = -fp.rear_m;
  v.footprint_front_x_m = fp.length_m - fp.rear_m;
  v.footprint_half_width_m = fp.width_m / 2;
  v.wheelbase_m = g.wheelbase_m;
  v.track_m = g.track_m;
  v.max_central_rad = g.max_central_rad;
  v.max_inner_rad = g.max_inner_rad;
  v.min_turn_radius_m = g.wheelbase_m / std::tan(g.max_central_rad);
  // The camera where MuJoCo puts it: its site in the flange frame.
  auto plant = std::make_unique<sim::ArmPlant>();
  EXPECT_EQ(plant->load("", scene_for(sc, r)), "");
  plant->set_base_pose(1.0, 2.0, 0.3);
  plant->set_arm_configuration(sim::Arm::kFra, modes::kFraCarry_rad);
  const sim::FramePose fl = plant->fra_flange_pose();
  const sim::FramePose cam = plant->fra_camera_pose();
  const Eigen::Vector3d c = fl.R.transpose() * (cam.p - fl.p);
  v.camera_x_m = c.x();
  v.camera_y_m = c.y();
  v.camera_z_m = c.z();
  EXPECT_LT((fl.R.transpose() * cam.R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  // The MuJoCo chassis is the footprint of the collision metrics.
  const sim::SceneConfig s = scene_for(sc, r);
  EXPECT_NEAR(s.base_center_offset_m - s.base_length_m / 2, v.footprint_rear_x_m, 1e-12);
  EXPECT_NEAR(s.base_width_m / 2, v.footprint_half_width_m, 1e-12);
  v.marker_id = static_cast<int>(sc.marker_id);  // the marker the simulated camera reports
  return v;
}

std::vector<std::string> disagreements(const GeometryView& a, const GeometryView& b) {
  std::vector<std::string> out;
  const auto check = [&](const char* name, double x, double y) {
    if (!(std::fabs(x - y) <= 1e-9)) {
      out.push_back(std::string(name) + ": " + std::to_string(x) + " vs " + std::to_string(y));
    }
  };
  check("lidar.x", a.lidar_x_m, b.lidar_x_m);
  check("lidar.y", a.lidar_y_m, b.lidar_y_m);
  check("lidar.yaw", a.lidar_yaw_rad, b.lidar_yaw_rad);
  check("footprint.rear_x", a.footprint_rear_x_m, b.footprint_rear_x_m);
  check("footprint.front_x", a.footprint_front_x_m, b.footprint_front_x_m);
  check("footprint.half_width", a.footprint_half_width_m, b.footprint_half_width_m);
  check("wheelbase", a.wheelbase_m, b.wheelbase_m);
  check("track", a.track_m, b.track_m);
  check("max_central", a.max_central_rad, b.max_central_rad);
  check("max_inner", a.max_inner_rad, b.max_inner_rad);
  check("min_turn_radius", a.min_turn_radius_m, b.min_turn_radius_m);
  check("camera.x", a.camera_x_m, b.camera_x_m);
  check("camera.y", a.camera_y_m, b.camera_y_m);
  check("camera.z", a.camera_z_m, b.camera_z_m);
  check("marker_id", a.marker_id, b.marker_id);
  return out;
}

TEST(RobotAgreement, FirmwareAndSimulatorAgreeOnTheShippedRobot) {
  const RobotLoad r =
      load_robot_file(std::string(HARMONI_SOURCE_DIR) + "/hal/robot/hunter-panda.toml");
  ASSERT_TRUE(r.ok) << r.error;
  for (const std::string& d :
       disagreements(firmware_view(r.robot), sim_view(r.robot, paper_scenario())))
    ADD_FAILURE() << d;
  // The scan plane is the robot's (the firmware's scans are 2D and do not use it).
  EXPECT_EQ(lidar_model(r.robot).height_m, r.robot.lidar.z_m);
  // The firmware as it boots, with no robot file, is the same robot.
  for (const std::string& d :
       disagreements(firmware_view(core::ParamStore{}), firmware_view(r.robot)))
    ADD_FAILURE() << "table default " << d;
}

TEST(RobotAgreement, BothSidesFollowAModifiedRobotFile) {
  RobotDescription r = builtin_robot();
  r.lidar.x_m = 0.40;
  r.lidar.y_m = 0.05;
  r.lidar.yaw_rad = 0.1;
  r.base.footprint_rear_m = 0.30;
  r.base.footprint_length_m = 1.10;
  r.base.wheelbase_m = 0.70;
  r.base.max_central_steer_rad = 0.40;
  r.camera.x_m = 0.07;
  r.camera.z_m = 0.02;
  r.marker.id = 9;
  Scenario sc = paper_scenario();
  sc.marker_id = 9;
  const GeometryView fw = firmware_view(r);
  for (const std::string& d : disagreements(fw, sim_view(r, sc))) ADD_FAILURE() << d;
  // And both really moved: the modified file differs from the shipped one in the firmware too.
  const auto moved = disagreements(fw, firmware_view(builtin_robot()));
  EXPECT_EQ(moved.size(), 11u);  // all but half_width, track, max_inner and camera.y
}

TEST(RobotAgreement, TheOldMismatchIsCaught) {
  // The firmware's old defaults: lidar at 0.40 m, footprint centred at half the wheelbase
  // (rear edge 0.165 m behind the axle); the simulator's world at 0.25 m and 0.20 m.
  core::ParamStore p;
  ASSERT_EQ(robot_param_store(builtin_robot(), p), "");
  const core::ParamAssignment old[] = {
      {static_cast<std::uint16_t>(ParamId::kNavLidarX), {core::ParamType::Float, 0.40}},
      {static_cast<std::uint16_t>(ParamId::kNavFootprintRear), {core::ParamType::Float, 0.165}},
  };
  ASSERT_TRUE(p.apply_batch(old, 2, false).ok());
  RobotDescription sim_old = builtin_robot();
  sim_old.base.footprint_rear_m = 0.20;
  const auto d = disagreements(firmware_view(p), sim_view(sim_old, paper_scenario()));
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].rfind("lidar.x:", 0), 0u) << d[0];
  EXPECT_EQ(d[1].rfind("footprint.rear_x:", 0), 0u) << d[1];
  EXPECT_EQ(d[2].rfind("footprint.front_x:", 0), 0u) << d[2];
}

// The bin is a fact of its own, but the drop pose (kFraBin_rad) must put the TCP over it.
TEST(RobotAgreement, TheDropPosePutsTheTcpOverTheBin) {
  const RobotDescription& r = builtin_robot();
  gen::panda::Pose tcp;
  gen::panda::Jacobian J;
  gen::panda::pose_jacobian_tcp(arm::to_vec7(modes::kFraBin_rad), tcp, J);
  const double bx = r.fra.x_m + tcp.p.x(), by = r.fra.y_m + tcp.p.y();
  EXPECT_NEAR(bx, r.bin.x_m, 0.01);
  EXPECT_NEAR(by, r.bin.y_m, 0.01);
}

// A run with another robot file: its geometry reaches the core as init frames through the normal
// parameter path (acknowledged, recorded in the trace), and the trace replays to the same log.
TEST(RobotAgreement, ASimRunAppliesTheRobotFileThroughTheParameterPath) {
  const std::string dir = ::testing::TempDir();
  SimOptions o;
  o.scenario = paper_scenario();
  o.scenario.time_limit_s = 2.0;
  o.robot.lidar.x_m = 0.30;
  o.robot.camera.x_m = 0.06;
  o.log_path = dir + "harmoni_robot.hlog";
  o.trace_path = dir + "harmoni_robot.trace";
  const SimSummary s = run_sim(o);
  ASSERT_EQ(s.error, "");
  Trace trace;
  ASSERT_EQ(load_trace(o.trace_path, trace), "");
  ASSERT_FALSE(trace.frames.empty());
  const app::CycleInput& first = trace.frames.front();
  EXPECT_EQ(first.params.commit_id, 0xE0000001u);
  ASSERT_EQ(first.params.items.size(), 2u);  // only what differs from the defaults
  EXPECT_EQ(first.params.items[0].id, static_cast<std::uint16_t>(ParamId::kNavLidarX));
  EXPECT_EQ(first.params.items[0].value.value, 0.30);
  EXPECT_EQ(first.params.items[1].id, static_cast<std::uint16_t>(ParamId::kArmFraCameraX));
  EXPECT_EQ(first.params.items[1].value.value, 0.06);
  const ReplayResult r = replay_trace(trace, dir + "harmoni_robot_replay.hlog");
  ASSERT_EQ(r.error, "");
  std::ifstream a(o.log_path, std::ios::binary),
      b(dir + "harmoni_robot_replay.hlog", std::ios::binary);
  EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(a), std::istreambuf_iterator<char>(),
                         std::istreambuf_iterator<char>(b), std::istreambuf_iterator<char>()));
  std::remove(o.trace_path.c_str());
  std::remove(o.log_path.c_str());
  // The built-in robot is the table's defaults: no init frame at all.
  SimOptions d;
  d.scenario = paper_scenario();
  d.scenario.time_limit_s = 0.01;
  d.trace_path = dir + "harmoni_robot_default.trace";
  ASSERT_EQ(run_sim(d).error, "");
  Trace dt;
  ASSERT_EQ(load_trace(d.trace_path, dt), "");
  ASSERT_FALSE(dt.frames.empty());
  EXPECT_EQ(dt.frames.front().params.commit_id, 0u);
  std::remove(d.trace_path.c_str());
}

}  // namespace
}  // namespace harmoni::hal
