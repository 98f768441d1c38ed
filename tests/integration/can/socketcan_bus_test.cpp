// hal::SocketCanBus against the kernel's CAN stack on vcan0 (run in the UML guest).
#include "hal/socketcan/socketcan_bus.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "tests/integration/can/can_test_util.hpp"

namespace harmoni {
namespace {

using hal::CanBusState;
using hal::CanOpenError;
using hal::SocketCanBus;
using test::frame;
using test::receive_n;
using test::sh;

// Ids the emulator side listens to (host → base), for the second bus instance.
const std::vector<std::uint32_t> kHostToBaseIds(base::kHostToBaseIds.begin(),
                                                base::kHostToBaseIds.end());

hal::SocketCanOptions fast_reopen() {
  hal::SocketCanOptions o;
  o.reopen_backoff_min = 2;
  o.reopen_backoff_max = 32;
  return o;
}

class SocketCanTest : public ::testing::Test {
 protected:
  // Every test starts with the interface present, up and without a qdisc (one shell: process
  // start-up is slow in the guest).
  void SetUp() override {
    const std::string i = test::can_iface();
    ASSERT_EQ(
        sh("ip link show " + i + " >/dev/null 2>&1 || ip link add dev " + i +
           " type vcan; tc qdisc del dev " + i + " root >/dev/null 2>&1; ip link set " + i + " up"),
        0);
  }
};

TEST_F(SocketCanTest, OpenReportsClearErrors) {
  SocketCanBus missing("nosuchcan7", test::hunter_ids());
  EXPECT_EQ(missing.open(), CanOpenError::kNoSuchDevice);
  EXPECT_NE(std::string(missing.last_error()).find("nosuchcan7"), std::string::npos)
      << missing.last_error();
  EXPECT_EQ(missing.state(), CanBusState::kClosed);
  EXPECT_FALSE(missing.send(frame(0x111, {0})));

  sh("ip link set lo up");
  SocketCanBus not_can("lo", test::hunter_ids());
  EXPECT_EQ(not_can.open(), CanOpenError::kNotCan) << not_can.last_error();

  SocketCanBus too_long("an_interface_name_far_too_long", test::hunter_ids());
  EXPECT_EQ(too_long.open(), CanOpenError::kBadName);

  SocketCanBus ok(test::can_iface(), test::hunter_ids());
  EXPECT_EQ(ok.open(), CanOpenError::kNone) << ok.last_error();
  EXPECT_EQ(ok.state(), CanBusState::kErrorActive);
  EXPECT_GE(ok.fd(), 0);
}

TEST_F(SocketCanTest, TwoInstancesSendAndReceive) {
  SocketCanBus host(test::can_iface(), test::hunter_ids());
  SocketCanBus base(test::can_iface(), kHostToBaseIds);
  ASSERT_EQ(host.open(), CanOpenError::kNone) << host.last_error();
  ASSERT_EQ(base.open(), CanOpenError::kNone) << base.last_error();

  const auto cmd = frame(0x111, {0x00, 0x96, 0, 0, 0, 0, 0xFF, 0x38});
  ASSERT_TRUE(host.send(cmd));
  const auto at_base = receive_n(base, 1, 1000);
  ASSERT_EQ(at_base.size(), 1u);
  EXPECT_EQ(at_base[0].id, 0x111u);
  EXPECT_EQ(at_base[0].dlc, 8);
  EXPECT_EQ(at_base[0].flags, 0);
  EXPECT_EQ(std::memcmp(at_base[0].data, cmd.data, 8), 0);

  // Feedback the other way, several ids and lengths, order preserved.
  const std::vector<core::CanFrame> fb = {
      frame(0x221, {0x00, 0x96, 0, 0, 0, 0, 0x00, 0xC8}),
      frame(0x211, {0x00, 0x01, 0x01, 0x0E, 0x00, 0x00, 0x00, 0x07}),
      frame(0x261, {0x12, 0x34}),
      frame(0x43A, {}),
  };
  for (const auto& f : fb) ASSERT_TRUE(base.send(f));
  const auto at_host = receive_n(host, fb.size(), 1000);
  ASSERT_EQ(at_host.size(), fb.size());
  for (std::size_t i = 0; i < fb.size(); ++i) {
    EXPECT_EQ(at_host[i].id, fb[i].id);
    EXPECT_EQ(at_host[i].dlc, fb[i].dlc);
    EXPECT_EQ(std::memcmp(at_host[i].data, fb[i].data, fb[i].dlc), 0);
  }
  // Loopback reaches the other socket, not the sender itself.
  core::CanFrame extra[4];
  EXPECT_EQ(host.receive(extra, 4), 0u);
  EXPECT_EQ(host.stats().tx, 1u);
  EXPECT_EQ(host.stats().rx, fb.size());
  EXPECT_EQ(base.stats().tx, fb.size());
  EXPECT_EQ(base.stats().rx, 1u);
  EXPECT_EQ(host.stats().tx_backpressure, 0u);
}

TEST_F(SocketCanTest, FilterPassesOnlyHunterStandardDataFrames) {
  SocketCanBus host(test::can_iface(), test::hunter_ids());
  SocketCanBus other(test::can_iface(), {});
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_EQ(other.open(), CanOpenError::kNone);
  // Not for the host: an unknown id, a host→base id, the same id as extended, a remote frame.
  ASSERT_TRUE(other.send(frame(0x123, {1, 2, 3})));
  ASSERT_TRUE(other.send(frame(0x111, {0, 0, 0, 0, 0, 0, 0, 0})));
  ASSERT_TRUE(other.send(frame(0x221, {9, 9}, core::kCanExtended)));
  ASSERT_TRUE(other.send(frame(0x221, {}, core::kCanRemote)));
  // Then every Hunter feedback id once.
  const std::vector<std::uint32_t> ids = test::hunter_ids();
  for (const std::uint32_t id : ids) {
    ASSERT_TRUE(other.send(frame(id, {static_cast<std::uint8_t>(id & 0xFF)})));
  }
  const auto got = receive_n(host, ids.size() + 1, 500);
  ASSERT_EQ(got.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(got[i].id, ids[i]);
    EXPECT_EQ(got[i].flags, 0);
    EXPECT_EQ(got[i].data[0], ids[i] & 0xFF);
  }
}

TEST_F(SocketCanTest, ExtendedAndRemoteFramesRoundTripWithoutFilter) {
  SocketCanBus a(test::can_iface(), {});
  SocketCanBus b(test::can_iface(), {});
  ASSERT_EQ(a.open(), CanOpenError::kNone);
  ASSERT_EQ(b.open(), CanOpenError::kNone);
  ASSERT_TRUE(a.send(frame(0x1ABCDE12, {0xDE, 0xAD}, core::kCanExtended)));
  ASSERT_TRUE(a.send(frame(0x7FF, {}, core::kCanRemote)));
  EXPECT_FALSE(a.send(frame(0x800, {1})));  // not an 11-bit id
  core::CanFrame nine = frame(0x100, {});
  nine.dlc = 9;
  EXPECT_FALSE(a.send(nine));
  EXPECT_EQ(a.stats().tx_invalid, 2u);
  const auto got = receive_n(b, 2, 500);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].id, 0x1ABCDE12u);
  EXPECT_EQ(got[0].flags, core::kCanExtended);
  EXPECT_EQ(got[0].data[1], 0xAD);
  EXPECT_EQ(got[1].id, 0x7FFu);
  EXPECT_EQ(got[1].flags, core::kCanRemote);
}

