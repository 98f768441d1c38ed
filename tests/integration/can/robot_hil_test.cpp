// Issue 13's hardware-in-the-loop runs: `harmoni-fw --robot` with the Hunter emulator as another
// process on vcan0 and both arms through the libfranka stand-in (its MuJoCo bench, the simulated
// operator on the leader), paced at real time. The paper's task end to end, then the faults: the
// follower's FCI loop killed mid-navigation and recovered on command, the Hunter gone, the host
// link flooded.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <limits.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <regex>
#include <string>
#include <thread>

#include "tests/integration/can/can_test_util.hpp"

namespace harmoni {
namespace {

struct Hil {
  std::string fw = test::sibling_bin("harmoni-fw");
  std::string cli = test::sibling_bin("harmoni");
  std::string robot = test::robot_on_test_can("hil-robot.toml");
  bool ready() const { return !fw.empty() && !cli.empty() && !robot.empty(); }
};

// Runs a shell command, returns its output (stdout and stderr) and sets rc.
std::string run(const std::string& cmd, int& rc) {
  const std::string out = test::scratch_dir() + "/hil-cmd.out";
  rc = test::sh(cmd + " >" + out + " 2>&1");
  return test::read_file(out);
}

std::string ctl(const Hil& h, int port, const std::string& key, const std::string& args, int& rc) {
  return run(h.cli + " ctl --timeout 2000 --link 127.0.0.1:" + std::to_string(port) + " --key " +
                 key + " " + args,
             rc);
}

// Polls `done` every 200 ms for up to `seconds` of wall time (each poll runs a command, which
// takes long in the guest: test::wait_until counts polls, not time).
bool poll_for(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    test::sleep_ms(200);
  }
  return done();
}

// The Hunter emulator is on the bus (its first line is out) before harmoni-fw starts, as the real
// base is powered before the firmware runs; a slow start of the emulator (loading its libraries
// in the guest) then never falls inside the executive's run.
bool hunter_on_bus(const std::string& out) {
  return poll_for([&] { return test::read_file(out).find("hunter-emu: on ") != std::string::npos; },
                  60);
}

// The number after `label` in `text` (-1 if absent).
long long number_after(const std::string& text, const std::string& label) {
  const auto at = text.find(label);
  if (at == std::string::npos) return -1;
  return std::atoll(text.c_str() + at + label.size());
}

TEST(RobotHil, HarmoniFwRobotCompletesThePaperTaskOnTheBenchAndTheHunterEmulator) {
  const Hil h;
  if (!h.ready()) GTEST_SKIP() << "harmoni-fw or harmoni not next to the test binary";
  const std::string dir = test::scratch_dir();
  test::Child emu({h.cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "400", "--rt",
                   "--rt-priority", "80", "--steps-per-wake", "5"},
                  dir + "/hil_emu.out");
  ASSERT_TRUE(emu.started());
  ASSERT_TRUE(hunter_on_bus(dir + "/hil_emu.out")) << test::read_file(dir + "/hil_emu.out");
  const std::string log = dir + "/hil.hlog";
  // The run ends by itself when the task is done; --max-time bounds it (in frames) if it is not.
  test::Child fw({h.fw, "--robot", h.robot, "--log", log, "--max-time", "300"},
                 dir + "/hil_fw.out");
  ASSERT_TRUE(fw.started());
  const int rc = fw.wait_exit(380000);
  if (rc < 0) ADD_FAILURE() << "harmoni-fw --robot did not exit within 380 s of wall time";
  const std::string report = test::read_file(dir + "/hil_fw.out");
  std::printf("%s", report.c_str());
  EXPECT_EQ(rc, 0) << report << "\n" << test::read_file(dir + "/hil_emu.out");
  EXPECT_NE(report.find("task completed"), std::string::npos) << report;
  EXPECT_NE(report.find("collisions 0 "), std::string::npos) << report;
  EXPECT_NE(report.find("leader state age: p50"), std::string::npos) << report;
  EXPECT_NE(report.find("follower state age: p50"), std::string::npos) << report;
  int lrc = 0;
  const std::string html = dir + "/hil.html";
  const std::string said = run(h.cli + " log report " + log + " -o " + html, lrc);
  EXPECT_EQ(lrc, 0) << said;
  EXPECT_NE(test::read_file(html).find("<svg"), std::string::npos);
}

TEST(RobotHil, TheFollowersLoopKilledMidNavigationStopsTheBaseAndRecoversOnCommand) {
  const Hil h;
  if (!h.ready()) GTEST_SKIP() << "harmoni-fw or harmoni not next to the test binary";
  const std::string dir = test::scratch_dir();
  const std::string key = dir + "/hil.key";
  int rc = 0;
  ASSERT_EQ((run(h.cli + " ctl keygen " + key, rc), rc), 0);
  const int port = 47871;
  test::Child emu({h.cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "120", "--rt",
                   "--rt-priority", "80", "--steps-per-wake", "5"},
                  dir + "/hil_emu2.out");
  ASSERT_TRUE(hunter_on_bus(dir + "/hil_emu2.out")) << test::read_file(dir + "/hil_emu2.out");
  // The reflex 8 s in: the base is driving (it starts within about 2 s).
  test::Child fw({"env", "HARMONI_HIL_FAULTS=follower-reflex@8", h.fw, "--robot", h.robot, "--link",
                  "127.0.0.1:" + std::to_string(port), "--key", key, "--max-time", "30"},
                 dir + "/hil_fw2.out");
  ASSERT_TRUE(fw.started());
  // After the reflex: the follower's loop has ended with libfranka's text and its errors.
  std::string status;
  ASSERT_TRUE(poll_for(
      [&] {
        status = ctl(h, port, key, "status", rc);
        // The device line changes at once; the core declares the state lost 15 frames later.
        return status.find("follower: stopped") != std::string::npos &&
               status.find("FRA state lost") != std::string::npos;
      },
      40))
      << status;
  EXPECT_NE(status.find("joint_reflex"), std::string::npos) << status;
  EXPECT_NE(status.find("FRA state lost"), std::string::npos) << status;
  // Recovery on command, once everything is still.
  std::string said;
  ASSERT_TRUE(poll_for(
      [&] {
        said = ctl(h, port, key, "recover", rc);
        return rc == 0;
      },
      20))
      << said;
  ASSERT_TRUE(poll_for(
      [&] {
        status = ctl(h, port, key, "status", rc);
        return status.find("follower: running") != std::string::npos &&
               status.find("FRA state lost") == std::string::npos;
      },
      10))
      << status;
  EXPECT_NE(status.find("restarts 1"), std::string::npos) << status;
  fw.wait_exit(40000);
  const std::string report = test::read_file(dir + "/hil_fw2.out");
  std::printf("%s", report.c_str());
  // The base command went to zero within 20 ms of the follower's last good state.
  const long long ms = number_after(report, "(");
  const auto line = report.find("follower state lost:");
  ASSERT_NE(line, std::string::npos) << report;
  const std::string tail = report.substr(line, report.find('\n', line) - line);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(tail, m, std::regex("\\((\\d+) ms after the last good state\\)")))
      << tail;
  EXPECT_LE(std::stoi(m[1]), 20) << tail;
  (void)ms;
}

