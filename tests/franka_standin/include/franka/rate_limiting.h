#pragma once
// Stand-in for libfranka 0.9.2 include/franka/rate_limiting.h: the torque-rate part. Left out: the
// joint/Cartesian position, velocity, acceleration and jerk limits and their limitRate overloads.
#include <array>

namespace franka {

constexpr double kDeltaT = 1e-3;
constexpr double kLimitEps = 1e-3;
constexpr double kNormEps = 1e-12;
constexpr double kTolNumberPacketsLost = 3.0;
constexpr std::array<double, 7> kMaxTorqueRate{
    {1000 - kLimitEps, 1000 - kLimitEps, 1000 - kLimitEps, 1000 - kLimitEps, 1000 - kLimitEps,
     1000 - kLimitEps, 1000 - kLimitEps}};

// Limits the rate of a torque command: each entry moves at most max_derivatives[i] * kDeltaT away
// from last_commanded_values[i]. Throws std::invalid_argument on a non-finite command.
std::array<double, 7> limitRate(const std::array<double, 7>& max_derivatives,
                                const std::array<double, 7>& commanded_values,
                                const std::array<double, 7>& last_commanded_values);

}  // namespace franka