TEST_F(SocketCanTest, CansendFrameIsReceivedAndDecoded) {
  SocketCanBus host(test::can_iface(), test::hunter_ids());
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_EQ(sh("cansend " + test::can_iface() + " 221#0096000000000000"), 0);
  ASSERT_EQ(sh("cansend " + test::can_iface() + " 221#FF6A00000000FF38"), 0);
  const auto got = receive_n(host, 2, 1000);
  ASSERT_EQ(got.size(), 2u);
  // 0x221 motion state: int16 BE speed in mm/s, bytes 6-7 inner wheel angle in mrad.
  auto be16 = [](const std::uint8_t* p) {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[0] << 8) | p[1]));
  };
  EXPECT_EQ(got[0].id, 0x221u);
  EXPECT_EQ(got[0].dlc, 8);
  EXPECT_EQ(be16(got[0].data), 150);  // 0.15 m/s
  EXPECT_EQ(be16(got[0].data + 6), 0);
  EXPECT_EQ(be16(got[1].data), -150);
  EXPECT_EQ(be16(got[1].data + 6), -200);  // -0.2 rad
}

TEST_F(SocketCanTest, CandumpSeesDriverFramesWithTheRightBytes) {
  SocketCanBus host(test::can_iface(), test::hunter_ids());
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  const std::string log = test::scratch_dir() + "/candump_driver.log";
  std::unique_ptr<test::Child> dump;
  ASSERT_TRUE(test::start_candump(dump, log, host, "", 0x7F0)) << test::read_file(log);

  const std::vector<core::CanFrame> sent = {
      frame(0x111, {0x00, 0x96, 0, 0, 0, 0, 0x00, 0x00}),
      frame(0x111, {0x00, 0x00, 0, 0, 0, 0, 0x00, 0xC8}),
      frame(0x111, {0xFF, 0x6A, 0, 0, 0, 0, 0xFF, 0x38}),
      frame(0x421, {0x01, 0, 0, 0, 0, 0, 0, 0}),
      frame(0x131, {0x00, 0, 0, 0, 0, 0, 0, 0}),
  };
  for (const auto& f : sent) ASSERT_TRUE(host.send(f));
  std::vector<std::string> seen;
  test::wait_until(
      [&] {
        seen.clear();
        for (const auto& fr : test::candump_frames(test::read_file(log))) {
          if (fr.rfind("7F0#", 0) != 0) seen.push_back(fr);
        }
        return seen.size() >= sent.size();
      },
      3000);
  dump->stop();
  ASSERT_EQ(seen.size(), sent.size()) << test::read_file(log);
  EXPECT_EQ(seen[0], "111#0096000000000000");
  EXPECT_EQ(seen[1], "111#00000000000000C8");
  EXPECT_EQ(seen[2], "111#FF6A00000000FF38");
  EXPECT_EQ(seen[3], "421#0100000000000000");
  EXPECT_EQ(seen[4], "131#0000000000000000");
}

