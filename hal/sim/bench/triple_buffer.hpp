#pragma once
// A wait-free single-producer, single-consumer mailbox for the newest value: the producer fills
// back() and publish()es it; the consumer's newest() returns the latest published value (or the
// one it had, when nothing new came). Neither side ever waits for the other. Three slots: the
// producer's, the consumer's and the one in between, whose index (with a "fresh" bit) is the
// only shared word.
#include <array>
#include <atomic>

namespace harmoni::hal {

template <class T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  explicit TripleBuffer(const T& initial) { slots_.fill(initial); }

  // Producer side (one thread).
  T& back() { return slots_[back_]; }
  void publish() { back_ = state_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex; }
  void publish(const T& v) {
    back() = v;
    publish();
  }

  // Consumer side (one thread).
  const T& newest() {
    if ((state_.load(std::memory_order_relaxed) & kFresh) != 0U) {
      front_ = state_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    }
    return slots_[front_];
  }

 private:
  static constexpr unsigned kFresh = 4U;
  static constexpr unsigned kIndex = 3U;
  std::array<T, 3> slots_{};
  std::atomic<unsigned> state_{1U};  // the middle slot's index | kFresh when not yet taken
  unsigned back_ = 0U;
  unsigned front_ = 2U;
};

}  // namespace harmoni::hal
