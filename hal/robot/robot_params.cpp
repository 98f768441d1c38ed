#include "hal/robot/robot_params.hpp"

#include "hal/common/init_frames.hpp"

namespace harmoni::hal {
namespace {

using core::ParamId;
using core::ParamType;

core::ParamAssignment number(ParamId id, double v) {
  return {static_cast<std::uint16_t>(id), {ParamType::Float, v}};
}

// Init-frame commit ids of the robot file, apart from the parameter file's (0xF0000000 up).
constexpr std::uint32_t kRobotCommitBase = 0xE0000000u;

}  // namespace

std::vector<core::ParamAssignment> robot_param_assignments(const RobotDescription& r) {
  return {
      number(ParamId::kBaseWheelbase, r.base.wheelbase_m),
      number(ParamId::kBaseTrack, r.base.track_m),
      number(ParamId::kBaseMaxCentralSteer, r.base.max_central_steer_rad),
      number(ParamId::kBaseMaxInnerSteer, r.base.max_inner_steer_rad),
      number(ParamId::kNavFootprintLength, r.base.footprint_length_m),
      number(ParamId::kNavFootprintWidth, r.base.footprint_width_m),
      number(ParamId::kNavLidarX, r.lidar.x_m),
      number(ParamId::kNavLidarY, r.lidar.y_m),
      number(ParamId::kNavLidarYaw, r.lidar.yaw_rad),
      {static_cast<std::uint16_t>(ParamId::kModesMarkerId),
       {ParamType::Int, static_cast<double>(r.marker.id)}},
      number(ParamId::kArmFraCameraX, r.camera.x_m),
      number(ParamId::kArmFraCameraY, r.camera.y_m),
      number(ParamId::kArmFraCameraZ, r.camera.z_m),
      number(ParamId::kNavFootprintRear, r.base.footprint_rear_m),
  };
}

std::string robot_param_store(const RobotDescription& r, core::ParamStore& store) {
  store.reset_to_defaults();
  const auto a = robot_param_assignments(r);
  const core::ParamResult res = store.apply_batch(a.data(), a.size(), false);
  if (res.ok()) return {};
  char why[256];
  return std::string("the firmware refused the robot description: ") +
         core::format_param_result(res, why, sizeof why);
}

std::string check_robot_params(const RobotDescription& r) {
  const std::string why = check_init_params(robot_param_assignments(r));
  return why.empty() ? why : "the firmware refused the robot description: " + why;
}

std::string apply_robot_params(const RobotDescription& r, app::Controller& ctl, app::CycleInput& in,
                               app::CycleOutput& out, const InitFrameFn& each) {
  const std::string why =
      commit_init_params(ctl, in, out, robot_param_assignments(r), kRobotCommitBase, each);
  return why.empty() ? why : "the firmware refused the robot description: " + why;
}

}  // namespace harmoni::hal
