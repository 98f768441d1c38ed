#include "hal/ydlidar/ydlidar_driver.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "hal/ydlidar/serial_port.hpp"

namespace harmoni::hal::ydlidar {
namespace {

void sleep_ns(std::uint64_t ns) {
  timespec ts{static_cast<time_t>(ns / 1'000'000'000u), static_cast<long>(ns % 1'000'000'000u)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

}  // namespace

Driver::Driver(DriverConfig cfg) : cfg_(std::move(cfg)) {}

Driver::~Driver() { stop(); }

std::uint64_t Driver::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

void Driver::say(const std::string& line) const {
  if (cfg_.say) cfg_.say(line);
}

bool Driver::send(std::uint8_t cmd) {
  const std::uint8_t b[2] = {kCmdSync, cmd};
  return ::write(fd_, b, 2) == 2;
}

bool Driver::await(std::uint8_t type, std::uint64_t timeout_ns, Response& r) {
  ResponseParser rp;
  const std::uint64_t deadline = now_ns() + timeout_ns;
  std::uint8_t buf[256];
  while (now_ns() < deadline) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) return false;
    for (ssize_t i = 0; i < n; ++i) {
      if (!rp.feed(buf[i], r) || r.type != type) continue;
      const auto rest = static_cast<std::size_t>(n - i - 1);
      leftover_len_ = rest < sizeof leftover_ ? rest : sizeof leftover_;
      std::memcpy(leftover_, buf + i + 1, leftover_len_);
      return true;
    }
  }
  return false;
}

std::string Driver::open_session() {
  const int fd = ::open(cfg_.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return "cannot open '" + cfg_.path + "': " + std::strerror(errno);
  if (std::string e = set_raw_baud(fd, cfg_.baud); !e.empty()) {
    ::close(fd);
    return "'" + cfg_.path + "': " + e;
  }
  fd_ = fd;
  auto fail = [this](const std::string& why) {
    close_session(false);
    return "'" + cfg_.path + "': " + why;
  };
  // Stop first: a lidar left scanning answers nothing else (reference §2).
  if (!send(kCmdStop)) return fail(std::string("cannot write: ") + std::strerror(errno));
  sleep_ns(10'000'000);
  flush_input(fd_);
  Response r;
  DeviceInfo info;
  if (!send(kCmdInfo) || !await(kTypeInfo, cfg_.reply_timeout_ns, r) || !decode_info(r, info)) {
    return fail("no answer to device info (A5 90): not a YDLidar, a wrong baud rate, or no power");
  }
  char text[200];
  std::snprintf(text, sizeof text, "%s (model %u, firmware %u.%u, hardware %u)",
                info.model == kModelX4 ? "X4" : "not an X4", info.model, info.firmware_major,
                info.firmware_minor, info.hardware);
  std::string notes = text;
  if (info.model != kModelX4)
    say("lidar: '" + cfg_.path + "' reports model " + std::to_string(info.model) +
        ", not an X4 (6)");
  // Health: the manuals say A5 91, every SDK sends A5 92 (reference §2): try both.
  DeviceHealth health;
  bool have_health =
      send(kCmdHealth) && await(kTypeHealth, cfg_.reply_timeout_ns, r) && decode_health(r, health);
  if (!have_health) {
    have_health = send(kCmdHealthAlt) && await(kTypeHealth, cfg_.reply_timeout_ns, r) &&
                  decode_health(r, health);
  }
  if (!have_health) {
    notes += ", health: no answer to A5 91 or A5 92";
  } else if (health.status >= 2) {
    std::snprintf(text, sizeof text,
                  "health reports an error (status %u, code 0x%04X): power-cycle the lidar",
                  health.status, health.error_code);
    return fail(text);
  } else if (health.status == 1) {
    std::snprintf(text, sizeof text, ", health: warning (code 0x%04X)", health.error_code);
    notes += text;
  } else {
    notes += ", health ok";
  }
  // The motor through DTR (the USB adapter board); a pseudo-terminal has no modem lines.
  if (const int e = set_dtr(fd_, true); e != 0) {
    notes += e == ENOTTY ? std::string(", no DTR line (a pseudo-terminal?): motor not switched")
                         : std::string(", DTR not raised: ") + std::strerror(e);
  } else {
    sleep_ns(cfg_.motor_spinup_ns);
  }
  if (!send(kCmdScan) || !await(kTypeScan, cfg_.reply_timeout_ns, r) || r.mode != 1) {
    return fail("no scan descriptor (A5 5A .. 81) after A5 60");
  }
  {
    std::lock_guard<std::mutex> lk(text_mu_);
    device_text_ = notes;
    last_error_.clear();
  }
  parser_.reset();
  assembler_.reset();  // the first revolution is partial
  const std::uint64_t t = now_ns();
  last_rev_ns_ = t;
  last_byte_ns_ = t;
  connected_ = true;
  if (leftover_len_ > 0) on_bytes(leftover_, leftover_len_, t);
  leftover_len_ = 0;
  return {};
}

void Driver::close_session(bool stop_device) {
  if (fd_ < 0) return;
  if (stop_device) {
    (void)send(kCmdStop);
    (void)set_dtr(fd_, false);
  }
  ::close(fd_);
  fd_ = -1;
  connected_ = false;
}

std::string Driver::start() {
  if (run_) return {};
  if (std::string e = open_session(); !e.empty()) return e;
  run_ = true;
  thread_ = std::thread([this] { run(); });
  return {};
}

void Driver::stop() {
  if (run_.exchange(false) && thread_.joinable()) thread_.join();
  close_session(true);
}

void Driver::on_bytes(const std::uint8_t* data, std::size_t n, std::uint64_t t_ns) {
  last_byte_ns_ = t_ns;
  parser_.feed(data, n, [&](const Packet& p) {
    if (!assembler_.add(p, t_ns, rev_)) return;
    out_.seq = rev_.seq;
    out_.capture_ns = rev_.capture_ns;
    out_.points = rev_.count;
    bin_revolution(rev_, out_.scan);
    box_.write(out_);
    last_rev_ns_ = t_ns;
    if (stale_.exchange(false) && stale_events_ > 0)
      say("lidar: revolutions again from '" + cfg_.path + "'");
  });
  const ParserStats& ps = parser_.stats();
  const AssemblerStats& as = assembler_.stats();
  packets_ = ps.packets;
  bad_checks_ = ps.bad_checks;
  resyncs_ = ps.resyncs;
  dropped_ = ps.dropped_bytes;
  revolutions_ = as.revolutions;
  discarded_ = as.partial + as.implausible + as.no_returns;
}

void Driver::run() {
  std::uint64_t next_open = 0;
  std::uint8_t buf[512];
  while (run_) {
    std::uint64_t now = now_ns();
    if (fd_ < 0) {
      if (now >= next_open) {
        const std::string e = open_session();
        if (e.empty()) {
          ++reopens_;
          say("lidar: '" + cfg_.path + "' reopened, scanning again");
        } else {
          std::lock_guard<std::mutex> lk(text_mu_);
          last_error_ = e;
        }
        next_open = now + cfg_.reopen_ns;
      }
      if (fd_ < 0) sleep_ns(20'000'000);
    } else {
      pollfd p{fd_, POLLIN, 0};
      const int r = poll(&p, 1, 20);
      now = now_ns();
      std::string lost;
      if (r > 0 && (p.revents & POLLIN) != 0) {
        const ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n > 0) {
          on_bytes(buf, static_cast<std::size_t>(n), now);
        } else if (n == 0) {
          lost = "end of file";
        } else if (errno != EAGAIN && errno != EINTR) {
          lost = std::strerror(errno);
        }
      } else if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
        lost = "hang-up";
      }
      if (!lost.empty()) {
        close_session(false);
        {
          std::lock_guard<std::mutex> lk(text_mu_);
          last_error_ = "lost: " + lost;
        }
        say("lidar: '" + cfg_.path + "' lost (" + lost + "): reopening once a second");
        next_open = now + cfg_.reopen_ns;
      }
    }
    // No revolution for stale_ns: stale (the executive gets none); the partial one is dropped.
    if (!stale_ && now > last_rev_ns_ + cfg_.stale_ns) {
      stale_ = true;
      ++stale_events_;
      parser_.reset();
      assembler_.reset();
      say("lidar: no revolution from '" + cfg_.path + "' for " +
          std::to_string(cfg_.stale_ns / 1'000'000u) + " ms: the scan is stale");
    }
  }
}

