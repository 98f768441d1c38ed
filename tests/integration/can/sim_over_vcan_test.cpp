// Issue 5's last check: `harmoni sim --base-can vcan0` against `harmoni hunter-emu --can vcan0`,
// two processes on a kernel CAN bus, completes the paper's task (paced at real time, ~60 s).
#include <gtest/gtest.h>
#include <limits.h>
#include <unistd.h>

#include <string>

#include "tests/integration/can/can_test_util.hpp"

namespace harmoni {
namespace {

TEST(SimOverVcan, SimCompletesTheTaskAgainstTheHunterEmuProcess) {
  const std::string cli = test::sibling_bin("harmoni");
  if (cli.empty()) GTEST_SKIP() << "no harmoni CLI next to the test binary";
  const std::string emu_out = test::scratch_dir() + "/sim_emu.out";
  const std::string sim_out = test::scratch_dir() + "/sim.out";
  test::Child emu({cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "240"}, emu_out);
  ASSERT_TRUE(emu.started());
  test::Child sim({cli, "sim", "--base-can", test::can_iface(), "--json"}, sim_out);
  ASSERT_TRUE(sim.started());
  const int rc = sim.wait_exit(400000);
  const std::string report = test::read_file(sim_out);
  std::printf("%s", report.c_str());
  EXPECT_EQ(rc, 0) << report << "\n" << test::read_file(emu_out);
  EXPECT_NE(report.find("\"completed\":true"), std::string::npos) << report;
  EXPECT_NE(report.find("\"collisions\":0,"), std::string::npos) << report;
}

}  // namespace
}  // namespace harmoni
