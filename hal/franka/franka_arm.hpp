#pragma once
// The arms over FCI (DESIGN §4): an adapter on libfranka 0.9.x
// (../shared/reference/libfranka-0.9.md; the last library line for the Panda). Each FrankaArm owns
// one franka::Robot and runs Robot::control with a torque callback on its own SCHED_FIFO thread.
// That loop is not synchronised with the executive or with the other arm: the newest state and the
// newest torque command pass through lock-free mailboxes, and the executive reads the state with
// its age. An exception in the loop (ControlException, NetworkException, anything) ends that arm's
// loop and is kept as text with the arm's last current_errors; the core then sees stale state.
// Nothing non-finite ever reaches libfranka, and no exception ever leaves this adapter.
//
// Compiles unchanged against the real libfranka 0.9.2 headers and against the stand-in under
// tests/franka_standin (which has the same names, signatures and defaults).
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "firmware/app/cycle_io.hpp"

namespace harmoni::hal {

// What one arm's loop needs from the robot file.
struct FrankaArmConfig {
  std::string name;          // "leader" or "follower", in messages
  std::string address;       // the FCI address of the arm's controller
  double cutoff_hz = 100.0;  // libfranka's low-pass filter; 1000 turns it off
  // setCollisionBehavior: joint torques (Nm) and Cartesian forces (x y z R P Y, N / Nm): between
  // lower and upper the contact flag, above upper the collision reflex.
  std::array<double, 7> lower_torque_Nm{}, upper_torque_Nm{};
  std::array<double, 6> lower_force_N{}, upper_force_N{};
  int rt_priority = 80;    // the FCI thread's SCHED_FIFO priority (where permitted)
  bool enforce_rt = true;  // franka::RealtimeConfig::kEnforce; false: kIgnore (bench tests)
  // A torque command older than this is not applied: the callback sends zero torque (the robot
  // still compensates gravity) and, after stop_after_ms, finishes the motion.
  std::uint32_t command_timeout_ms = 5;
  std::uint32_t stop_after_ms = 100;
  // Before the executive's first command the loop sends zero torque this long before it gives up.
  std::uint32_t first_command_timeout_ms = 5000;
};

// The newest state one arm's loop received.
struct ArmSample {
  app::ArmState state;         // q, dq, tau_J (fresh is left false here: the world decides)
  std::uint64_t seq = 0;       // 1, 2, ... per received state; 0: none yet
  std::uint64_t stamp_ns = 0;  // CLOCK_MONOTONIC when the loop received it
  bool finite = true;          // every field finite (a non-finite state is never marked fresh)
};

enum class ArmLoopState : std::uint8_t { kIdle, kConnecting, kRunning, kStopped };
const char* arm_loop_state_name(ArmLoopState s);

struct ArmStatus {
  ArmLoopState state = ArmLoopState::kIdle;
  std::string error;                 // the libfranka exception's text when the loop ended, or ""
  std::string current_errors;        // the arm's last RobotState::current_errors as text, or ""
  std::uint64_t cycles = 0;          // torque callbacks run since start
  std::uint64_t stale_commands = 0;  // cycles that found no recent torque command
  std::uint64_t nonfinite_commands = 0;  // torque commands refused as non-finite
  std::uint64_t restarts = 0;
};

class FrankaArm {
 public:
  explicit FrankaArm(FrankaArmConfig cfg);
  ~FrankaArm();  // stops the loop and joins the thread
  FrankaArm(const FrankaArm&) = delete;
  FrankaArm& operator=(const FrankaArm&) = delete;

  // Connects (franka::Robot), sets the collision behaviour and starts the control thread.
  // Returns "" or what failed (the libfranka text).
  std::string start();
  // Ends the loop (the callback finishes the motion) and joins the thread.
  void stop();

  // --- executive side: wait-free, no allocation, no system call ---
  bool latest(ArmSample& s) const;  // false until the first state arrived
  // The torque for the FCI loop's next cycles (Nm, without gravity). A non-finite entry refuses
  // the whole command (counted; the previous one ages out).
  void command(const app::Joints& tau_Nm, std::uint64_t stamp_ns);

  // --- any thread ---
  ArmStatus status() const;
  // After the loop ended: automaticErrorRecovery(), then a new control loop. "" or why not.
  std::string recover();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace harmoni::hal