TEST_F(SocketCanTest, RecoversAfterInterfaceDownAndUp) {
  const std::string i = test::can_iface();
  SocketCanBus host(i, test::hunter_ids(), fast_reopen());
  SocketCanBus base(i, kHostToBaseIds, fast_reopen());
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_EQ(base.open(), CanOpenError::kNone);
  ASSERT_TRUE(base.send(frame(0x221, {1})));
  ASSERT_EQ(receive_n(host, 1, 500).size(), 1u);

  ASSERT_EQ(sh("ip link set " + i + " down"), 0);
  // The receiver learns it from the socket error, the sender from ENETDOWN on write.
  core::CanFrame buf[4];
  EXPECT_EQ(host.receive(buf, 4), 0u);
  EXPECT_EQ(host.state(), CanBusState::kLinkDown);
  EXPECT_FALSE(base.send(frame(0x221, {2})));
  EXPECT_EQ(base.state(), CanBusState::kLinkDown);
  EXPECT_EQ(host.stats().link_down, 1u);
  EXPECT_EQ(base.stats().link_down, 1u);
  // While down, calls drive reopen attempts that fail; nothing is fatal.
  for (int k = 0; k < 200; ++k) {
    host.receive(buf, 4);
    base.send(frame(0x221, {3}));
  }
  EXPECT_EQ(host.state(), CanBusState::kLinkDown);
  EXPECT_EQ(base.state(), CanBusState::kLinkDown);
  EXPECT_GT(host.stats().reopen_attempts, 0u);
  EXPECT_EQ(host.stats().reopens, 0u);
  EXPECT_GT(base.stats().tx_link_down, 0u);
  // Backoff is counted in calls: with min 2, max 32, 200 calls give few attempts.
  EXPECT_LT(host.stats().reopen_attempts, 20u);

  ASSERT_EQ(sh("ip link set " + i + " up"), 0);
  ASSERT_TRUE(test::wait_until(
      [&] {
        host.receive(buf, 4);
        base.service();
        return host.state() == CanBusState::kErrorActive &&
               base.state() == CanBusState::kErrorActive;
      },
      2000));
  EXPECT_EQ(host.stats().reopens, 1u);
  EXPECT_EQ(base.stats().reopens, 1u);
  ASSERT_TRUE(base.send(frame(0x221, {0x42})));
  const auto got = receive_n(host, 1, 500);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data[0], 0x42);
}

