// Compile-time proof that the stand-in's franka/*.h match libfranka 0.9.2 (libfranka-0.9.md §8)
// for everything hal/franka uses. Compile this same file against the real 0.9.2 headers on a
// robot PC (it includes nothing of the stand-in's own): both must accept it.
#include <franka/control_types.h>
#include <franka/duration.h>
#include <franka/errors.h>
#include <franka/exception.h>
#include <franka/gripper.h>
#include <franka/gripper_state.h>
#include <franka/lowpass_filter.h>
#include <franka/rate_limiting.h>
#include <franka/robot.h>
#include <franka/robot_state.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using A7 = std::array<double, 7>;
using A6 = std::array<double, 6>;
using A16 = std::array<double, 16>;
using franka::Duration;
using franka::Gripper;
using franka::Robot;
using franka::RobotState;
using franka::Torques;
using TorqueCallback = std::function<Torques(const RobotState&, Duration)>;

// --- Robot ---
using ControlPtr = void (Robot::*)(TorqueCallback, bool, double);
static_assert(std::is_same<decltype(static_cast<ControlPtr>(&Robot::control)), ControlPtr>::value,
              "Robot::control(torque callback, bool, double) differs from 0.9.2");
using ReadOncePtr = RobotState (Robot::*)();
static_assert(std::is_same<decltype(&Robot::readOnce), ReadOncePtr>::value, "Robot::readOnce");
using ReadPtr = void (Robot::*)(std::function<bool(const RobotState&)>);
static_assert(std::is_same<decltype(&Robot::read), ReadPtr>::value, "Robot::read");
using VoidPtr = void (Robot::*)();
static_assert(std::is_same<decltype(&Robot::automaticErrorRecovery), VoidPtr>::value,
              "Robot::automaticErrorRecovery");
static_assert(std::is_same<decltype(&Robot::stop), VoidPtr>::value, "Robot::stop");
using CollisionPtr = void (Robot::*)(const A7&, const A7&, const A6&, const A6&);
static_assert(std::is_same<decltype(static_cast<CollisionPtr>(&Robot::setCollisionBehavior)),
                           CollisionPtr>::value,
              "Robot::setCollisionBehavior (4 arrays)");
using ServerVersionPtr = Robot::ServerVersion (Robot::*)() const noexcept;
static_assert(std::is_same<decltype(&Robot::serverVersion), ServerVersionPtr>::value,
              "Robot::serverVersion is const noexcept");
static_assert(std::is_same<Robot::ServerVersion, uint16_t>::value, "Robot::ServerVersion");
static_assert(std::is_constructible<Robot, const std::string&>::value, "Robot(address)");
static_assert(std::is_constructible<Robot, const std::string&, franka::RealtimeConfig>::value,
              "Robot(address, RealtimeConfig)");
static_assert(
    std::is_constructible<Robot, const std::string&, franka::RealtimeConfig, size_t>::value,
    "Robot(address, RealtimeConfig, log_size)");
static_assert(!std::is_convertible<std::string, Robot>::value, "Robot(address) is explicit");
static_assert(!std::is_copy_constructible<Robot>::value && !std::is_copy_assignable<Robot>::value,
              "Robot is move-only");
static_assert(std::is_nothrow_move_constructible<Robot>::value &&
                  std::is_nothrow_move_assignable<Robot>::value,
              "Robot moves are noexcept");
static_assert(std::is_nothrow_destructible<Robot>::value, "~Robot() noexcept");
static_assert(!std::is_default_constructible<Robot>::value, "Robot has no default constructor");

// Calls that rely on the defaults (limit_rate = true, cutoff = kDefaultCutoffFrequency,
// kEnforce, log_size 50): they must compile; they are never run.
[[maybe_unused]] void calls_with_defaults(Robot& robot, const Gripper& gripper) {
  robot.control([](const RobotState&, Duration) { return franka::MotionFinished(Torques(A7{})); });
  robot.control([](const RobotState&, Duration) -> Torques { return A7{}; }, true);
  [[maybe_unused]] bool ok = gripper.grasp(0.04, 0.1, 40.0);
  Robot other("1.2.3.4");
  robot = std::move(other);
}

// --- Gripper ---
using GraspPtr = bool (Gripper::*)(double, double, double, double, double) const;
static_assert(std::is_same<decltype(&Gripper::grasp), GraspPtr>::value, "Gripper::grasp");
using MovePtr = bool (Gripper::*)(double, double) const;
static_assert(std::is_same<decltype(&Gripper::move), MovePtr>::value, "Gripper::move");
using BoolPtr = bool (Gripper::*)() const;
static_assert(std::is_same<decltype(&Gripper::homing), BoolPtr>::value, "Gripper::homing");
static_assert(std::is_same<decltype(&Gripper::stop), BoolPtr>::value, "Gripper::stop");
using GripperReadPtr = franka::GripperState (Gripper::*)() const;
static_assert(std::is_same<decltype(&Gripper::readOnce), GripperReadPtr>::value,
              "Gripper::readOnce");