bool Driver::take(std::uint64_t now_ns, app::LidarScan& out, std::uint64_t* capture_ns) {
  if (!box_.read(frame_) || frame_.seq == taken_seq_) return false;
  taken_seq_ = frame_.seq;
  if (now_ns > frame_.capture_ns + cfg_.stale_ns) return false;  // too old to plan on
  out = frame_.scan;
  if (capture_ns != nullptr) *capture_ns = frame_.capture_ns;
  return true;
}

DriverCounters Driver::counters() const {
  DriverCounters c;
  c.connected = connected_;
  c.stale = stale_;
  c.revolutions = revolutions_;
  c.packets = packets_;
  c.bad_checks = bad_checks_;
  c.resyncs = resyncs_;
  c.dropped_bytes = dropped_;
  c.stale_events = stale_events_;
  c.reopens = reopens_;
  c.discarded = discarded_;
  return c;
}

std::string Driver::status_line() const {
  const DriverCounters c = counters();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "; revolutions %" PRIu64 ", packets %" PRIu64 ", bad checks %" PRIu64
                ", resyncs %" PRIu64 ", dropped bytes %" PRIu64 ", stale %" PRIu64
                ", reopens %" PRIu64 ", discarded %" PRIu64,
                c.revolutions, c.packets, c.bad_checks, c.resyncs, c.dropped_bytes, c.stale_events,
                c.reopens, c.discarded);
  std::string line = "lidar: '" + cfg_.path + "' ";
  line += c.connected ? (c.stale ? "connected, stale" : "scanning") : "not connected";
  return line + buf;
}

std::string Driver::device_line() const {
  std::lock_guard<std::mutex> lk(text_mu_);
  std::string line =
      "lidar device: " + (device_text_.empty() ? std::string("none yet") : device_text_);
  if (!connected_ && !last_error_.empty()) line += "; " + last_error_;
  return line;
}

}  // namespace harmoni::hal::ydlidar
