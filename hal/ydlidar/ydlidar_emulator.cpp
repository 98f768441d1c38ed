#include "hal/ydlidar/ydlidar_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "hal/ydlidar/serial_port.hpp"
#include "hal/ydlidar/ydlidar_driver.hpp"
#include "hal/ydlidar/ydlidar_protocol.hpp"

namespace harmoni::hal::ydlidar {

Emulator::Emulator(EmulatorConfig cfg) : cfg_(std::move(cfg)), rng_(cfg_.seed) {}

Emulator::~Emulator() { stop(); }

std::string Emulator::open_pty() {
  const int m = posix_openpt(O_RDWR | O_NOCTTY);
  if (m < 0) return std::string("posix_openpt: ") + std::strerror(errno);
  char name[128];
  if (grantpt(m) != 0 || unlockpt(m) != 0 || ptsname_r(m, name, sizeof name) != 0) {
    const std::string e = std::strerror(errno);
    ::close(m);
    return "grantpt/unlockpt/ptsname: " + e;
  }
  const int s = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (s < 0) {
    const std::string e = std::strerror(errno);
    ::close(m);
    return std::string("cannot open the pty slave ") + name + ": " + e;
  }
  if (std::string e = set_raw_pty(s); !e.empty()) {
    ::close(s);
    ::close(m);
    return e;
  }
  (void)fcntl(m, F_SETFL, fcntl(m, F_GETFL) | O_NONBLOCK);
  (void)fcntl(m, F_SETFD, FD_CLOEXEC);
  if (!cfg_.link_path.empty()) {
    (void)::unlink(cfg_.link_path.c_str());
    if (::symlink(name, cfg_.link_path.c_str()) != 0) {
      const std::string e = std::strerror(errno);
      ::close(s);
      ::close(m);
      return "cannot link " + cfg_.link_path + " to " + name + ": " + e;
    }
  }
  master_ = m;
  slave_ = s;
  slave_path_ = name;
  scanning_ = false;
  cmd_sync_ = false;
  return {};
}

void Emulator::close_pty() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
  if (!cfg_.link_path.empty()) (void)::unlink(cfg_.link_path.c_str());
  scanning_ = false;
}

std::string Emulator::start() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (std::string e = open_pty(); !e.empty()) return "lidar emulator: " + e;
  }
  run_ = true;
  thread_ = std::thread([this] { run(); });
  return {};
}

