#pragma once
// Stand-in for libfranka 0.9.2 include/franka/duration.h: whole milliseconds, all noexcept.
#include <chrono>
#include <cstdint>

namespace franka {

class Duration {
 public:
  Duration() noexcept = default;
  explicit Duration(uint64_t milliseconds) noexcept : d_(milliseconds) {}
  Duration(std::chrono::duration<uint64_t, std::milli> duration) noexcept : d_(duration) {}
  Duration(const Duration&) = default;
  Duration& operator=(const Duration&) = default;

  operator std::chrono::duration<uint64_t, std::milli>() const noexcept { return d_; }

  double toSec() const noexcept { return static_cast<double>(d_.count()) / 1000.0; }
  uint64_t toMSec() const noexcept { return d_.count(); }

  Duration operator+(const Duration& rhs) const noexcept { return Duration(d_ + rhs.d_); }
  Duration& operator+=(const Duration& rhs) noexcept {
    d_ += rhs.d_;
    return *this;
  }
  Duration operator-(const Duration& rhs) const noexcept { return Duration(d_ - rhs.d_); }
  Duration& operator-=(const Duration& rhs) noexcept {
    d_ -= rhs.d_;
    return *this;
  }
  Duration operator*(uint64_t rhs) const noexcept { return Duration(d_ * rhs); }
  Duration& operator*=(uint64_t rhs) noexcept {
    d_ *= rhs;
    return *this;
  }
  uint64_t operator/(const Duration& rhs) const noexcept { return d_ / rhs.d_; }
  Duration operator/(uint64_t rhs) const noexcept { return Duration(d_ / rhs); }
  Duration& operator/=(uint64_t rhs) noexcept {
    d_ /= rhs;
    return *this;
  }
  Duration operator%(const Duration& rhs) const noexcept { return Duration(d_ % rhs.d_); }
  Duration operator%(uint64_t rhs) const noexcept { return Duration(d_ % rhs); }
  Duration& operator%=(const Duration& rhs) noexcept {
    d_ %= rhs.d_;
    return *this;
  }
  Duration& operator%=(uint64_t rhs) noexcept {
    d_ %= rhs;
    return *this;
  }

  bool operator==(const Duration& rhs) const noexcept { return d_ == rhs.d_; }
  bool operator!=(const Duration& rhs) const noexcept { return d_ != rhs.d_; }
  bool operator<(const Duration& rhs) const noexcept { return d_ < rhs.d_; }
  bool operator<=(const Duration& rhs) const noexcept { return d_ <= rhs.d_; }
  bool operator>(const Duration& rhs) const noexcept { return d_ > rhs.d_; }
  bool operator>=(const Duration& rhs) const noexcept { return d_ >= rhs.d_; }

 private:
  std::chrono::duration<uint64_t, std::milli> d_{};
};

inline Duration operator*(uint64_t lhs, const Duration& rhs) noexcept { return rhs * lhs; }

}  // namespace franka
