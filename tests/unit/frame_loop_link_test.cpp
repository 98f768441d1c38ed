// The frame loop's wiring of the host link to the world (hal/loop/frame_loop.cpp): the world's
// Devices reach `ctl status` and `ctl recover`, recovery is refused while anything moves or when
// there are no devices, an operator key enters the next frame's input, and the frame's changes
// arrive as events. A fake world and fake devices, a real loop and a real link on loopback.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "firmware/app/controller.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/posix/host_link_client.hpp"
#include "hal/posix/host_link_key.hpp"

namespace harmoni::hal {
namespace {

class FakeDevices : public Devices {
 public:
  std::vector<std::string> status_lines() const override {
    return {"leader: running",
            "follower: stopped: motion aborted by reflex; current_errors: "
            "joint_position_limits_violation"};
  }
  std::string recover() override {
    ++recovers;
    return {};
  }
  std::atomic<int> recovers{0};
};

// Frames at about 1 kHz until stopped; the arms move at `dq` rad/s; records the keys it saw.
class StillOrMovingWorld : public World {
 public:
  explicit StillOrMovingWorld(Devices* devices) : devices_(devices) {}
  bool read(std::uint64_t frame, app::CycleInput& in) override {
    (void)frame;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    const double dq = dq_radps.load();
    for (auto& v : in.lra.dq_radps) v = dq;
    for (auto& v : in.fra.dq_radps) v = dq;
    in.lra.fresh = in.fra.fresh = true;
    const int v_mmps = base_v_mmps.load();
    if (v_mmps != 0) {  // the Hunter's 0x221 motion state: speed big-endian in mm/s, steering 0
      core::CanFrame f;
      f.id = 0x221;
      f.dlc = 8;
      f.data[0] = static_cast<std::uint8_t>((v_mmps >> 8) & 0xFF);
      f.data[1] = static_cast<std::uint8_t>(v_mmps & 0xFF);
      in.can_rx.push_back(f);
    }
    return true;
  }
  void write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
             const app::Controller& ctl) override {
    (void)out;
    (void)ctl;
    if (in.keys != 0) {
      std::lock_guard<std::mutex> g(mu);
      keys.emplace_back(frame, in.keys);
    }
  }
  Devices* devices() override { return devices_; }

  std::atomic<double> dq_radps{0.0};
  std::atomic<int> base_v_mmps{0};
  std::mutex mu;
  std::vector<std::pair<std::uint64_t, std::uint8_t>> keys;

 private:
  Devices* devices_;
};

// Runs the loop with a keyed link on a free loopback port in a thread of its own.
class LinkedLoop {
 public:
  explicit LinkedLoop(World& world) {
    key_path_ = (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) +
                "frame_loop_link_" + std::to_string(::getpid()) + ".key";
    std::ofstream(key_path_) << std::string(64, 'a') << "\n";
    LoopOptions o;
    o.link.link = "127.0.0.1:0";
    o.link.key_path = key_path_;
    o.say = [this](const char* kind, const std::string& line) {
      (void)kind;
      const std::string tag = "host link on 127.0.0.1:";
      if (line.rfind(tag, 0) == 0) port_ = std::stoi(line.substr(tag.size()));
    };
    o.stop = [this] { return stop_.load(); };
    ctl_ = std::make_unique<app::Controller>();
    thread_ = std::thread([this, &world, o] { result_ = run_frames(*ctl_, world, o); });
    for (int i = 0; i < 500 && port_.load() == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_NE(port_.load(), 0) << "the link never started";
    EXPECT_EQ(key_.load(key_path_), "");
    EXPECT_EQ(client.open("127.0.0.1:" + std::to_string(port_.load())), "");
    client.set_key(&key_);
    HelloInfo hi;
    EXPECT_EQ(client.hello(hi), "");
  }
  ~LinkedLoop() {
    stop_ = true;
    thread_.join();
    std::remove(key_path_.c_str());
  }
  // Lets the loop run long enough for a new status snapshot (every 10 frames).
  static void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(100)); }

  HostLinkClient client;

 private:
  std::string key_path_;
  LinkKey key_;
  std::atomic<int> port_{0};
  std::atomic<bool> stop_{false};
  std::unique_ptr<app::Controller> ctl_;
  LoopResult result_;
  std::thread thread_;
};

std::vector<std::string> device_lines(HostLinkClient& c) {
  std::vector<StatusEntry> st;
  EXPECT_EQ(c.status(st), "");
  std::vector<std::string> lines;
  for (const auto& s : st) {
    if (s.name == "device") lines.push_back(s.text);
  }
  return lines;
}

