// The firmware's base supervisor drives the Hunter emulator over vcan0 through two SocketCanBus
// instances, stepped at 1 ms on absolute deadlines, while candump watches the bus; and the same
// supervisor against `harmoni hunter-emu --can vcan0` running as its own process.
#include <gtest/gtest.h>
#include <time.h>
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/base/base_supervisor.hpp"
#include "firmware/base/hunter_codec.hpp"
#include "firmware/base/hunter_frames.hpp"
#include "hal/sim/hunter_emulator.hpp"
#include "hal/socketcan/socketcan_bus.hpp"
#include "tests/integration/can/can_test_util.hpp"

namespace harmoni {
namespace {

using hal::CanOpenError;
using hal::SocketCanBus;

std::vector<std::uint32_t> ids_of(base::Direction dir) {
  std::vector<std::uint32_t> ids;
  for (const auto& f : base::kHunterFrames)
    if (f.dir == dir) ids.push_back(f.id);
  return ids;
}

// 1 ms ticks on absolute CLOCK_MONOTONIC deadlines, so candump's timestamps show real rates.
// A late tick is counted and the loop catches up; frame time (the step count) stays exact.
class Pacer {
 public:
  Pacer() { clock_gettime(CLOCK_MONOTONIC, &next_); }
  void wait() {
    next_.tv_nsec += 1000000;
    if (next_.tv_nsec >= 1000000000) {
      next_.tv_nsec -= 1000000000;
      ++next_.tv_sec;
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long long late_ns =
        (now.tv_sec - next_.tv_sec) * 1000000000LL + now.tv_nsec - next_.tv_nsec;
    if (late_ns > 1000000) ++overruns_;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) != 0) {
    }
  }
  std::uint64_t overruns() const { return overruns_; }
  // How far behind the last deadline the loop is now, in ms (0 if it kept up on average).
  double lag_ms() const {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double lag = static_cast<double>(now.tv_sec - next_.tv_sec) * 1e3 +
                       static_cast<double>(now.tv_nsec - next_.tv_nsec) * 1e-6;
    return lag > 0.0 ? lag : 0.0;
  }

 private:
  timespec next_{};
  std::uint64_t overruns_ = 0;
};

// One side of the bus: a SocketCanBus plus the frames it sent (for comparison with candump).
struct Side {
  explicit Side(const std::vector<std::uint32_t>& ids) : bus(test::can_iface(), ids) {}
  std::size_t poll() {
    n_rx = bus.receive(rx, kRx);
    return n_rx;
  }
  template <std::size_t K>
  void send_all(const core::FixedVector<core::CanFrame, K>& tx, bool record) {
    for (const auto& f : tx) {
      if (!drop_tx) {
        EXPECT_TRUE(bus.send(f)) << "send of 0x" << std::hex << f.id;
      }
      if (record && !drop_tx) sent.push_back(f);
    }
  }
  static constexpr std::size_t kRx = 64;
  SocketCanBus bus;
  core::CanFrame rx[kRx];
  std::size_t n_rx = 0;
  bool drop_tx = false;  // the test cuts this side's transmitter
  std::vector<core::CanFrame> sent;
};

struct CandumpFrame {
  double t_s;
  std::string frame;
};

std::vector<CandumpFrame> parse_candump(const std::string& log, const std::string& prefix) {
  std::vector<CandumpFrame> out;
  std::istringstream in(log);
  std::string ts, ifc, fr;
  while (in >> ts >> ifc >> fr) {
    if (fr.rfind(prefix, 0) != 0 || ts.size() < 3) continue;
    out.push_back({std::stod(ts.substr(1, ts.size() - 2)), fr});
  }
  return out;
}

// Checks the 0x111 stream candump saw: the frames the supervisor sent, byte for byte and in
// order, and, if the guest kept 1 kHz (a loaded shared machine may not), one every 20 ms.
void expect_stream_matches(const std::vector<CandumpFrame>& dumped,
                           const std::vector<core::CanFrame>& sent, bool kept_real_time) {
  std::vector<std::string> want;
  for (const auto& f : sent)
    if (f.id == 0x111) want.push_back(test::to_cansend(f));
  ASSERT_GE(want.size(), 50u);
  ASSERT_EQ(dumped.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(dumped[i].frame, want[i]) << "0x111 frame " << i;
  }
  const double mean_ms =
      1000.0 * (dumped.back().t_s - dumped.front().t_s) / static_cast<double>(dumped.size() - 1);
  std::printf("  candump: %zu 0x111 frames, mean period %.2f ms%s\n", dumped.size(), mean_ms,
              kept_real_time ? "" : " (not asserted: the guest did not keep 1 kHz)");
  if (kept_real_time) {
    EXPECT_NEAR(mean_ms, 20.0, 1.0);
  }
}

class HunterOverVcan : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string i = test::can_iface();
    ASSERT_EQ(test::sh("tc qdisc del dev " + i + " root >/dev/null 2>&1; ip link set " + i + " up"),
              0);
  }
};

