// The X4 driver against the emulator over a real pseudo-terminal: the start sequence (info,
// health and its A5 92 fallback, a health error refused), whole revolutions binned the right way
// round, each injected fault and its counter, stale after a motor stall, and a reopen after the
// device goes away and comes back, said once.
#include "hal/ydlidar/ydlidar_driver.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hal/target/lidar_sensors.hpp"
#include "hal/ydlidar/ydlidar_emulator.hpp"

namespace harmoni::hal::ydlidar {
namespace {

// A room that is not symmetric: the range grows with the clockwise angle.
double shape(double cw_deg) { return 1.0 + cw_deg / 360.0; }

struct Said {
  std::mutex mu;
  std::vector<std::string> lines;
  void add(const std::string& s) {
    std::lock_guard<std::mutex> lk(mu);
    lines.push_back(s);
  }
  int count(const std::string& part) {
    std::lock_guard<std::mutex> lk(mu);
    int n = 0;
    for (const auto& l : lines) n += l.find(part) != std::string::npos ? 1 : 0;
    return n;
  }
};

}  // namespace

template <typename Cond>
bool eventually(Cond c, double seconds = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (c()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return c();
}

namespace {

struct Rig {
  Said said;
  Emulator emu;
  std::unique_ptr<Driver> drv;
  explicit Rig(EmulatorConfig ec = {}, const std::string& link = {})
      : emu([&] {
          if (!ec.range_m) ec.range_m = shape;
          ec.link_path = link;
          return ec;
        }()) {}
  std::string start() {
    if (std::string e = emu.start(); !e.empty()) return e;
    DriverConfig dc;
    dc.path = emu.path();
    dc.say = [this](const std::string& s) { said.add(s); };
    drv = std::make_unique<Driver>(dc);
    return drv->start();
  }
  bool scan(app::LidarScan& s) {
    return eventually([&] { return drv->take(Driver::now_ns(), s); });
  }
};

TEST(YdlidarDriver, StartsWithInfoAndHealthAndDeliversWholeRevolutions) {
  Rig r;
  ASSERT_EQ(r.start(), "");
  app::LidarScan s;
  ASSERT_TRUE(r.scan(s));
  const EmulatorCounters ec = r.emu.counters();
  EXPECT_EQ(ec.info, 1u);
  EXPECT_EQ(ec.health, 1u);
  EXPECT_EQ(ec.starts, 1u);
  EXPECT_GE(ec.stops, 1u);  // stop first, as the vendor asks
  const std::string line = r.drv->device_line();
  EXPECT_NE(line.find("X4 (model 6, firmware 1.5, hardware 1)"), std::string::npos) << line;
  EXPECT_NE(line.find("health ok"), std::string::npos) << line;
  EXPECT_NE(line.find("no DTR line"), std::string::npos) << line;  // a pty has no modem lines
  // Beam b is b degrees counter-clockwise, i.e. 360 - b clockwise: the angle correction undid
  // the emulator's distance-dependent shift.
  int filled = 0;
  for (std::size_t b = 5; b < 355; ++b) {
    if (s.range_m[b] == 0.0f) continue;
    ++filled;
    EXPECT_NEAR(s.range_m[b], shape(360.0 - static_cast<double>(b)), 0.006) << b;
  }
  EXPECT_GT(filled, 330);
  const DriverCounters c = r.drv->counters();
  EXPECT_TRUE(c.connected);
  EXPECT_EQ(c.bad_checks, 0u);
  EXPECT_EQ(c.reopens, 0u);
  // The next take without a new revolution gives nothing.
  EXPECT_FALSE(r.drv->take(Driver::now_ns(), s));
}

TEST(YdlidarDriver, HealthFallsBackToA592) {
  EmulatorConfig ec;
  ec.answer_health_91 = false;
  Rig r(ec);
  ASSERT_EQ(r.start(), "");
  EXPECT_EQ(r.emu.counters().health, 1u);
  EXPECT_NE(r.drv->device_line().find("health ok"), std::string::npos);
}

TEST(YdlidarDriver, HealthErrorRefusesToStart) {
  EmulatorConfig ec;
  ec.health_status = 2;
  Rig r(ec);
  const std::string e = r.start();
  EXPECT_NE(e.find("health reports an error (status 2, code 0x0002)"), std::string::npos) << e;
  EXPECT_EQ(r.emu.counters().starts, 0u);
}

TEST(YdlidarDriver, MissingDeviceAndNonTerminalAreClearErrors) {
  DriverConfig dc;
  dc.path = "/nonexistent/ttyUSB9";
  EXPECT_EQ(Driver(dc).start(), "cannot open '/nonexistent/ttyUSB9': No such file or directory");
  dc.path = "/dev/null";
  const std::string e = Driver(dc).start();
  EXPECT_NE(e.find("'/dev/null': TCGETS2 failed"), std::string::npos) << e;
}

TEST(YdlidarDriver, BadChecksAreDroppedAndCounted) {
  Rig r;
  ASSERT_EQ(r.start(), "");
  app::LidarScan s;
  ASSERT_TRUE(r.scan(s));
  r.emu.inject_bad_checks(5);
  ASSERT_TRUE(eventually([&] { return r.drv->counters().bad_checks == 5; }));
  const std::uint64_t revs = r.drv->counters().revolutions;
  ASSERT_TRUE(eventually([&] { return r.drv->counters().revolutions >= revs + 2; }));
  EXPECT_EQ(r.drv->counters().bad_checks, 5u);
}

TEST(YdlidarDriver, TruncatedPacketsAndNoiseResynchronise) {
  Rig r;
  ASSERT_EQ(r.start(), "");
  app::LidarScan s;
  ASSERT_TRUE(r.scan(s));
  const DriverCounters before = r.drv->counters();
  // Three packets in a row cut short: each fails its check code (it swallowed the next one's
  // bytes) and is dropped whole; the stream lost sync once and found it again.
  r.emu.inject_truncated(3);
  ASSERT_TRUE(eventually([&] { return r.drv->counters().bad_checks >= before.bad_checks + 3; }))
      << r.drv->status_line();
  const DriverCounters mid = r.drv->counters();
  EXPECT_EQ(mid.resyncs, before.resyncs + 1);
  EXPECT_GE(mid.dropped_bytes, before.dropped_bytes + 3 * 6);
  r.emu.inject_noise(200);
  ASSERT_TRUE(
      eventually([&] { return r.drv->counters().dropped_bytes >= mid.dropped_bytes + 200; }));
  EXPECT_GE(r.drv->counters().resyncs, mid.resyncs + 1);
  const std::uint64_t revs = r.drv->counters().revolutions;
  ASSERT_TRUE(eventually([&] { return r.drv->counters().revolutions >= revs + 2; }));
  ASSERT_TRUE(r.scan(s));
  EXPECT_NEAR(s.range_m[90], shape(270.0), 0.006);
}

TEST(YdlidarDriver, AStalledMotorMakesTheScanStaleThenItRecovers) {
  Rig r;
  ASSERT_EQ(r.start(), "");
  app::LidarScan s;
  ASSERT_TRUE(r.scan(s));
  EXPECT_FALSE(r.drv->counters().stale);
  r.emu.stall(1500);
  ASSERT_TRUE(eventually([&] { return r.drv->counters().stale; }));
  EXPECT_EQ(r.drv->counters().stale_events, 1u);
  EXPECT_EQ(r.said.count("for 500 ms: the scan is stale"), 1);
  EXPECT_NE(r.drv->status_line().find("connected, stale"), std::string::npos);
  // While stale, nothing reaches the executive.
  EXPECT_FALSE(r.drv->take(Driver::now_ns(), s));
  ASSERT_TRUE(eventually([&] { return !r.drv->counters().stale; }));
  ASSERT_TRUE(r.scan(s));
  EXPECT_EQ(r.drv->counters().stale_events, 1u);
  EXPECT_EQ(r.said.count("revolutions again"), 1);
}

TEST(YdlidarDriver, OldRevolutionIsNotHandedOver) {
  Rig r;
  ASSERT_EQ(r.start(), "");
  app::LidarScan s;
  std::uint64_t cap = 0;
  ASSERT_TRUE(eventually([&] { return r.drv->take(Driver::now_ns(), s, &cap); }));
  EXPECT_GT(cap, 0u);
  ASSERT_TRUE(eventually([&] { return r.drv->counters().revolutions >= 3; }));
  // Asked as if 600 ms had passed since it was captured, the newest revolution is too old.
  EXPECT_FALSE(r.drv->take(Driver::now_ns() + 600'000'000u, s));
}

TEST(YdlidarDriver, UnpluggedDeviceIsReopenedOnceItIsBackAndSaidOnce) {
  char dir[] = "/tmp/harmoni-ydlidar-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string link = std::string(dir) + "/ttyLIDAR";
  Rig r({}, link);
  ASSERT_EQ(r.start(), "");
  app::LidarScan s;
  ASSERT_TRUE(r.scan(s));
  r.emu.unplug();
  ASSERT_TRUE(eventually([&] { return !r.drv->counters().connected; }));
  // Several reopen periods go by with the device away: said once, not every second.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  EXPECT_EQ(r.said.count("lost"), 1);
  EXPECT_EQ(r.said.count("reopening once a second"), 1);
  EXPECT_NE(r.drv->status_line().find("not connected"), std::string::npos);
  EXPECT_NE(r.drv->device_line().find("cannot open '" + link + "'"), std::string::npos)
      << r.drv->device_line();
  EXPECT_LT(r.drv->status_line().size(), 200u);
  EXPECT_LT(r.drv->device_line().size(), 200u);
  EXPECT_EQ(r.drv->counters().reopens, 0u);
  ASSERT_EQ(r.emu.replug(), "");
  ASSERT_TRUE(eventually([&] { return r.drv->counters().reopens == 1; }));
  EXPECT_EQ(r.said.count("reopened"), 1);
  ASSERT_TRUE(r.scan(s));
  EXPECT_EQ(r.emu.counters().starts, 2u);
  r.drv->stop();
  r.emu.stop();
  ::rmdir(dir);
}

}  // namespace
}  // namespace harmoni::hal::ydlidar

namespace harmoni::hal {
namespace {

TEST(LidarSensors, TheRobotsSensorSourceDeliversTheDriversScans) {
  ydlidar::EmulatorConfig ec;
  ec.range_m = [](double) { return 2.0; };
  ydlidar::Emulator emu(ec);
  ASSERT_EQ(emu.start(), "");
  LidarSensors s(emu.path(), app::BasePose{1.0, 2.0, 0.5}, nullptr);
  ASSERT_EQ(s.open(), "");
  app::CycleInput in;
  s.read(0, in);
  EXPECT_TRUE(in.has_base_pose);  // the start pose, once
  EXPECT_EQ(in.base_pose.x_m, 1.0);
  std::uint64_t frame = 1;
  ASSERT_TRUE(ydlidar::eventually([&] {
    in = app::CycleInput{};
    s.read(frame++, in);
    EXPECT_FALSE(in.has_base_pose);
    return in.has_scan;
  }));
  EXPECT_NEAR(in.scan.range_m[180], 2.0, 0.006);
  const std::vector<std::string> lines = s.status_lines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1].rfind("lidar: '" + emu.path() + "' scanning; revolutions ", 0), 0u)
      << lines[1];
  EXPECT_EQ(lines[2].rfind("lidar device: X4 (model 6", 0), 0u) << lines[2];
}

// A marker feed standing in for the camera: one detection per give().
class FakeFeed : public MarkerFeed {
 public:
  std::string open() override { return open_error; }
  bool take(app::MarkerDetection& out) override {
    if (!pending) return false;
    pending = false;
    out = next;
    return true;
  }
  std::string describe() const override { return "camera: fake"; }
  std::vector<std::string> status_lines() const override { return {"camera: fake", "counters"}; }
  std::string open_error;
  bool pending = false;
  app::MarkerDetection next;
};

TEST(LidarSensors, AMarkerFromTheCameraFeedReachesTheCycleInputOnce) {
  ydlidar::EmulatorConfig ec;
  ec.range_m = [](double) { return 2.0; };
  ydlidar::Emulator emu(ec);
  ASSERT_EQ(emu.start(), "");
  auto feed = std::make_unique<FakeFeed>();
  FakeFeed* f = feed.get();
  LidarSensors s(emu.path(), app::BasePose{}, nullptr, std::move(feed));
  ASSERT_EQ(s.open(), "");
  app::CycleInput in;
  s.read(1, in);
  EXPECT_FALSE(in.has_marker);
  f->next = app::MarkerDetection{7, 0.1, -0.05, 0.6};
  f->pending = true;
  in = app::CycleInput{};
  s.read(2, in);
  ASSERT_TRUE(in.has_marker);
  EXPECT_EQ(in.marker.marker_id, 7u);
  EXPECT_EQ(in.marker.z_m, 0.6);
  in = app::CycleInput{};
  s.read(3, in);
  EXPECT_FALSE(in.has_marker);  // nothing new
  const std::vector<std::string> lines = s.status_lines();
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[4], "counters");
}