TEST(FrameLoopLink, StatusCarriesTheDevicesLinesAndRecoverWaitsUntilEverythingIsStill) {
#if defined(HARMONI_UNDER_QEMU_USER)
  GTEST_SKIP() << "qemu-user 7.2 hangs when an aarch64 guest creates a thread";
#endif
  FakeDevices dev;
  StillOrMovingWorld w(&dev);
  w.dq_radps = 0.2;  // the arms move
  LinkedLoop loop(w);
  LinkedLoop::settle();
  EXPECT_EQ(device_lines(loop.client), dev.status_lines());
  std::string msg;
  const std::string refused = loop.client.recover(msg);
  EXPECT_NE(refused.find("recover refused: the leader arm is moving"), std::string::npos)
      << refused;
  EXPECT_EQ(dev.recovers.load(), 0);
  w.dq_radps = 0.01;  // below 0.05 rad/s: still
  LinkedLoop::settle();
  EXPECT_EQ(loop.client.recover(msg), "");
  EXPECT_EQ(msg, "recovered");
  EXPECT_EQ(dev.recovers.load(), 1);
}

TEST(FrameLoopLink, RecoverIsRefusedWhileTheBaseMovesEvenWithTheArmsStill) {
#if defined(HARMONI_UNDER_QEMU_USER)
  GTEST_SKIP() << "qemu-user 7.2 hangs when an aarch64 guest creates a thread";
#endif
  FakeDevices dev;
  StillOrMovingWorld w(&dev);
  w.base_v_mmps = 300;  // the Hunter reports 0.3 m/s; the arms are still
  LinkedLoop loop(w);
  LinkedLoop::settle();
  std::string msg;
  const std::string refused = loop.client.recover(msg);
  EXPECT_NE(refused.find("recover refused: the base is moving (0.300 m/s"), std::string::npos)
      << refused;
  EXPECT_EQ(dev.recovers.load(), 0);
  w.base_v_mmps = -1;  // 1 mm/s backwards: below the 0.01 m/s still threshold
  LinkedLoop::settle();
  EXPECT_EQ(loop.client.recover(msg), "");
  EXPECT_EQ(dev.recovers.load(), 1);
}

TEST(FrameLoopLink, RecoverWithoutRealDevicesSaysThereIsNothingToRecover) {
#if defined(HARMONI_UNDER_QEMU_USER)
  GTEST_SKIP() << "qemu-user 7.2 hangs when an aarch64 guest creates a thread";
#endif
  StillOrMovingWorld w(nullptr);
  LinkedLoop loop(w);
  LinkedLoop::settle();
  EXPECT_TRUE(device_lines(loop.client).empty());
  std::string msg;
  EXPECT_EQ(loop.client.recover(msg), "nothing to recover: this run has no real devices");
}

TEST(FrameLoopLink, AKeyEntersTheNextFramesInputAndAChangeArrivesAsAnEvent) {
#if defined(HARMONI_UNDER_QEMU_USER)
  GTEST_SKIP() << "qemu-user 7.2 hangs when an aarch64 guest creates a thread";
#endif
  StillOrMovingWorld w(nullptr);
  LinkedLoop loop(w);
  std::uint64_t latest = 0;
  std::vector<LinkEventView> ev;
  ASSERT_EQ(loop.client.events(~std::uint64_t{0}, latest, ev), "");
  EXPECT_TRUE(ev.empty());
  const std::uint64_t since = latest;

  std::uint64_t frame = 0;
  ASSERT_EQ(loop.client.key(app::kKeyDrop, frame), "");
  {
    std::lock_guard<std::mutex> g(w.mu);
    ASSERT_EQ(w.keys.size(), 1u);
    EXPECT_EQ(w.keys[0].first, frame);
    EXPECT_EQ(w.keys[0].second, app::kKeyDrop);
  }
  // A parameter change is announced (kParamsApplied): it comes back as a notification event.
  const core::ParamDef* d = core::find_param("base.max_accel");
  ASSERT_NE(d, nullptr);
  ParamSetReply r;
  ASSERT_EQ(loop.client.param_set({{d->id, {d->type, (d->def + d->max) / 2}}}, r), "");
  ASSERT_TRUE(r.result.ok()) << r.reason;
  LinkedLoop::settle();
  ASSERT_EQ(loop.client.events(since, latest, ev), "");
  bool applied = false;
  for (const auto& e : ev) {
    EXPECT_GT(e.seq, since);
    applied |= e.kind == link::EventKind::kNotification &&
               e.value == static_cast<std::uint64_t>(app::Notification::kParamsApplied) &&
               e.frame == r.frame;
  }
  EXPECT_TRUE(applied) << ev.size() << " events";
  EXPECT_EQ(latest, ev.empty() ? since : ev.back().seq);
}

}  // namespace
}  // namespace harmoni::hal