TEST(RobotHil, TheHunterGoneStopsTheBaseAndTheRunGoesOn) {
  const Hil h;
  if (!h.ready()) GTEST_SKIP() << "harmoni-fw or harmoni not next to the test binary";
  const std::string dir = test::scratch_dir();
  const std::string key = dir + "/hil3.key";
  int rc = 0;
  ASSERT_EQ((run(h.cli + " ctl keygen " + key, rc), rc), 0);
  const int port = 47872;
  auto emu = std::make_unique<test::Child>(
      std::vector<std::string>{h.cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "60",
                               "--rt"},
      dir + "/hil_emu3.out");
  ASSERT_TRUE(hunter_on_bus(dir + "/hil_emu3.out")) << test::read_file(dir + "/hil_emu3.out");
  test::Child fw({h.fw, "--robot", h.robot, "--link", "127.0.0.1:" + std::to_string(port), "--key",
                  key, "--max-time", "16"},
                 dir + "/hil_fw3.out");
  ASSERT_TRUE(fw.started());
  test::sleep_ms(7000);
  emu.reset();  // the Hunter stops answering
  std::string status;
  EXPECT_TRUE(poll_for(
      [&] {
        status = ctl(h, port, key, "status", rc);
        return status.find("base stopped") != std::string::npos ||
               status.find("Base stopped") != std::string::npos;
      },
      10))
      << status;
  EXPECT_EQ(fw.wait_exit(30000), 0) << test::read_file(dir + "/hil_fw3.out");
  const std::string report = test::read_file(dir + "/hil_fw3.out");
  std::printf("%s", report.c_str());
  // The bench places the base where the core's odometry says: with the feedback gone that pose
  // stops too (it used to run on at the last measured speed into a wall).
  EXPECT_NE(report.find("collisions 0 "), std::string::npos) << report;
}