void Emulator::stop() {
  if (run_.exchange(false) && thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lk(mu_);
  close_pty();
}

std::string Emulator::path() const {
  std::lock_guard<std::mutex> lk(mu_);
  return cfg_.link_path.empty() ? slave_path_ : cfg_.link_path;
}

void Emulator::unplug() {
  std::lock_guard<std::mutex> lk(mu_);
  close_pty();
}

std::string Emulator::replug() {
  std::lock_guard<std::mutex> lk(mu_);
  if (master_ >= 0) return {};
  if (std::string e = open_pty(); !e.empty()) return "lidar emulator: " + e;
  return {};
}

EmulatorCounters Emulator::counters() const {
  EmulatorCounters c;
  c.packets = packets_;
  c.revolutions = revolutions_;
  c.info = info_;
  c.health = health_;
  c.starts = starts_;
  c.stops = stops_;
  c.overruns = overruns_;
  return c;
}

void Emulator::put(const std::uint8_t* b, std::size_t n) {
  const ssize_t w = ::write(master_, b, n);
  if (w != static_cast<ssize_t>(n)) ++overruns_;
}

void Emulator::handle_command(std::uint8_t cmd) {
  std::uint8_t out[40];
  switch (cmd) {
    case kCmdStop:
      scanning_ = false;
      ++stops_;
      break;
    case kCmdInfo: {
      ++info_;
      std::size_t n = encode_descriptor(kTypeInfo, 0, 20, out);
      out[n++] = kModelX4;
      out[n++] = 1;  // firmware 1.5 (low byte major, high byte minor)
      out[n++] = 5;
      out[n++] = 1;  // hardware
      for (int i = 0; i < 16; ++i) out[n++] = static_cast<std::uint8_t>(i);
      put(out, n);
      break;
    }
    case kCmdHealth:
    case kCmdHealthAlt: {
      if (cmd == kCmdHealth && !cfg_.answer_health_91) break;
      ++health_;
      std::size_t n = encode_descriptor(kTypeHealth, 0, 3, out);
      out[n++] = cfg_.health_status;
      out[n++] = cfg_.health_status != 0 ? 0x02 : 0x00;
      out[n++] = 0;
      put(out, n);
      break;
    }
    case kCmdScan: {
      ++starts_;
      const std::size_t n = encode_descriptor(kTypeScan, 1, 5, out);
      put(out, n);
      scanning_ = true;
      samples_sent_ = 0;
      scan_t0_ns_ = Driver::now_ns();
      break;
    }
    default:
      break;  // soft restart, force stop: nothing to answer
  }
}

void Emulator::emit_packet(std::uint64_t now_ns) {
  (void)now_ns;
  const auto per_rev = static_cast<std::uint64_t>(std::lround(cfg_.sample_rate_hz / cfg_.scan_hz));
  const std::uint64_t pos = samples_sent_ % per_rev;
  const bool zero = pos == 0;
  const std::size_t n = zero ? 1
                             : static_cast<std::size_t>(
                                   std::min<std::uint64_t>(cfg_.samples_per_packet, per_rev - pos));
  const double step = 360.0 / static_cast<double>(per_rev);
  const double fsa_deg = static_cast<double>(pos) * step;
  const double lsa_deg = static_cast<double>(pos + n - 1) * step;
  const std::uint16_t fsa = angle_field(fsa_deg), lsa = angle_field(lsa_deg);
  std::uint16_t samples[kMaxSamples];
  for (std::size_t i = 0; i < n; ++i) {
    // The first-level angle as the driver will compute it; the true direction is that plus
    // the correction for the distance along it (a fixed point, two rounds are plenty).
    const double a = first_level_angle_deg(fsa, lsa, i, n);
    double d_m = cfg_.range_m ? cfg_.range_m(wrap_360(a)) : 0.0;
    for (int it = 0; it < 2 && d_m > 0.0; ++it) {
      d_m = cfg_.range_m(wrap_360(a + angle_correction_deg(d_m * 1000.0)));
    }
    const double q = d_m > 0.0 ? std::round(d_m * 4000.0) : 0.0;
    samples[i] = static_cast<std::uint16_t>(q > 65535.0 ? 0.0 : q);
  }
  std::uint8_t pkt[kMaxPacketBytes];
  bool bad = false;
  std::uint32_t b = bad_checks_.load();
  while (b > 0 && !bad_checks_.compare_exchange_weak(b, b - 1)) {
  }
  bad = b > 0;
  std::size_t len = encode_packet(zero, fsa_deg, lsa_deg, samples, n, pkt, bad);
  std::uint32_t t = truncated_.load();
  while (t > 0 && !truncated_.compare_exchange_weak(t, t - 1)) {
  }
  if (t > 0) len = len > kHeaderBytes + 2 ? kHeaderBytes + 2 : len / 2;  // the rest never comes
  put(pkt, len);
  std::uint32_t noise = noise_.exchange(0);
  while (noise > 0) {
    std::uint8_t junk[64];
    const std::size_t k = noise < sizeof junk ? noise : sizeof junk;
    for (std::size_t i = 0; i < k; ++i) junk[i] = static_cast<std::uint8_t>(rng_() & 0xFF);
    put(junk, k);
    noise -= static_cast<std::uint32_t>(k);
  }
  samples_sent_ += n;
  ++packets_;
  if (zero && samples_sent_ > 1) ++revolutions_;
}

void Emulator::run() {
  while (run_) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (master_ >= 0) {
        std::uint8_t buf[64];
        const ssize_t n = ::read(master_, buf, sizeof buf);
        for (ssize_t i = 0; i < n; ++i) {
          if (cmd_sync_) {
            cmd_sync_ = false;
            handle_command(buf[i]);
          } else if (buf[i] == kCmdSync) {
            cmd_sync_ = true;
          }
        }
        const std::uint64_t now = Driver::now_ns();
        if (const std::uint32_t ms = stall_ms_.exchange(0); ms > 0) {
          stall_until_ns_ = now + static_cast<std::uint64_t>(ms) * 1'000'000u;
        }
        if (scanning_ && now < stall_until_ns_) {
          // The motor stands: nothing comes; afterwards the stream resumes at its pace.
          scan_t0_ns_ = now - static_cast<std::uint64_t>(static_cast<double>(samples_sent_) /
                                                         cfg_.sample_rate_hz * 1e9);
        } else if (scanning_) {
          const double due = static_cast<double>(now - scan_t0_ns_) * 1e-9 * cfg_.sample_rate_hz;
          int guard = 0;
          while (static_cast<double>(samples_sent_) < due && guard++ < 64) emit_packet(now);
        }
      }
    }
    ::usleep(2000);
  }
}

}  // namespace harmoni::hal::ydlidar
