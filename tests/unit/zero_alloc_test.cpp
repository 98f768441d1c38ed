// The control path allocates nothing after init: 100,000 executive frames on synthetic input
// (parameter commits, arm-state loss, NaN bursts included) with every allocation counted, and
// the frames that write the densest map into the log.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "firmware/app/controller.hpp"
#include "hal/posix/host_link.hpp"
#include "hal/replay/synthetic_input.hpp"
#include "tests/support/alloc_guard.hpp"

namespace harmoni {
namespace {

TEST(AllocGuard, CountsAllocationsItSees) {
  // Called through volatile pointers so the compiler cannot elide the pairs.
  void* (*volatile op_new)(std::size_t) = &::operator new;
  void (*volatile op_delete)(void*) noexcept = &::operator delete;
  void* (*volatile c_malloc)(std::size_t) = &std::malloc;
  void (*volatile c_free)(void*) = &std::free;
  test::alloc_guard_reset();
  op_delete(op_new(32));
  c_free(c_malloc(16));
  const auto c = test::alloc_guard_counts();
  EXPECT_EQ(c.news, 1u);
  EXPECT_EQ(c.deletes, 1u);
  EXPECT_EQ(c.mallocs, 1u);
  EXPECT_EQ(c.frees, 1u);
  EXPECT_EQ(c.total(), 4u);
}

TEST(ZeroAlloc, HundredThousandFramesAfterInitAllocateNothing) {
  constexpr int kFrames = 100000;
  // Init: everything sized at compile time is created here, before the guard is armed.
  auto ctl = std::make_unique<app::Controller>();
  auto in = std::make_unique<app::CycleInput>();
  auto out = std::make_unique<app::CycleOutput>();
  hal::SyntheticInput gen(7);
  std::uint64_t notifications = 0;
  std::uint64_t log_bytes = 0;

  test::alloc_guard_reset();
  for (int f = 0; f < kFrames; ++f) {
    gen.next(*in);
    ctl->step(*in, *out);
    notifications += out->notifications.size();
    log_bytes += out->log.size();
  }
  const auto c = test::alloc_guard_counts();

  EXPECT_EQ(c.total(), 0u) << "news " << c.news << " deletes " << c.deletes << " mallocs "
                           << c.mallocs << " frees " << c.frees;
  EXPECT_EQ(ctl->frame(), static_cast<std::uint64_t>(kFrames));
  // The run exercised the paths that could allocate: notifications and log records happened.
  EXPECT_GT(notifications, 0u);
  EXPECT_GT(log_bytes, 0u);
}

// The host link's real-time hooks: placing commands, acknowledgements, status snapshots and
// the event ring (mode, notification, fault and base changes) allocate nothing either.
TEST(ZeroAlloc, TheHostLinksFrameHooksAllocateNothing) {
  constexpr int kFrames = 20000;
  auto ctl = std::make_unique<app::Controller>();
  auto in = std::make_unique<app::CycleInput>();
  auto out = std::make_unique<app::CycleOutput>();
  hal::SyntheticInput gen(7);
  auto server = std::make_unique<hal::HostLinkServer>();
  hal::HostLinkConfig cfg;
  cfg.port = 0;
  ASSERT_EQ(server->open(std::move(cfg), *ctl), "");
  std::uint64_t notifications = 0;

  test::alloc_guard_reset();
  for (int f = 0; f < kFrames; ++f) {
    gen.next(*in);
    server->frame_input(*in);
    ctl->step(*in, *out);
    server->frame_output(*in, *out, *ctl, {});
    notifications += out->notifications.size();
  }
  const auto c = test::alloc_guard_counts();

  EXPECT_EQ(c.total(), 0u) << "news " << c.news << " deletes " << c.deletes << " mallocs "
                           << c.mallocs << " frees " << c.frees;
  EXPECT_GT(notifications, 0u);  // events were pushed (and the ring ran full: nobody drains it)
}

TEST(ZeroAlloc, WritingTheMapIntoTheLogAllocatesNothing) {
  auto ctl = std::make_unique<app::Controller>();
  auto map = std::make_unique<nav::OccupancyGrid>();
  map->geometry.width = nav::kMaxGridWidth;
  map->geometry.height = nav::kMaxGridHeight;
  for (int cy = 0; cy < nav::kMaxGridHeight; ++cy) {
    for (int cx = 0; cx < nav::kMaxGridWidth; ++cx) {
      map->set(cx, cy, (cx + cy) % 2 ? nav::kOccOccupied : nav::kOccUnknown);
    }
  }
  ASSERT_EQ(ctl->set_map(*map), nullptr);
  ctl->set_goal({10.0, 10.0, 0.0});
  auto in = std::make_unique<app::CycleInput>();
  auto out = std::make_unique<app::CycleOutput>();
  hal::SyntheticInput gen(7);

  test::alloc_guard_reset();
  int frames = 0;
  for (; frames < 20000 && ctl->map_log().pending(); ++frames) {
    gen.next(*in);
    ctl->step(*in, *out);
  }
  const auto c = test::alloc_guard_counts();

  EXPECT_FALSE(ctl->map_log().pending()) << "the map was not written in " << frames << " frames";
  EXPECT_EQ(c.total(), 0u) << "news " << c.news << " deletes " << c.deletes << " mallocs "
                           << c.mallocs << " frees " << c.frees;
}

}  // namespace
}  // namespace harmoni
