#pragma once
// The Franka Hand on the follower (DESIGN §4): franka::Gripper on a worker thread of its own,
// because its calls block for seconds. The executive posts the core's gripper command (close:
// grasp(width, speed, force); open: move(width, speed)) and reads the newest width and grasp
// state with their age; a failed or refused grasp is a notification text, never a hang.
#include <cstdint>
#include <memory>
#include <string>

#include "firmware/app/cycle_io.hpp"

namespace harmoni::hal {

struct FrankaHandConfig {
  std::string address;            // the follower's FCI address (the Hand is behind the same one)
  double speed_mps = 0.1;         // finger speed for grasp and move
  double force_N = 40.0;          // grasp force
  double epsilon_inner_m = 0.01;  // grasp tolerance (libfranka's epsilons)
  double epsilon_outer_m = 0.04;
  std::uint32_t state_period_ms = 20;  // how often the worker reads the Hand's state when idle
};

struct HandSample {
  app::GripperState state;     // width, grasped (fresh left false: the world decides)
  std::uint64_t seq = 0;       // 0: none yet
  std::uint64_t stamp_ns = 0;  // CLOCK_MONOTONIC when read
};

struct HandStatus {
  bool connected = false;
  bool busy = false;        // a grasp or move call is running
  std::string last_result;  // "grasp held at 0.041 m", "grasp failed: ...", ...
  std::uint64_t grasps = 0, moves = 0, failures = 0;
};

class FrankaHand {
 public:
  explicit FrankaHand(FrankaHandConfig cfg);
  ~FrankaHand();
  FrankaHand(const FrankaHand&) = delete;
  FrankaHand& operator=(const FrankaHand&) = delete;

  std::string start();  // connects and starts the worker; "" or what failed
  void stop();

  // --- executive side: wait-free ---
  // The core's command this frame; the worker acts on a change of `close` (a new grasp or move),
  // not on every frame.
  void command(const app::GripperCommand& cmd);
  bool latest(HandSample& s) const;
  // A result the worker finished since the last call ("grasp failed: ..."), or nullptr. The
  // text stays valid until the next call.
  const char* take_result();

  HandStatus status() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace harmoni::hal