// Floods the link with hellos and junk from another thread while harmoni-fw runs; returns the
// run's report.
std::string run_with_flood(const Hil& h, int port, bool flood, const std::string& name) {
  const std::string dir = test::scratch_dir();
  test::Child emu({h.cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "40", "--rt",
                   "--rt-priority", "80", "--steps-per-wake", "5"},
                  dir + "/" + name + "_emu.out");
  if (!hunter_on_bus(dir + "/" + name + "_emu.out")) {
    ADD_FAILURE() << "hunter-emu did not start: " << test::read_file(dir + "/" + name + "_emu.out");
    return {};
  }
  test::Child fw(
      {h.fw, "--robot", h.robot, "--link", "127.0.0.1:" + std::to_string(port), "--max-time", "10"},
      dir + "/" + name + ".out");
  std::atomic<bool> stop{false};
  std::thread flooder;
  std::uint64_t sent = 0;
  if (flood) {
    flooder = std::thread([&] {
      const int s = socket(AF_INET, SOCK_DGRAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(port));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      unsigned char junk[64] = {'H', 'L'};
      while (!stop.load()) {
        for (int i = 0; i < 50; ++i) {
          junk[2] = static_cast<unsigned char>(sent);
          (void)sendto(s, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
          ++sent;
        }
        usleep(1000);
      }
      close(s);
    });
  }
  fw.wait_exit(40000);
  stop.store(true);
  if (flooder.joinable()) flooder.join();
  std::string report = test::read_file(dir + "/" + name + ".out");
  std::printf("%s: %llu datagrams sent\n%s", name.c_str(), static_cast<unsigned long long>(sent),
              report.c_str());
  return report;
}

TEST(RobotHil, AFloodedHostLinkLeavesTheControlOverrunsUnchanged) {
  const Hil h;
  if (!h.ready()) GTEST_SKIP() << "harmoni-fw or harmoni not next to the test binary";
  const std::string quiet = run_with_flood(h, 47873, false, "hil_quiet");
  const std::string flooded = run_with_flood(h, 47874, true, "hil_flood");
  const long long q = number_after(quiet, "missed deadlines ");
  const long long f = number_after(flooded, "missed deadlines ");
  ASSERT_GE(q, 0) << quiet;
  ASSERT_GE(f, 0) << flooded;
  // The link runs on its own thread below the executive's priority: a flood costs the loop
  // nothing beyond the guest's own noise (one CPU shared with the bench and the emulator, where
  // two quiet runs differ by hundreds of missed deadlines: 876 and 3400 were both seen).
  EXPECT_LE(f, 2 * q + 1000) << "quiet " << q << ", flooded " << f;
}

}  // namespace
}  // namespace harmoni

namespace harmoni {
namespace {
// Diagnosis only (run with --gtest_also_run_disabled_tests): ten seconds of the HIL run, its
// report.
TEST(RobotHil, DISABLED_TenSecondsReport) {
  const Hil h;
  if (!h.ready()) GTEST_SKIP();
  const std::string dir = test::scratch_dir();
  test::Child emu({h.cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "30", "--rt",
                   "--rt-priority", "80", "--steps-per-wake", "5"},
                  dir + "/d_emu.out");
  ASSERT_TRUE(hunter_on_bus(dir + "/d_emu.out"));
  test::Child fw({h.fw, "--robot", h.robot, "--max-time", "10"}, dir + "/d_fw.out");
  fw.wait_exit(60000);
  emu.wait_exit(30000);
  std::printf("%s\n%s", test::read_file(dir + "/d_fw.out").c_str(),
              test::read_file(dir + "/d_emu.out").c_str());
}
}  // namespace
}  // namespace harmoni
