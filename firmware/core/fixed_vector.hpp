#pragma once
// Array-backed vector with a compile-time capacity. Writes that do not fit are refused
// (try_push_back returns false); indexing outside size() panics.
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

#include "firmware/core/panic.hpp"

namespace harmoni::core {

template <typename T, std::size_t N>
class FixedVector {
  static_assert(N > 0, "capacity must be positive");
  static_assert(std::is_trivially_destructible_v<T>, "elements must be trivially destructible");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  constexpr FixedVector() = default;

  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  bool try_push_back(const T& v) {
    if (size_ == N) return false;
    data_[size_++] = v;
    return true;
  }
  // For callers that have checked capacity: panics when full.
  void push_back(const T& v) {
    if (!try_push_back(v)) panic("FixedVector::push_back on a full vector");
  }
  void pop_back() {
    if (size_ == 0) panic("FixedVector::pop_back on an empty vector");
    --size_;
  }
  void clear() { size_ = 0; }
  // Shrinks, or grows with value-initialised elements; returns false if n > capacity.
  bool resize(std::size_t n) {
    if (n > N) return false;
    for (std::size_t i = size_; i < n; ++i) data_[i] = T{};
    size_ = n;
    return true;
  }
  // For buffers filled through data(): declares the first n elements as the contents.
  bool set_size(std::size_t n) {
    if (n > N) return false;
    size_ = n;
    return true;
  }
  bool erase_at(std::size_t i) {
    if (i >= size_) return false;
    // size_ <= N always; the second bound says so to the compiler (GCC 12 -Warray-bounds).
    for (std::size_t k = i + 1; k < size_ && k < N; ++k) data_[k - 1] = data_[k];
    --size_;
    return true;
  }

  T& operator[](std::size_t i) {
    if (i >= size_) panic("FixedVector index out of range");
    return data_[i];
  }
  const T& operator[](std::size_t i) const {
    if (i >= size_) panic("FixedVector index out of range");
    return data_[i];
  }
  T* at(std::size_t i) { return i < size_ ? &data_[i] : nullptr; }
  const T* at(std::size_t i) const { return i < size_ ? &data_[i] : nullptr; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }

 private:
  T data_[N]{};
  std::size_t size_ = 0;
};

}  // namespace harmoni::core
