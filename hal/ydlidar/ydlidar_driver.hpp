#pragma once
// The YDLidar X4 driver (reference §8): the serial port at 128000 8N1, stop, device info and
// health checked at start, the motor on through DTR, `A5 60`, then a reader thread that parses
// packets, assembles revolutions and hands each one, binned to the core's beams and stamped
// with its capture time, to the executive through the wait-free mailbox (hal/franka/mailbox.hpp).
// The executive never waits on the device. Faults: sync loss and bad check codes are counted;
// no revolution for 500 ms marks the scan stale (the executive gets none, the core's scan age
// grows); a hang-up or read error closes the port and reopens it once a second, said once.
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "firmware/app/cycle_io.hpp"
#include "hal/franka/mailbox.hpp"
#include "hal/ydlidar/ydlidar_protocol.hpp"
#include "hal/ydlidar/ydlidar_scan.hpp"

namespace harmoni::hal::ydlidar {

struct DriverConfig {
  std::string path;  // /dev/ttyUSB0, a udev symlink, or the emulator's pty
  std::uint32_t baud = 128000;
  std::uint64_t stale_ns = 500'000'000;     // no revolution this long: the scan is stale
  std::uint64_t reopen_ns = 1'000'000'000;  // retry period after a loss
  std::uint64_t reply_timeout_ns = 300'000'000;
  std::uint64_t motor_spinup_ns = 500'000'000;  // after DTR on, as the SDK waits
  // Reader thread: one line per event (lost, reopened, stale, recovered, start-up findings).
  std::function<void(const std::string&)> say;
};

// A snapshot of the counters (`harmoni ctl status`).
struct DriverCounters {
  bool connected = false;
  bool stale = true;
  std::uint64_t revolutions = 0;
  std::uint64_t packets = 0;
  std::uint64_t bad_checks = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t dropped_bytes = 0;
  std::uint64_t stale_events = 0;
  std::uint64_t reopens = 0;
  std::uint64_t discarded = 0;  // revolutions refused: partial, implausible, no returns
};

// What crosses the mailbox: the newest revolution, binned.
struct LidarFrame {
  std::uint64_t seq = 0;  // 0: none yet
  std::uint64_t capture_ns = 0;
  std::uint32_t points = 0;
  app::LidarScan scan;
};

class Driver {
 public:
  explicit Driver(DriverConfig cfg);
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  // Opens the port and runs the start sequence once (so a wrong path or a device that does not
  // answer is a clear error at start), then starts the reader thread. "" or what failed.
  std::string start();
  // Stops scanning (A5 65, DTR off) and joins the reader thread.
  void stop();

  // Executive side, wait-free: true with the newest revolution when one arrived since the last
  // true and it is younger than stale_ns at now_ns (CLOCK_MONOTONIC); capture_ns if asked.
  bool take(std::uint64_t now_ns, app::LidarScan& out, std::uint64_t* capture_ns = nullptr);

  DriverCounters counters() const;
  // Two lines for `harmoni ctl status` (each under 200 characters):
  // "lidar: '/dev/ttyUSB0' scanning; revolutions 70, packets 1320, bad checks 0, ..."
  std::string status_line() const;
  // "lidar device: X4 (model 6, firmware 1.5, hardware 1), health ok" (or why it is not open).
  std::string device_line() const;
  static std::uint64_t now_ns();

 private:
  std::string open_session();  // reader side (and start): the whole start sequence
  void close_session(bool stop_device);
  void run();
  void on_bytes(const std::uint8_t* data, std::size_t n, std::uint64_t t_ns);
  bool await(std::uint8_t type, std::uint64_t timeout_ns, Response& r);
  bool send(std::uint8_t cmd);
  void say(const std::string& line) const;

  DriverConfig cfg_;
  int fd_ = -1;
  Parser parser_;
  Assembler assembler_;
  Revolution rev_;
  Mailbox<LidarFrame> box_;
  std::uint64_t taken_seq_ = 0;  // executive side
  LidarFrame frame_;             // executive side scratch
  LidarFrame out_;               // reader side scratch
  std::uint64_t last_rev_ns_ = 0;
  std::uint64_t last_byte_ns_ = 0;
  std::uint8_t leftover_[512] = {};
  std::size_t leftover_len_ = 0;

  std::thread thread_;
  std::atomic<bool> run_{false};
  std::atomic<bool> connected_{false};
  std::atomic<bool> stale_{true};
  std::atomic<std::uint64_t> revolutions_{0}, packets_{0}, bad_checks_{0}, resyncs_{0}, dropped_{0},
      stale_events_{0}, reopens_{0}, discarded_{0};
  mutable std::mutex text_mu_;  // reader thread and status readers only, never the executive
  std::string device_text_;
  std::string last_error_;
};

}  // namespace harmoni::hal::ydlidar
