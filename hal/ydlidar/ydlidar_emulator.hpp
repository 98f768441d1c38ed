#pragma once
// A YDLidar X4 on a pseudo-terminal (posix_openpt): it answers stop, device info, health and
// start like the device (reference §2, §3) and, while scanning, writes the real packet stream
// (§4-§6) at the X4's pace: 5000 samples/s, 7 revolutions/s, zero packet first, up to 40 samples
// a packet. Each sample's range comes from a callback (the simulator's ray cast) along the
// sample's true direction, so the driver's angle correction recovers it. Faults can be injected
// (bad check codes, truncated packets, noise bytes, a motor stall) and the device unplugged and
// plugged back (a symlink plays the udev name that survives a replug).
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <random>
#include <string>
#include <thread>

namespace harmoni::hal::ydlidar {

struct EmulatorConfig {
  double sample_rate_hz = 5000.0;
  double scan_hz = 7.0;
  std::size_t samples_per_packet = 40;
  // Range in metres along a clockwise angle from the lidar's 0 (degrees); 0 = no return. Called
  // on the emulator's thread.
  std::function<double(double angle_cw_deg)> range_m;
  std::string link_path;         // non-empty: a symlink to the current pty (replaced on replug)
  bool answer_health_91 = true;  // false: only A5 92 (the SDK's opcode) gets an answer
  std::uint8_t health_status = 0;
  std::uint64_t seed = 1;  // noise bytes
};

struct EmulatorCounters {
  std::uint64_t packets = 0, revolutions = 0;
  std::uint64_t info = 0, health = 0, starts = 0, stops = 0;
  std::uint64_t overruns = 0;  // writes the reader did not take in time (dropped, like a UART)
};

class Emulator {
 public:
  explicit Emulator(EmulatorConfig cfg);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  // Opens the pty (and the link) and starts the thread. "" or what failed.
  std::string start();
  void stop();
  // The path a driver opens: the link if configured, else the pty's slave.
  std::string path() const;

  // Faults, applied to the next packets from any thread.
  void inject_bad_checks(std::uint32_t n) { bad_checks_ += n; }
  void inject_truncated(std::uint32_t n) { truncated_ += n; }
  void inject_noise(std::uint32_t bytes) { noise_ += bytes; }
  void stall(std::uint32_t ms) { stall_ms_ += ms; }
  // The device goes away: the pty closes (the driver sees a hang-up) and the link is removed.
  void unplug();
  // It comes back: a new pty, the link pointing at it. "" or what failed.
  std::string replug();

  EmulatorCounters counters() const;

 private:
  std::string open_pty();
  void close_pty();
  void run();
  void handle_command(std::uint8_t cmd);
  void emit_packet(std::uint64_t now_ns);
  void put(const std::uint8_t* b, std::size_t n);

  EmulatorConfig cfg_;
  mutable std::mutex mu_;  // the pty descriptors and path, between the thread and unplug/replug
  int master_ = -1;
  int slave_ = -1;  // held open: raw mode from the start, no EIO on the master between opens
  std::string slave_path_;
  std::thread thread_;
  std::atomic<bool> run_{false};
  std::atomic<std::uint32_t> bad_checks_{0}, truncated_{0}, noise_{0}, stall_ms_{0};
  bool scanning_ = false;
  bool cmd_sync_ = false;
  std::uint64_t scan_t0_ns_ = 0;
  std::uint64_t samples_sent_ = 0;  // since the scan started
  std::uint64_t stall_until_ns_ = 0;
  std::mt19937_64 rng_;
  std::atomic<std::uint64_t> packets_{0}, revolutions_{0}, info_{0}, health_{0}, starts_{0},
      stops_{0}, overruns_{0};
};

}  // namespace harmoni::hal::ydlidar