using GripperVersionPtr = Gripper::ServerVersion (Gripper::*)() const noexcept;
static_assert(std::is_same<decltype(&Gripper::serverVersion), GripperVersionPtr>::value,
              "Gripper::serverVersion");
static_assert(!std::is_convertible<std::string, Gripper>::value, "Gripper(address) is explicit");
static_assert(std::is_constructible<Gripper, const std::string&>::value, "Gripper(address)");
static_assert(!std::is_copy_constructible<Gripper>::value, "Gripper is move-only");
static_assert(std::is_nothrow_move_constructible<Gripper>::value, "Gripper moves are noexcept");

// --- GripperState ---
static_assert(std::is_same<decltype(franka::GripperState::width), double>::value, "width");
static_assert(std::is_same<decltype(franka::GripperState::max_width), double>::value, "max_width");
static_assert(std::is_same<decltype(franka::GripperState::is_grasped), bool>::value, "is_grasped");
static_assert(std::is_same<decltype(franka::GripperState::temperature), uint16_t>::value,
              "temperature");
static_assert(std::is_same<decltype(franka::GripperState::time), Duration>::value, "time");

// --- RobotState ---
static_assert(std::is_same<decltype(RobotState::q), A7>::value, "q");
static_assert(std::is_same<decltype(RobotState::dq), A7>::value, "dq");
static_assert(std::is_same<decltype(RobotState::tau_J), A7>::value, "tau_J");
static_assert(std::is_same<decltype(RobotState::tau_J_d), A7>::value, "tau_J_d");
static_assert(std::is_same<decltype(RobotState::dtau_J), A7>::value, "dtau_J");
static_assert(std::is_same<decltype(RobotState::tau_ext_hat_filtered), A7>::value,
              "tau_ext_hat_filtered");
static_assert(std::is_same<decltype(RobotState::O_T_EE), A16>::value, "O_T_EE");
static_assert(std::is_same<decltype(RobotState::robot_mode), franka::RobotMode>::value,
              "robot_mode");
static_assert(std::is_same<decltype(RobotState::control_command_success_rate), double>::value,
              "control_command_success_rate");
static_assert(std::is_same<decltype(RobotState::time), Duration>::value, "time");
static_assert(std::is_same<decltype(RobotState::current_errors), franka::Errors>::value,
              "current_errors");
static_assert(std::is_same<decltype(RobotState::last_motion_errors), franka::Errors>::value,
              "last_motion_errors");
static_assert(std::is_default_constructible<RobotState>::value &&
                  std::is_copy_constructible<RobotState>::value,
              "RobotState is a value type");

// --- Errors: the flags the adapter and the benches name, operator bool and std::string ---
static_assert(std::is_same<decltype(franka::Errors::joint_reflex), const bool&>::value,
              "Errors flags are const bool& members");
static_assert(
    std::is_same<decltype(franka::Errors::communication_constraints_violation), const bool&>::value,
    "communication_constraints_violation");
static_assert(
    std::is_same<decltype(franka::Errors::controller_torque_discontinuity), const bool&>::value,
    "controller_torque_discontinuity");
static_assert(std::is_same<decltype(franka::Errors::power_limit_violation), const bool&>::value,
              "power_limit_violation");
static_assert(std::is_same<decltype(franka::Errors::tau_j_range_violation), const bool&>::value,
              "tau_j_range_violation");
static_assert(std::is_constructible<franka::Errors, const std::array<bool, 41>&>::value,
              "Errors(std::array<bool, 41>)");
static_assert(!std::is_convertible<franka::Errors, bool>::value &&
                  std::is_constructible<bool, franka::Errors>::value,
              "explicit operator bool");
static_assert(!std::is_convertible<franka::Errors, std::string>::value &&
                  std::is_constructible<std::string, franka::Errors>::value,
              "explicit operator std::string");

// --- control types ---
static_assert(!std::is_default_constructible<Torques>::value, "Torques has no default ctor");
static_assert(std::is_base_of<franka::Finishable, Torques>::value, "Torques : Finishable");
static_assert(std::is_nothrow_constructible<Torques, const A7&>::value,
              "Torques(const std::array<double, 7>&) noexcept");
static_assert(std::is_convertible<const A7&, Torques>::value, "Torques(array) is implicit");
static_assert(std::is_constructible<Torques, std::initializer_list<double>>::value,
              "Torques(std::initializer_list<double>)");
static_assert(std::is_same<decltype(Torques::tau_J), A7>::value, "Torques::tau_J");
static_assert(std::is_same<decltype(franka::Finishable::motion_finished), bool>::value,
              "Finishable::motion_finished");
