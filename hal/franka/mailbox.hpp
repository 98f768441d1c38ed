#pragma once
// A wait-free single-writer, single-reader mailbox for the newest value (a triple buffer): the
// writer fills its own slot and swaps it with the middle one; the reader swaps the middle slot
// for its own when it holds something new. Neither side ever blocks, spins or allocates, and the
// reader never sees a half-written value, because a slot belongs to exactly one side at a time
// and changes hands only through the atomic exchange (acq_rel). The FCI loop (a SCHED_FIFO
// thread) and the executive may preempt each other anywhere without a priority inversion, which
// a seqlock's retrying reader or a mutex would risk on one core.
//
// Exactly one thread writes and exactly one thread reads a given Mailbox.
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace harmoni::hal {

template <typename T>
class Mailbox {
  static_assert(std::is_trivially_copyable<T>::value, "Mailbox holds plain data");

 public:
  Mailbox() = default;
  // Starts out holding `initial`: read() gives it until the first write.
  explicit Mailbox(const T& initial) : has_value_(true) {
    for (Slot& slot : slots_) slot = initial;
  }

  // Writer side: publish v as the newest value.
  void write(const T& v) {
    slots_[back_] = v;
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kNew), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  // Reader side: the newest value written, or false if nothing was ever written. Repeated calls
  // without a new write return the same value again.
  bool read(T& out) const {
    if (middle_.load(std::memory_order_relaxed) & kNew) {
      const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = old & kIndex;
      has_value_ = true;
    }
    if (!has_value_) return false;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kNew = 0x4;

  // Each slot on its own cache line: the two sides never share one while they copy.
  struct alignas(64) Slot {
    T value{};
    Slot& operator=(const T& v) {
      value = v;
      return *this;
    }
    operator const T&() const { return value; }  // NOLINT(google-explicit-constructor)
  };
  mutable std::array<Slot, 3> slots_{};
  alignas(64) mutable std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;           // the writer's slot
  alignas(64) mutable std::uint8_t front_ = 2;  // the reader's slot
  mutable bool has_value_ = false;
};

}  // namespace harmoni::hal