TEST_F(SocketCanTest, RecoversAfterInterfaceIsDeletedAndRecreated) {
  const std::string i = test::can_iface();
  SocketCanBus host(i, test::hunter_ids(), fast_reopen());
  SocketCanBus base(i, kHostToBaseIds, fast_reopen());
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_EQ(base.open(), CanOpenError::kNone);
  const unsigned old_index = if_nametoindex(i.c_str());

  ASSERT_EQ(sh("ip link del dev " + i), 0);
  core::CanFrame buf[4];
  EXPECT_EQ(host.receive(buf, 4), 0u);
  EXPECT_FALSE(base.send(frame(0x221, {2})));
  EXPECT_EQ(host.state(), CanBusState::kLinkDown);
  EXPECT_EQ(base.state(), CanBusState::kLinkDown);
  for (int k = 0; k < 100; ++k) {
    host.receive(buf, 4);
    base.service();
  }
  // Re-created: a new interface index, so the driver must look the name up again. Another
  // interface created in between makes sure the index really changes.
  ASSERT_EQ(sh("ip link add dev harmonihold type vcan"), 0);
  ASSERT_EQ(sh("ip link add dev " + i + " type vcan && ip link set " + i + " up"), 0);
  sh("ip link del dev harmonihold");
  EXPECT_NE(if_nametoindex(i.c_str()), old_index);
  ASSERT_TRUE(test::wait_until(
      [&] {
        host.receive(buf, 4);
        base.service();
        return host.state() == CanBusState::kErrorActive &&
               base.state() == CanBusState::kErrorActive;
      },
      2000));
  ASSERT_TRUE(base.send(frame(0x211, {0x07})));
  const auto got = receive_n(host, 1, 500);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x211u);
}

TEST_F(SocketCanTest, OpenOnADownInterfaceWaitsForItToComeUp) {
  const std::string i = test::can_iface();
  ASSERT_EQ(sh("ip link set " + i + " down"), 0);
  SocketCanBus host(i, test::hunter_ids(), fast_reopen());
  EXPECT_EQ(host.open(), CanOpenError::kNone) << host.last_error();
  EXPECT_EQ(host.state(), CanBusState::kLinkDown);
  EXPECT_FALSE(host.send(frame(0x111, {0})));
  ASSERT_EQ(sh("ip link set " + i + " up"), 0);
  ASSERT_TRUE(test::wait_until(
      [&] {
        host.service();
        return host.state() == CanBusState::kErrorActive;
      },
      1000));
  EXPECT_TRUE(host.send(frame(0x111, {0})));
}

// vcan with echo=1 (run_in_uml.sh loads it so) behaves like a real controller driver
// (IFF_ECHO): other local sockets get a frame only when the "wire" transmits it. With echo=0
// af_can loops a copy back at once and only the wire copy waits in the qdisc.
bool vcan_echoes() {
  return test::read_file("/sys/module/vcan/parameters/echo").rfind("Y", 0) == 0;
}

// vcan never pushes back by itself (the driver takes every frame at once), so the tests hold
// frames in a plug qdisc, the way a controller that gets no ACK fills its queue.
TEST_F(SocketCanTest, FullDeviceQueueIsEnobufsBackPressureNotFatal) {
  const std::string i = test::can_iface();
  SocketCanBus host(i, test::hunter_ids());
  SocketCanBus base(i, kHostToBaseIds);
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_EQ(base.open(), CanOpenError::kNone);
  // A plugged queue of 160 bytes: 10 classic CAN skbs (16 bytes each), then drops.
  ASSERT_EQ(sh("tc qdisc add dev " + i + " root plug limit 160"), 0);
  ASSERT_EQ(sh("tc qdisc change dev " + i + " root plug block"), 0);
  int accepted = 0;
  const int kSends = 50;
  for (int k = 0; k < kSends; ++k) {
    if (host.send(frame(0x111, {static_cast<std::uint8_t>(k)}))) ++accepted;
  }
  const auto& s = host.stats();
  EXPECT_EQ(accepted, 10);
  EXPECT_EQ(s.tx, 10u);
  EXPECT_EQ(s.tx_backpressure, static_cast<std::uint64_t>(kSends - accepted));
  EXPECT_EQ(s.tx_enobufs, s.tx_backpressure);
  EXPECT_EQ(s.tx_eagain, 0u);
  EXPECT_EQ(s.tx_errors, 0u);
  EXPECT_EQ(host.state(), CanBusState::kErrorActive);  // back-pressure is not a link fault

  const bool echo = vcan_echoes();
  std::printf("  vcan echo=%s\n", echo ? "1" : "0");
  if (echo) {
    core::CanFrame buf[64];
    EXPECT_EQ(base.receive(buf, 64), 0u);  // still in the plugged queue
  }
  ASSERT_EQ(sh("tc qdisc change dev " + i + " root plug release_indefinite"), 0);
  // Exactly the accepted frames arrive, in order; the refused ones are gone.
  const auto queued = receive_n(base, 11, 300);
  ASSERT_EQ(queued.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(queued[static_cast<std::size_t>(k)].data[0], k);
  EXPECT_TRUE(host.send(frame(0x111, {0x99})));
  const auto after = receive_n(base, 1, 1000);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].data[0], 0x99);
}

