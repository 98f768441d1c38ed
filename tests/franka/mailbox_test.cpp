// hal/franka/mailbox.hpp: newest value wins, values keep their stamps (ages), no torn reads.
#include "hal/franka/mailbox.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "tests/franka/franka_test_util.hpp"

namespace harmoni::hal {
namespace {

struct Stamped {
  std::uint64_t value = 0;
  std::uint64_t stamp_ns = 0;
};

TEST(Mailbox, EmptyUntilTheFirstWrite) {
  Mailbox<Stamped> box;
  Stamped s;
  EXPECT_FALSE(box.read(s));
  box.write({7, 1000});
  ASSERT_TRUE(box.read(s));
  EXPECT_EQ(s.value, 7u);
}

TEST(Mailbox, StartedWithAValueGivesItUntilTheFirstWrite) {
  Mailbox<Stamped> box(Stamped{5, 500});
  Stamped s;
  ASSERT_TRUE(box.read(s));
  EXPECT_EQ(s.value, 5u);
  ASSERT_TRUE(box.read(s));  // still the initial one: nothing new was written
  EXPECT_EQ(s.stamp_ns, 500u);
  box.write({6, 600});
  box.write({7, 700});
  ASSERT_TRUE(box.read(s));
  EXPECT_EQ(s.value, 7u);
}

TEST(Mailbox, ReadsTheNewestValueWithItsStampSoItsAgeGrowsUntilTheNextWrite) {
  Mailbox<Stamped> box;
  box.write({1, 1000});
  box.write({2, 2000});
  box.write({3, 3000});
  Stamped s;
  ASSERT_TRUE(box.read(s));
  EXPECT_EQ(s.value, 3u);
  EXPECT_EQ(s.stamp_ns, 3000u);
  // No new write: the same value again, so its age (now - stamp) keeps growing.
  for (std::uint64_t now : {3500u, 9000u, 20000u}) {
    ASSERT_TRUE(box.read(s));
    EXPECT_EQ(s.stamp_ns, 3000u);
    EXPECT_EQ(now - s.stamp_ns, now - 3000u);
  }
  box.write({4, 21000});
  ASSERT_TRUE(box.read(s));
  EXPECT_EQ(s.value, 4u);
  EXPECT_EQ(s.stamp_ns, 21000u);
}

TEST(Mailbox, InterleavedWritesAndReadsNeverReturnAnOlderValue) {
  Mailbox<Stamped> box;
  Stamped s;
  for (std::uint64_t k = 1; k < 100; ++k) {
    box.write({k, k});
    if (k % 3 == 0) box.write({k, k});  // a second write before the read
    ASSERT_TRUE(box.read(s));
    EXPECT_EQ(s.value, k);
  }
}

struct Wide {
  std::array<std::uint64_t, 40> words{};  // 320 bytes: a torn copy would mix two writes
};

TEST(Mailbox, NoTornReadsUnderAWriterThread) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  Mailbox<Wide> box;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Wide w;
    for (std::uint64_t k = 1; !done.load(std::memory_order_relaxed); ++k) {
      w.words.fill(k);
      box.write(w);
      // On a loaded machine writer and reader may share one core: without giving it up after
      // each write, a reader's time slice sees at most one new value.
      std::this_thread::yield();
    }
  });
  // Read until many different values went by (the writer thread may start late on a loaded
  // machine: the deadline only bounds a hang).
  std::uint64_t last = 0, torn = 0, backwards = 0, changes = 0;
  Wide r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (changes < 2000 && std::chrono::steady_clock::now() < deadline) {
    if (!box.read(r)) continue;
    for (std::uint64_t v : r.words) torn += v != r.words[0];
    backwards += r.words[0] < last;
    changes += r.words[0] != last;
    last = r.words[0];
  }
  done = true;
  writer.join();
  // Up to 2000 values are checked; a machine loaded enough to share one core among many threads
  // lets fewer go by before the deadline, and a hundred still make the test mean something.
  EXPECT_GE(changes, 100u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
}

}  // namespace
}  // namespace harmoni::hal
