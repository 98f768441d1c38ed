// franka::Errors and the other small value types of the stand-in (libfranka 0.9.2 semantics).
#include "franka/errors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "franka/control_types.h"
#include "franka/exception.h"
#include "franka/lowpass_filter.h"
#include "franka/rate_limiting.h"
#include "standin_internal.h"

namespace franka {

namespace {
constexpr const char* kFlagNames[] = {
#define FRANKA_STANDIN_FLAG_NAME(name) #name,
    FRANKA_STANDIN_ERROR_FLAGS(FRANKA_STANDIN_FLAG_NAME)
#undef FRANKA_STANDIN_FLAG_NAME
};
static_assert(sizeof(kFlagNames) / sizeof(kFlagNames[0]) == 41, "libfranka 0.9.2 has 41 flags");
enum FlagIndex : std::size_t {
#define FRANKA_STANDIN_FLAG_INDEX(name) kFlag_##name,
  FRANKA_STANDIN_ERROR_FLAGS(FRANKA_STANDIN_FLAG_INDEX)
#undef FRANKA_STANDIN_FLAG_INDEX
};
constexpr double kPi = 3.14159265358979323846;
}  // namespace

// Each reference member binds to its slot of this object's own array.
#define FRANKA_STANDIN_BIND_FLAG(name) , name(errors_[kFlag_##name])
Errors::Errors(const std::array<bool, 41>& errors)
    : errors_(errors) FRANKA_STANDIN_ERROR_FLAGS(FRANKA_STANDIN_BIND_FLAG) {}
#undef FRANKA_STANDIN_BIND_FLAG

Errors::Errors() : Errors(std::array<bool, 41>{}) {}
Errors::Errors(const Errors& other) : Errors(other.errors_) {}
// libfranka 0.9.2 takes `other` by value.
Errors& Errors::operator=(Errors other) {  // NOLINT(performance-unnecessary-value-param)
  errors_ = other.errors_;
  return *this;
}

Errors::operator bool() const noexcept {
  for (bool e : errors_) {
    if (e) return true;
  }
  return false;
}

Errors::operator std::string() const {
  std::string out = "[";
  bool first = true;
  for (std::size_t i = 0; i < errors_.size(); ++i) {
    if (!errors_[i]) continue;
    if (!first) out += ", ";
    out += '"';
    out += kFlagNames[i];
    out += '"';
    first = false;
  }
  out += "]";
  return out;
}

Torques::Torques(const std::array<double, 7>& torques) noexcept : tau_J(torques) {}

Torques::Torques(std::initializer_list<double> torques) {
  if (torques.size() != tau_J.size()) {
    throw std::invalid_argument("libfranka: Invalid number of elements in tau_J.");
  }
  std::size_t i = 0;
  for (double t : torques) tau_J[i++] = t;
}

IncompatibleVersionException::IncompatibleVersionException(uint16_t server,
                                                           uint16_t library) noexcept
    : Exception("libfranka: Incompatible library version (server version: " +
                std::to_string(server) + ", library version: " + std::to_string(library) + ")."),
      server_version(server),
      library_version(library) {}

ControlException::ControlException(const std::string& what,
                                   std::vector<franka::Record> records) noexcept
    : Exception(what), log(std::move(records)) {}

double lowpassFilter(double sample_time, double y, double y_last, double cutoff_frequency) {
  if (sample_time < 0 || !std::isfinite(sample_time)) {
    throw std::invalid_argument("lowpass-filter: sample_time is negative, infinite or NaN.");
  }
  if (cutoff_frequency <= 0 || !std::isfinite(cutoff_frequency)) {
    throw std::invalid_argument(
        "lowpass-filter: cutoff_frequency is zero, negative, infinite or NaN.");
  }
  if (!std::isfinite(y) || !std::isfinite(y_last)) {
    throw std::invalid_argument(
        "lowpass-filter: current or past input value of the signal to be filtered is infinite or "
        "NaN.");
  }
  const double gain = sample_time / (sample_time + (1.0 / (2.0 * kPi * cutoff_frequency)));
  return gain * y + (1.0 - gain) * y_last;
}

std::array<double, 7> limitRate(const std::array<double, 7>& max_derivatives,
                                const std::array<double, 7>& commanded_values,
                                const std::array<double, 7>& last_commanded_values) {
  std::array<double, 7> limited{};
  for (std::size_t i = 0; i < limited.size(); ++i) {
    if (!std::isfinite(commanded_values[i])) {
      throw std::invalid_argument("libfranka: rate limiter: commanded value is infinite or NaN.");
    }
    const double rate = (commanded_values[i] - last_commanded_values[i]) / kDeltaT;
    const double clamped = std::max(std::min(rate, max_derivatives[i]), -max_derivatives[i]);
    limited[i] = last_commanded_values[i] + clamped * kDeltaT;
  }
  return limited;
}

}  // namespace franka

namespace standin_detail {

int error_index(const std::string& name) {
  for (int i = 0; i < 41; ++i) {
    if (name == franka::kFlagNames[i]) return i;
  }
  return -1;
}

}  // namespace standin_detail