TEST_F(SocketCanTest, FullSocketSendBufferIsEagainBackPressure) {
  const std::string i = test::can_iface();
  hal::SocketCanOptions small;
  small.sndbuf_bytes = 1;  // the kernel raises this to its minimum: a handful of skbs
  SocketCanBus host(i, test::hunter_ids(), small);
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_EQ(sh("tc qdisc add dev " + i + " root plug limit 1000000"), 0);
  ASSERT_EQ(sh("tc qdisc change dev " + i + " root plug block"), 0);
  int accepted = 0;
  const int kSends = 200;
  for (int k = 0; k < kSends; ++k) {
    if (host.send(frame(0x111, {static_cast<std::uint8_t>(k)}))) ++accepted;
  }
  const auto& s = host.stats();
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, kSends);
  EXPECT_EQ(s.tx, static_cast<std::uint64_t>(accepted));
  EXPECT_EQ(s.tx_eagain, static_cast<std::uint64_t>(kSends - accepted));
  EXPECT_EQ(s.tx_backpressure, s.tx_eagain);
  EXPECT_EQ(s.tx_enobufs, 0u);
  EXPECT_EQ(host.state(), CanBusState::kErrorActive);
  std::printf("  socket send buffer held %d frames before EAGAIN\n", accepted);
  ASSERT_EQ(sh("tc qdisc change dev " + i + " root plug release_indefinite"), 0);
  EXPECT_TRUE(test::wait_until([&] { return host.send(frame(0x111, {1})); }, 1000));
}

TEST_F(SocketCanTest, ReceiveQueueOverflowIsCountedAsRxDropped) {
  const std::string i = test::can_iface();
  hal::SocketCanOptions small;
  small.rcvbuf_bytes = 1;  // the kernel minimum
  SocketCanBus host(i, test::hunter_ids(), small);
  SocketCanBus base(i, kHostToBaseIds);
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_EQ(base.open(), CanOpenError::kNone);
  const int kSends = 300;
  for (int k = 0; k < kSends; ++k) ASSERT_TRUE(base.send(frame(0x221, {1})));
  test::sleep_ms(50);
  const auto got = receive_n(host, kSends, 300);
  const auto& s = host.stats();
  EXPECT_GT(got.size(), 0u);
  EXPECT_LT(got.size(), static_cast<std::size_t>(kSends));
  EXPECT_EQ(s.rx, got.size());
  // SO_RXQ_OVFL stamps each frame with the drop count at its arrival, so a loss becomes
  // visible with the first frame that arrives after it.
  EXPECT_EQ(s.rx_dropped, 0u);
  ASSERT_TRUE(base.send(frame(0x221, {2})));
  const auto next = receive_n(host, 1, 500);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].data[0], 2);
  EXPECT_EQ(s.rx + s.rx_dropped, static_cast<std::uint64_t>(kSends + 1));
  std::printf("  receive queue held %zu of %d frames, %llu counted dropped\n", got.size(), kSends,
              static_cast<unsigned long long>(s.rx_dropped));
}