TEST_F(HunterOverVcan, SupervisorDrivesEmulatorAndCandumpSeesThe50HzStream) {
  Side host(ids_of(base::Direction::kBaseToHost));
  Side robot(ids_of(base::Direction::kHostToBase));
  ASSERT_EQ(host.bus.open(), CanOpenError::kNone) << host.bus.last_error();
  ASSERT_EQ(robot.bus.open(), CanOpenError::kNone) << robot.bus.last_error();

  const std::string log = test::scratch_dir() + "/candump_111.log";
  std::unique_ptr<test::Child> dump;
  ASSERT_TRUE(test::start_candump(dump, log, host.bus, "111:7FF,7F1:7FF", 0x7F1));

  base::BaseSupervisor sup;
  sim::HunterEmulator emu;
  const double v_req = 0.15;
  const std::uint64_t tx_before = host.bus.stats().tx;  // candump's probe frames
  std::vector<std::uint64_t> cmd_frames;                // frame numbers of each 0x111 sent
  Pacer pace;
  std::uint64_t running_at = 0;
  const std::uint64_t kFrames = 3000;
  for (std::uint64_t k = 0; k < kFrames; ++k) {
    host.poll();
    core::FixedVector<core::CanFrame, base::BaseSupervisor::kMaxTxPerStep> sup_tx;
    sup.step(host.rx, host.n_rx, v_req, 0.0, sup_tx);
    host.send_all(sup_tx, true);
    for (const auto& f : sup_tx)
      if (f.id == 0x111) cmd_frames.push_back(k);

    robot.poll();
    core::FixedVector<core::CanFrame, sim::HunterEmulator::kMaxTxPerStep> emu_tx;
    emu.step(robot.rx, robot.n_rx, emu_tx);
    robot.send_all(emu_tx, false);

    if (running_at == 0 && sup.status().state == base::BaseState::kRunning) running_at = k;
    pace.wait();
  }
  const double lag_ms = pace.lag_ms();
  test::sleep_ms(100);
  dump->stop();

  const auto& st = sup.status();
  EXPECT_EQ(st.state, base::BaseState::kRunning) << base::base_state_name(st.state);
  EXPECT_GT(running_at, 0u);
  EXPECT_LT(running_at, 1000u);  // feedback, CAN mode, brake release: a few 100 ms frames
  EXPECT_EQ(st.stop_reasons, 0u);
  EXPECT_EQ(emu.control_mode(), base::kModeCan);
  EXPECT_FALSE(emu.brake_locked());
  EXPECT_NEAR(emu.speed_mps(), v_req, 1e-3);
  EXPECT_NEAR(st.motion.v_mps, v_req, 1e-3);  // the supervisor hears it back over the bus
  EXPECT_GT(emu.pose().x_m, 0.2);
  EXPECT_EQ(emu.commands_ignored(), 0u);
  std::printf("  running after %llu frames, base at x = %.3f m\n",
              static_cast<unsigned long long>(running_at), emu.pose().x_m);

  // The steady stream: 0.15 m/s straight is 00 96 00 00 00 00 00 00 (reference §2.2).
  ASSERT_FALSE(host.sent.empty());
  EXPECT_EQ(test::to_cansend(host.sent.back()), "111#0096000000000000");
  // 50 Hz in frame time: one 0x111 every 20 steps, exactly.
  ASSERT_GE(cmd_frames.size(), 100u);
  for (std::size_t i = 1; i < cmd_frames.size(); ++i) {
    ASSERT_EQ(cmd_frames[i] - cmd_frames[i - 1], 20u) << "0x111 number " << i;
  }
  // Ticks come late in bursts (the guest's timers are coarse) and the loop catches up; what
  // matters for the rate candump sees is whether it kept 1 kHz on average.
  const bool kept_real_time = lag_ms < 0.02 * static_cast<double>(kFrames);
  std::printf("  %llu of %llu ticks late, %.1f ms behind at the end\n",
              static_cast<unsigned long long>(pace.overruns()),
              static_cast<unsigned long long>(kFrames), lag_ms);
  expect_stream_matches(parse_candump(test::read_file(log), "111#"), host.sent, kept_real_time);

  for (const Side* s : {&host, &robot}) {
    EXPECT_EQ(s->bus.stats().tx_backpressure, 0u);
    EXPECT_EQ(s->bus.stats().rx_dropped, 0u);
    EXPECT_EQ(s->bus.stats().link_down, 0u);
  }
  EXPECT_EQ(host.bus.stats().tx - tx_before, host.sent.size());
  EXPECT_EQ(sup.rx_counters().unknown_id, 0u);
  EXPECT_EQ(sup.rx_counters().wrong_dlc, 0u);
}

