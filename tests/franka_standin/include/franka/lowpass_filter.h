#pragma once
// Stand-in for libfranka 0.9.2 include/franka/lowpass_filter.h. Left out: cartesianLowpassFilter.

namespace franka {

constexpr double kMaxCutoffFrequency = 1000.0;
constexpr double kDefaultCutoffFrequency = 100.0;

// First-order low-pass: y_last + g (y - y_last), g = Ts / (Ts + 1 / (2 pi f_c)).
// Throws std::invalid_argument on a non-finite input or a non-positive sample time or cutoff.
double lowpassFilter(double sample_time, double y, double y_last, double cutoff_frequency);

}  // namespace franka
