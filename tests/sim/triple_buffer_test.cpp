// The bench's wait-free newest-value mailbox (hal/sim/bench/triple_buffer.hpp).
#include "hal/sim/bench/triple_buffer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "tests/franka/franka_test_util.hpp"  // HARMONI_SKIP_THREADED_UNDER_QEMU

namespace harmoni::hal {
namespace {

TEST(TripleBuffer, GivesTheInitialValueThenTheNewestPublishedOne) {
  TripleBuffer<int> box(7);
  EXPECT_EQ(box.newest(), 7);
  box.publish(1);
  box.publish(2);
  EXPECT_EQ(box.newest(), 2);
  EXPECT_EQ(box.newest(), 2);  // nothing new: the same value again
  box.back() = 3;              // filled but not yet published: not visible
  EXPECT_EQ(box.newest(), 2);
  box.publish();
  EXPECT_EQ(box.newest(), 3);
  for (int k = 4; k < 10; ++k) box.publish(k);
  EXPECT_EQ(box.newest(), 9);
}

struct Wide {
  std::array<std::uint64_t, 32> words{};
};

TEST(TripleBuffer, NeverTearsOrGoesBackwardsUnderAWriterThread) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  TripleBuffer<Wide> box;
  std::atomic<bool> started{false};
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t k = 1; !done.load(std::memory_order_relaxed); ++k) {
      box.back().words.fill(k);
      box.publish();
      started.store(true, std::memory_order_relaxed);
    }
  });
  while (!started.load(std::memory_order_relaxed)) std::this_thread::yield();
  std::uint64_t last = 0, torn = 0, backwards = 0;
  for (int i = 0; i < 200000; ++i) {
    const Wide& r = box.newest();
    for (std::uint64_t v : r.words) torn += v != r.words[0] ? 1U : 0U;
    backwards += r.words[0] < last ? 1U : 0U;
    last = r.words[0];
  }
  done = true;
  writer.join();
  EXPECT_GT(last, 0u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
}

}  // namespace
}  // namespace harmoni::hal
