// The FCI loop allocates nothing once running: the adapter's torque callback, the mailboxes and
// (for the test to mean anything) the stand-in's loop around them, with every allocation in the
// process counted while two arms run and the executive side reads and commands.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "hal/franka/franka_arm.hpp"
#include "tests/franka/franka_test_util.hpp"
#include "tests/franka_standin/simple_bench.h"
#include "tests/support/alloc_guard.hpp"

namespace harmoni::hal {
namespace {

TEST(FrankaAlloc, RunningArmLoopsAndTheExecutiveSideAllocateNothing) {
  HARMONI_SKIP_THREADED_UNDER_QEMU();
  auto bench = std::make_shared<franka_standin::SimpleBench>();
  franka_standin::SimpleArm& lra = bench->add_arm("lra");
  bench->add_arm("fra");
  franka_standin::install_bench(bench);
  {
    FrankaArm leader(harmoni::test::test_arm_config("leader", "lra"));
    FrankaArm follower(harmoni::test::test_arm_config("follower", "fra"));
    ASSERT_EQ(leader.start(), "");
    ASSERT_EQ(follower.start(), "");
    ASSERT_TRUE(harmoni::test::eventually([&] { return lra.commands() > 20; }));

    test::alloc_guard_reset();
    const std::uint64_t cycles_before = leader.status().cycles;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    app::Joints tau{};
    tau[0] = 0.1;
    std::uint64_t reads = 0;
    while (std::chrono::steady_clock::now() < end) {
      ArmSample s;
      reads += leader.latest(s) ? 1 : 0;
      reads += follower.latest(s) ? 1 : 0;
      const auto now =
          static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::steady_clock::now().time_since_epoch())
                                         .count());
      leader.command(tau, now);
      follower.command(tau, now);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const test::AllocCounts c = test::alloc_guard_counts();
    EXPECT_EQ(c.total(), 0u) << c.news << " new, " << c.mallocs << " malloc";
    EXPECT_GT(reads, 0u);
    EXPECT_GT(leader.status().cycles, cycles_before);  // status() itself may allocate: after
  }
  franka_standin::install_bench(nullptr);
}

}  // namespace
}  // namespace harmoni::hal
