#pragma once
// The autonomous drop (DESIGN §1): after the operator's `o` the follower carries the object to
// the bin along a min-jerk joint trajectory, opens the gripper there and waits, then goes to
// its carry pose. Time is counted in frames, so the sequence is the same on every machine.
#include <cstdint>

#include "firmware/arm/joint_trajectory.hpp"

namespace harmoni::arm {

struct DropConfig {
  JointVector q_bin_rad{};          // the follower over the bin
  JointVector q_carry_rad{};        // where it waits afterwards
  JointLimits limits{};             // both trajectories stay inside these
  std::uint32_t open_frames = 500;  // how long the gripper stays open over the bin
};

class DropSequence {
 public:
  enum class Phase : std::uint8_t { kToBin, kOpen, kToCarry, kDone };

  // Starts towards the bin from the follower's joints now.
  void start(const JointVector& q_fra_rad, const DropConfig& cfg);
  // One frame: the follower's desired joints and velocities for this frame, then the sequence
  // moves on. Returns true on the one frame the gripper must open (arrived over the bin).
  bool step(const DropConfig& cfg, JointVector& q_d_rad, JointVector& dq_d_radps);
  // Abandons the sequence (a forced mode switch); done() is then true.
  void cancel() { phase_ = Phase::kDone; }
  Phase phase() const { return phase_; }
  bool done() const { return phase_ == Phase::kDone; }

 private:
  JointTrajectory traj_;
  std::uint32_t frame_ = 0;
  std::uint32_t open_frames_ = 0;
  Phase phase_ = Phase::kDone;
};

}  // namespace harmoni::arm
