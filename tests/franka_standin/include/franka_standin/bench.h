#pragma once
// What the libfranka stand-in's implementation drives (not part of libfranka's API; the adapter in
// hal/franka never includes this). A franka::Robot or franka::Gripper built with an address looks
// the address up in the installed Bench: unknown addresses throw franka::NetworkException as the
// real library does when nothing answers. The stand-in's Robot::control runs the callback at 1 kHz
// on wall-clock deadlines and applies libfranka 0.9.2's low-pass filter, rate limiter and finite
// check (libfranka-0.9.md §7) before handing the torque to the bench.
//
// Benches: tests/franka_standin's simple one for unit tests, hal/sim/bench's MuJoCo one for the
// hardware-in-the-loop run (both arms in one MuJoCo model, the simulated operator's hand on the
// leader).
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "franka/gripper_state.h"
#include "franka/robot_state.h"

namespace franka_standin {

// One arm behind one FCI address. Called from the thread that uses that arm's franka::Robot
// (its control loop; readOnce, setCollisionBehavior, automaticErrorRecovery from their callers);
// a bench serialises access to its model itself.
class ArmPhysics {
 public:
  virtual ~ArmPhysics() = default;
  // The state the robot sends this cycle (q, dq, tau_J, tau_J_d, time, robot_mode, errors).
  // The stand-in owns time (the 1 ms tick), tau_J_d (its last command), robot_mode and
  // control_command_success_rate and overwrites what the bench put there. current_errors flags
  // the bench sets are merged into the robot's (sticky until automaticErrorRecovery, which calls
  // recover()); any flag set while a loop runs aborts it with ControlException, as a reflex.
  virtual void read(franka::RobotState& s) = 0;
  // The filtered, rate-limited torque the robot applies from now on (Nm, without gravity).
  virtual void command(const std::array<double, 7>& tau_J_d) = 0;
  // The loop started or ended (robot_mode kMove / kIdle).
  virtual void set_moving(bool moving) = 0;
  // Robot::setCollisionBehavior's thresholds (joint torques in Nm; forces x y z R P Y in N / Nm):
  // a bench that models contact may raise its reflex flags from them. The default ignores them.
  virtual void set_collision_behavior(const std::array<double, 7>& /*lower_torque_Nm*/,
                                      const std::array<double, 7>& /*upper_torque_Nm*/,
                                      const std::array<double, 6>& /*lower_force_N*/,
                                      const std::array<double, 6>& /*upper_force_N*/) {}
  // Robot::automaticErrorRecovery(): a bench that raised reflex flags in read() clears them.
  virtual void recover() {}
};

// The Franka Hand behind an address. Calls block as the real ones do.
class HandPhysics {
 public:
  virtual ~HandPhysics() = default;
  virtual bool move(double width_m, double speed_mps) = 0;
  virtual bool grasp(double width_m, double speed_mps, double force_N, double eps_inner_m,
                     double eps_outer_m) = 0;
  virtual franka::GripperState state() = 0;
  // Gripper::homing(): by default a move to max_width. Gripper::stop(): by default nothing to
  // stop (a bench whose calls block may end a running one early).
  virtual bool homing() { return move(state().max_width, 0.1); }
  virtual bool stop() { return true; }
};

class Bench {
 public:
  virtual ~Bench() = default;
  virtual ArmPhysics* arm(const std::string& address) = 0;    // nullptr: nothing answers
  virtual HandPhysics* hand(const std::string& address) = 0;  // nullptr: no Hand there
};

// The bench every later franka::Robot and franka::Gripper connect to (nullptr: none; every
// address then fails to connect).
void install_bench(std::shared_ptr<Bench> bench);
std::shared_ptr<Bench> installed_bench();

// Fault injection, for tests and the fault runs: the next control cycle of the loop on `address`
// throws ControlException(text) (a reflex) or NetworkException(text) (the link lost), after
// setting current_errors' flag `error_flag` (a name from franka::Errors, e.g. "joint_reflex"; ""
// for none). automaticErrorRecovery() clears it.
void inject_control_exception(const std::string& address, const std::string& text,
                              const std::string& error_flag);
void inject_network_exception(const std::string& address, const std::string& text);

}  // namespace franka_standin
