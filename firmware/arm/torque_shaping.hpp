#pragma once
// The last stage before any torque leaves the firmware: per-joint limits, a rate limit per
// cycle, and a guard that holds the last safe torque when a law produced NaN or inf.
#include <array>

#include "generated/panda_kinematics.hpp"

namespace harmoni::arm {

inline constexpr int kDof = 7;
using JointTorques = std::array<double, kDof>;

static_assert(gen::panda::kDof == kDof, "the generated Panda chain has 7 joints");
// Panda joint torque limits: the URDF's <limit effort> (panda.md §2.1), as generated.
inline constexpr JointTorques kPandaTauMax_Nm = gen::panda::kJointEffort_Nm;

struct ShapingResult {
  bool non_finite = false;  // the request held NaN or inf: last safe torque was held instead
  bool clamped = false;     // a limit was hit
  bool rate_limited = false;
};

class TorqueShaper {
 public:
  explicit TorqueShaper(const JointTorques& tau_max_Nm = kPandaTauMax_Nm) : tau_max_(tau_max_Nm) {}

  // Shapes `request` into `out`; `max_step_Nm` is the largest change per joint this cycle.
  ShapingResult shape(const JointTorques& request, double max_step_Nm, JointTorques& out);
  const JointTorques& last() const { return last_; }
  void reset() { last_ = {}; }

 private:
  JointTorques tau_max_;
  JointTorques last_{};
};

}  // namespace harmoni::arm
