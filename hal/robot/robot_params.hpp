#pragma once
// The firmware's side of the robot description: the geometry parameters it sets (base
// wheelbase, track and steering limits, footprint, lidar pose, camera offset on the flange,
// marker id), applied through the firmware's own commit path like a persisted parameter file.
#include <functional>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/core/params.hpp"
#include "hal/common/init_frames.hpp"
#include "hal/robot/robot_description.hpp"

namespace harmoni::hal {

// Every geometry parameter the description sets, in table order.
std::vector<core::ParamAssignment> robot_param_assignments(const RobotDescription& r);

// The same values as they would sit in the store: defaults with the assignments applied.
// Returns "" or the firmware's reason for refusing one.
std::string robot_param_store(const RobotDescription& r, core::ParamStore& store);

// The firmware's check of every value the description sets; "" or the reason, nothing applied.
std::string check_robot_params(const RobotDescription& r);

// Applies the assignments that differ from the controller's values as commits of init frames
// before the loop (all geometry parameters are non-live). `each` sees every init frame's input
// and output, so a simulator records and logs them and its trace replays them. The built-in
// robot equals the table's defaults, so it needs no frame at all. Returns "" or the reason.
std::string apply_robot_params(const RobotDescription& r, app::Controller& ctl, app::CycleInput& in,
                               app::CycleOutput& out, const InitFrameFn& each);

}  // namespace harmoni::hal