using MotionFinishedPtr = Torques (*)(Torques) noexcept;
static_assert(std::is_same<decltype(static_cast<MotionFinishedPtr>(&franka::MotionFinished)),
                           MotionFinishedPtr>::value,
              "MotionFinished(Torques) noexcept");
static_assert(static_cast<int>(franka::RealtimeConfig::kEnforce) !=
                  static_cast<int>(franka::RealtimeConfig::kIgnore),
              "RealtimeConfig::kEnforce, kIgnore");

// --- Duration ---
static_assert(std::is_nothrow_default_constructible<Duration>::value, "Duration() noexcept");
static_assert(std::is_nothrow_constructible<Duration, uint64_t>::value &&
                  !std::is_convertible<uint64_t, Duration>::value,
              "explicit Duration(uint64_t) noexcept");
static_assert(
    std::is_nothrow_constructible<Duration, std::chrono::duration<uint64_t, std::milli>>::value,
    "Duration(std::chrono::duration<uint64_t, std::milli>) noexcept");
using ToSecPtr = double (Duration::*)() const noexcept;
static_assert(std::is_same<decltype(&Duration::toSec), ToSecPtr>::value, "Duration::toSec");
using ToMSecPtr = uint64_t (Duration::*)() const noexcept;
static_assert(std::is_same<decltype(&Duration::toMSec), ToMSecPtr>::value, "Duration::toMSec");
static_assert(std::is_same<decltype(Duration() - Duration()), Duration>::value, "Duration -");
static_assert(std::is_same<decltype(Duration() / Duration()), uint64_t>::value,
              "Duration / Duration");
static_assert(noexcept(Duration() +
                       Duration()) && noexcept(Duration() <
                                               Duration()) && noexcept(uint64_t{2} * Duration()),
              "Duration operators are noexcept");

// --- exceptions ---
static_assert(std::is_base_of<std::runtime_error, franka::Exception>::value, "Exception base");
static_assert(std::is_base_of<franka::Exception, franka::NetworkException>::value, "Network");
static_assert(std::is_base_of<franka::Exception, franka::ControlException>::value, "Control");
static_assert(std::is_base_of<franka::Exception, franka::CommandException>::value, "Command");
static_assert(std::is_base_of<franka::Exception, franka::RealtimeException>::value, "Realtime");
static_assert(std::is_base_of<franka::Exception, franka::InvalidOperationException>::value,
              "InvalidOperation");
static_assert(std::is_base_of<franka::Exception, franka::ProtocolException>::value, "Protocol");
static_assert(std::is_base_of<franka::Exception, franka::ModelException>::value, "Model");
static_assert(std::is_base_of<franka::Exception, franka::IncompatibleVersionException>::value,
              "IncompatibleVersion");
static_assert(!std::is_base_of<franka::Exception, std::invalid_argument>::value,
              "NaN commands throw std::invalid_argument, not a franka::Exception");
static_assert(
    std::is_same<decltype(franka::ControlException::log), const std::vector<franka::Record>>::value,
    "ControlException::log");
static_assert(std::is_nothrow_constructible<franka::ControlException, const std::string&>::value,
              "explicit ControlException(const std::string&, std::vector<Record> = {}) noexcept");
static_assert(!std::is_convertible<std::string, franka::ControlException>::value,
              "ControlException(what) is explicit");
static_assert(std::is_same<decltype(franka::IncompatibleVersionException::server_version),
                           const uint16_t>::value,
              "IncompatibleVersionException::server_version");

// --- constants ---
static_assert(franka::kDefaultCutoffFrequency == 100.0, "kDefaultCutoffFrequency");
static_assert(franka::kMaxCutoffFrequency == 1000.0, "kMaxCutoffFrequency");
static_assert(franka::kDeltaT == 1e-3, "kDeltaT");
static_assert(franka::kLimitEps == 1e-3, "kLimitEps");
static_assert(franka::kTolNumberPacketsLost == 3.0, "kTolNumberPacketsLost");
static_assert(franka::kMaxTorqueRate[0] == 1000 - franka::kLimitEps &&
                  franka::kMaxTorqueRate[6] == 1000 - franka::kLimitEps,
              "kMaxTorqueRate");
using LimitRatePtr = A7 (*)(const A7&, const A7&, const A7&);
static_assert(
    std::is_same<decltype(static_cast<LimitRatePtr>(&franka::limitRate)), LimitRatePtr>::value,
    "limitRate(max_derivatives, commanded, last_commanded) for torques");
using LowpassPtr = double (*)(double, double, double, double);
static_assert(std::is_same<decltype(&franka::lowpassFilter), LowpassPtr>::value,
              "lowpassFilter(sample_time, y, y_last, cutoff)");

}  // namespace