TEST(LidarSensors, WithoutACameraItSaysSo) {
  // harmoni-fw --robot passes no camera only when built without vision.
  LidarSensors s("/dev/ttyUSB-nonexistent", app::BasePose{}, nullptr);
  EXPECT_NE(s.describe().find("; no camera: built without vision;"), std::string::npos)
      << s.describe();
}

TEST(LidarSensors, ACameraThatCannotOpenRefusesTheStart) {
  ydlidar::EmulatorConfig ec;
  ec.range_m = [](double) { return 2.0; };
  ydlidar::Emulator emu(ec);
  ASSERT_EQ(emu.start(), "");
  auto feed = std::make_unique<FakeFeed>();
  feed->open_error = "camera: /dev/video0: No such file or directory (is the camera plugged in?)";
  LidarSensors s(emu.path(), app::BasePose{}, nullptr, std::move(feed));
  EXPECT_EQ(s.open(), "camera: /dev/video0: No such file or directory (is the camera plugged in?)");
  EXPECT_FALSE(s.driver().counters().connected);  // the lidar stopped again
}

TEST(LidarSensors, AMissingLidarIsAClearErrorAtStart) {
  LidarSensors s("/dev/ttyUSB-nonexistent", app::BasePose{}, nullptr);
  EXPECT_EQ(s.open(), "lidar: cannot open '/dev/ttyUSB-nonexistent': No such file or directory");
}

}  // namespace
}  // namespace harmoni::hal