// Error frames come from the controller driver; vcan has none, so the test writes them into
// the interface as a raw socket can, which delivers them to error-filter subscribers exactly as
// a driver's error frames are delivered.
class ErrorInjector {
 public:
  ErrorInjector() {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(test::can_iface().c_str()));
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~ErrorInjector() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }
  bool inject(std::uint32_t cls, std::uint8_t ctrl = 0, std::uint8_t tec = 0,
              std::uint8_t rec = 0) {
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | cls;
    f.can_dlc = CAN_ERR_DLC;
    f.data[1] = ctrl;
    f.data[6] = tec;
    f.data[7] = rec;
    return ::write(fd_, &f, sizeof(f)) == static_cast<ssize_t>(sizeof(f));
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

TEST_F(SocketCanTest, ErrorFramesDriveBusStateAndCounters) {
  SocketCanBus host(test::can_iface(), test::hunter_ids());
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ErrorInjector err;
  ASSERT_TRUE(err.ok());
  core::CanFrame buf[8];
  auto pump = [&] {
    test::sleep_ms(5);
    return host.receive(buf, 8);
  };

  ASSERT_TRUE(err.inject(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_WARNING, 100, 3));
  EXPECT_EQ(pump(), 0u);  // consumed, never handed to the caller
  EXPECT_EQ(host.state(), CanBusState::kErrorWarning);
  EXPECT_EQ(host.stats().tx_error_counter, 100u);
  EXPECT_EQ(host.stats().rx_error_counter, 3u);

  ASSERT_TRUE(err.inject(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 130, 3));
  ASSERT_TRUE(err.inject(CAN_ERR_ACK));
  EXPECT_EQ(pump(), 0u);
  EXPECT_EQ(host.state(), CanBusState::kErrorPassive);
  EXPECT_EQ(host.stats().error_passive, 1u);
  EXPECT_EQ(host.stats().no_ack, 1u);

  ASSERT_TRUE(err.inject(CAN_ERR_BUSOFF));
  EXPECT_EQ(pump(), 0u);
  EXPECT_EQ(host.state(), CanBusState::kBusOff);
  EXPECT_EQ(host.stats().bus_off, 1u);

  ASSERT_TRUE(err.inject(CAN_ERR_RESTARTED));
  EXPECT_EQ(pump(), 0u);
  EXPECT_EQ(host.state(), CanBusState::kErrorActive);
  EXPECT_EQ(host.stats().restarts, 1u);

  ASSERT_TRUE(err.inject(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE));
  ASSERT_TRUE(err.inject(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  ASSERT_TRUE(err.inject(CAN_ERR_PROT | CAN_ERR_BUSERROR));
  ASSERT_TRUE(err.inject(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
  EXPECT_EQ(pump(), 0u);
  EXPECT_EQ(host.state(), CanBusState::kErrorActive);
  EXPECT_EQ(host.stats().error_passive, 2u);
  EXPECT_EQ(host.stats().bus_errors, 1u);
  EXPECT_EQ(host.stats().controller_overflow, 1u);
  EXPECT_EQ(host.stats().error_frames, 9u);
  EXPECT_EQ(host.stats().rx, 0u);

  // Data frames still flow between error frames.
  SocketCanBus base(test::can_iface(), kHostToBaseIds);
  ASSERT_EQ(base.open(), CanOpenError::kNone);
  ASSERT_TRUE(err.inject(CAN_ERR_BUSOFF));
  ASSERT_TRUE(base.send(frame(0x221, {5})));
  const auto got = receive_n(host, 1, 500);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x221u);
  EXPECT_EQ(host.state(), CanBusState::kBusOff);
  EXPECT_EQ(host.stats().bus_off, 2u);
}

TEST_F(SocketCanTest, StatsTableNamesEveryCounter) {
  SocketCanBus host(test::can_iface(), test::hunter_ids());
  ASSERT_EQ(host.open(), CanOpenError::kNone);
  ASSERT_TRUE(host.send(frame(0x111, {1})));
  ASSERT_EQ(hal::kCanStatFieldCount, sizeof(hal::CanStats) / sizeof(std::uint64_t));
  bool found_tx = false;
  for (std::size_t k = 0; k < hal::kCanStatFieldCount; ++k) {
    const auto& f = hal::kCanStatFields[k];
    if (std::string(f.name) == "tx") {
      found_tx = true;
      EXPECT_EQ(host.stats().*f.member, 1u);
    }
  }
  EXPECT_TRUE(found_tx);
}

}  // namespace
}  // namespace harmoni
