// harmoni-fw --check's CAN lines on a kernel CAN stack: vcan0 read over rtnetlink (a virtual
// bus: up, no bit rate, a warning), the Hunter line ok while `harmoni hunter-emu --can vcan0`
// runs and FAIL without it, in the library and through the binary.
#include <gtest/gtest.h>
#include <limits.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "hal/target/bringup_check.hpp"
#include "tests/integration/can/can_test_util.hpp"

namespace harmoni {
namespace {

using hal::CheckLevel;

// `harmoni-fw --check FILE`: exit status and output.
int run_check(const std::string& fw, const std::string& robot, std::string& out) {
  FILE* p = popen((fw + " --check " + robot + " 2>&1").c_str(), "r");
  if (p == nullptr) return -1;
  char buf[4096];
  std::size_t n = 0;
  out.clear();
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int s = pclose(p);
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

TEST(BringupCheckOverVcan, VcanIsUpWithoutABitRate) {
  const hal::CanLinkInfo info = hal::query_can_link(test::can_iface());
  EXPECT_EQ(info.error, "");
  EXPECT_TRUE(info.exists);
  EXPECT_TRUE(info.up);
  EXPECT_EQ(info.kind, "vcan");
  EXPECT_EQ(info.bitrate, 0u);
  bool usable = false;
  const hal::CheckLine l = hal::can_link_line(test::can_iface(), 500000, info, &usable);
  EXPECT_EQ(l.level, CheckLevel::kWarn) << l.found;
  EXPECT_TRUE(usable);
}

TEST(BringupCheckOverVcan, TheHunterAnswersWhileTheEmulatorRuns) {
  const std::string cli = test::sibling_bin("harmoni");
  const std::string fw = test::sibling_bin("harmoni-fw");
  if (cli.empty() || fw.empty()) GTEST_SKIP() << "no harmoni / harmoni-fw next to the test binary";
  const std::string out = test::scratch_dir() + "/bringup_emu.out";
  test::Child emu({cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "20"}, out);
  ASSERT_TRUE(emu.started());
  // Each try listens for 100 ms; the emulator process takes a moment to start sending.
  hal::CheckLine l{CheckLevel::kFail, "Hunter", "not tried", ""};
  for (int i = 0; i < 100 && l.level != CheckLevel::kOk; ++i) {
    l = hal::check_hunter(test::can_iface(), 100);
  }
  EXPECT_EQ(l.level, CheckLevel::kOk) << l.found << "\n" << test::read_file(out);
  EXPECT_NE(l.found.find("the base answers on " + test::can_iface()), std::string::npos) << l.found;
  std::string report;
  const int rc = run_check(fw, test::robot_on_test_can("robot_vcan.toml"), report);
  std::printf("%s", report.c_str());
  EXPECT_NE(report.find("warn  CAN interface: " + test::can_iface() + " is up but virtual"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("ok    Hunter: the base answers"), std::string::npos) << report;
  EXPECT_EQ(rc, 1) << report;  // the guest has no RT kernel, no arms, no devices
}

TEST(BringupCheckOverVcan, WithoutTheEmulatorTheHunterLineFails) {
  const hal::CheckLine l = hal::check_hunter(test::can_iface(), 100);
  EXPECT_EQ(l.level, CheckLevel::kFail) << l.found;
  EXPECT_NE(l.found.find("no frame from the base on " + test::can_iface() + " within 100 ms"),
            std::string::npos)
      << l.found;
  const std::string fw = test::sibling_bin("harmoni-fw");
  if (fw.empty()) GTEST_SKIP() << "no harmoni-fw next to the test binary";
  std::string report;
  EXPECT_EQ(run_check(fw, test::robot_on_test_can("robot_vcan.toml"), report), 1) << report;
  EXPECT_NE(report.find("FAIL  Hunter: no frame from the base"), std::string::npos) << report;
}

}  // namespace
}  // namespace harmoni