TEST_F(HunterOverVcan, SupervisorRecoversTheBaseFromHostCommunicationLossStandby) {
  Side host(ids_of(base::Direction::kBaseToHost));
  Side robot(ids_of(base::Direction::kHostToBase));
  ASSERT_EQ(host.bus.open(), CanOpenError::kNone);
  ASSERT_EQ(robot.bus.open(), CanOpenError::kNone);
  base::BaseSupervisor sup;
  sim::HunterEmulator emu;
  Pacer pace;
  bool went_standby = false;
  for (std::uint64_t k = 0; k < 3500; ++k) {
    // Frames 1000..1700: the host's transmitter is cut (0x111 no longer reaches the base).
    host.drop_tx = k >= 1000 && k < 1700;
    host.poll();
    core::FixedVector<core::CanFrame, base::BaseSupervisor::kMaxTxPerStep> sup_tx;
    sup.step(host.rx, host.n_rx, 0.1, 0.0, sup_tx);
    host.send_all(sup_tx, false);
    robot.poll();
    core::FixedVector<core::CanFrame, sim::HunterEmulator::kMaxTxPerStep> emu_tx;
    emu.step(robot.rx, robot.n_rx, emu_tx);
    robot.send_all(emu_tx, false);
    if (k == 999) {
      ASSERT_EQ(sup.status().state, base::BaseState::kRunning);
    }
    if (emu.control_mode() == base::kModeStandby && k > 1000) went_standby = true;
    pace.wait();
  }
  EXPECT_TRUE(went_standby);  // 500 ms without 0x111
  EXPECT_GE(sup.status().standby_recoveries, 1u);
  EXPECT_EQ(sup.status().state, base::BaseState::kRunning);
  EXPECT_EQ(emu.control_mode(), base::kModeCan);
  EXPECT_NEAR(emu.speed_mps(), 0.1, 1e-3);
}

TEST_F(HunterOverVcan, SupervisorDrivesTheHunterEmuCliProcess) {
  const std::string cli = test::sibling_bin("harmoni");
  if (cli.empty()) GTEST_SKIP() << "no harmoni CLI next to the test binary";
  Side host(ids_of(base::Direction::kBaseToHost));
  ASSERT_EQ(host.bus.open(), CanOpenError::kNone);
  const std::string out = test::scratch_dir() + "/hunter_emu.out";
  test::Child emu_proc({cli, "hunter-emu", "--can", test::can_iface(), "--seconds", "4"}, out);
  ASSERT_TRUE(emu_proc.started());
  // Two processes at 1 kHz in a one-CPU guest on a shared machine can starve each other for
  // 100 ms; this test is about the CLI speaking the protocol, so the supervisor's silence
  // timeouts (tested in process above and in tests/base) are relaxed here.
  base::BaseSupervisorConfig cfg;
  cfg.feedback_timeout_frames = 2000;
  cfg.state_timeout_frames = 3000;
  base::BaseSupervisor sup(cfg);
  Pacer pace;
  for (std::uint64_t k = 0; k < 2500; ++k) {
    host.poll();
    core::FixedVector<core::CanFrame, base::BaseSupervisor::kMaxTxPerStep> sup_tx;
    sup.step(host.rx, host.n_rx, 0.2, 0.0, sup_tx);
    host.send_all(sup_tx, false);
    pace.wait();
  }
  EXPECT_EQ(sup.status().state, base::BaseState::kRunning)
      << base::base_state_name(sup.status().state) << "\n"
      << test::read_file(out);
  EXPECT_NEAR(sup.status().motion.v_mps, 0.2, 1e-3);
  EXPECT_EQ(sup.status().system.control_mode, base::kModeCan);
  // Silence after 2.5 s: the emulator drops to standby on its own, then exits at 4 s.
  EXPECT_EQ(emu_proc.wait_exit(20000), 0) << test::read_file(out);
  const std::string report = test::read_file(out);
  std::printf("%s", report.c_str());
  EXPECT_NE(report.find("mode standby"), std::string::npos) << report;
}

}  // namespace
}  // namespace harmoni
