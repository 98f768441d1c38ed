#pragma once
// Stand-in for libfranka 0.9.2 include/franka/robot_state.h: the subset of RobotState the adapter
// and the benches use (same names, types, defaults). Left out: the other poses, Jacobian-related
// and desired-value fields (q_d, dq_d, O_T_EE_d, F_T_EE, EE_T_K, m_ee, ..., O_ddP_O), and
// operator<<.
#include <array>

#include "franka/duration.h"
#include "franka/errors.h"

namespace franka {

enum class RobotMode {
  kOther,
  kIdle,
  kMove,
  kGuiding,
  kReflex,
  kUserStopped,
  kAutomaticErrorRecovery
};

struct RobotState {
  std::array<double, 16> O_T_EE{};  // NOLINT(readability-identifier-naming)
  std::array<double, 7> tau_J{};    // NOLINT(readability-identifier-naming)
  std::array<double, 7> tau_J_d{};  // NOLINT(readability-identifier-naming)
  std::array<double, 7> dtau_J{};   // NOLINT(readability-identifier-naming)
  std::array<double, 7> q{};
  std::array<double, 7> dq{};
  std::array<double, 7> tau_ext_hat_filtered{};
  Errors current_errors{};
  Errors last_motion_errors{};
  double control_command_success_rate{};
  RobotMode robot_mode = RobotMode::kUserStopped;
  Duration time{};
};

}  // namespace franka
