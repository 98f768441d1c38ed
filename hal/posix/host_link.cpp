#include "hal/posix/host_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "hal/posix/host_link_impl.hpp"

namespace harmoni::hal {
namespace {

using link::ErrorCode;
using link_server::Ack;
using link_server::Command;
using link_server::now_ms;

}  // namespace

HostLinkServer::HostLinkServer() : impl_(std::make_unique<Impl>()) {}

HostLinkServer::~HostLinkServer() {
  stop_thread();
  if (impl_->fd >= 0) ::close(impl_->fd);
  if (impl_->log_fd >= 0) ::close(impl_->log_fd);
}

std::string HostLinkServer::open(HostLinkConfig cfg, const app::Controller& ctl) {
  Impl& m = *impl_;
  m.cfg = std::move(cfg);
  if (m.cfg.key != nullptr && !crypto_ready()) return "libsodium could not initialise";
  (void)crypto_ready();
  for (std::size_t i = 0; i < sizeof m.cookie_key; i += 8) {
    const std::uint64_t r = random_u64();
    std::memcpy(m.cookie_key + i, &r, 8);
  }
  m.fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (m.fd < 0)
    return std::string("host link: cannot create a UDP socket: ") + std::strerror(errno);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(m.cfg.port);
  if (inet_pton(AF_INET, m.cfg.addr.c_str(), &a.sin_addr) != 1) {
    return "host link: '" + m.cfg.addr + "' is not an IPv4 address";
  }
  if (::bind(m.fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    return "host link: cannot bind " + m.cfg.addr + ":" + std::to_string(m.cfg.port) + ": " +
           std::strerror(errno);
  }
  socklen_t len = sizeof a;
  ::getsockname(m.fd, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  const auto& ex = ctl.executive();
  for (std::size_t i = 0; i < ex.task_count(); ++i) m.task_names.emplace_back(ex.task(i).name);
  sync(ctl);
  return {};
}

void HostLinkServer::sync(const app::Controller& ctl) {
  Impl& m = *impl_;
  m.latest.frame = ctl.frame();
  m.latest.task_count = ctl.executive().task_count();
  for (std::size_t i = 0; i < core::kParamCount; ++i) m.latest.values[i] = ctl.params().value_at(i);
}

void HostLinkServer::set_devices(Devices* devices) { impl_->devices = devices; }

// ---------------------------------------------------------------- real-time side

void HostLinkServer::frame_input(app::CycleInput& in) {
  Impl& m = *impl_;
  m.placed = false;
  if (!m.holding) m.holding = m.commands.try_pop(m.held);
  if (!m.holding) return;
  if (m.held.kind == Command::kParams) {
    if (in.params.commit_id != 0) return;  // the frame has its own commit: wait one frame
    in.params.commit_id = m.held.commit_id;
    in.params.items = m.held.items;
  } else if (m.held.kind == Command::kKey) {
    in.keys |= m.held.keys;
  } else {
    in.force_mode = m.held.force_mode;
  }
  m.placed = true;
  m.placed_kind = m.held.kind;
  m.placed_commit = m.held.commit_id;
  m.holding = false;
}

namespace {

double max_abs(const app::Joints& j) {
  double m = 0.0;
  for (const double v : j) m = std::max(m, std::fabs(v));
  return m;
}

}  // namespace

void HostLinkServer::frame_output(const app::CycleInput& in, const app::CycleOutput& out,
                                  const app::Controller& ctl, const LoopStats& loop) {
  Impl& m = *impl_;
  m.notifications += out.notifications.size();
  // Events: every notification, and each change of mode, faults and base state. A full ring
  // loses the event but not its sequence number, so the watcher sees the gap.
  const auto event = [&](link::EventKind kind, std::uint64_t value) {
    LinkEvent e;
    e.seq = ++m.event_seq;
    e.frame = out.frame;
    e.kind = static_cast<std::uint8_t>(kind);
    e.value = value;
    (void)m.events.try_push(e);
  };
  const auto base_state = static_cast<std::uint8_t>(ctl.base_status().state);
  if (m.primed && out.telemetry.mode != m.prev_mode)
    event(link::EventKind::kMode, out.telemetry.mode);
  for (const app::Notification n : out.notifications) {
    event(link::EventKind::kNotification, static_cast<std::uint64_t>(n));
  }
  if (m.primed && out.telemetry.fault_flags != m.prev_faults) {
    event(link::EventKind::kFaults, out.telemetry.fault_flags);
  }
  if (m.primed && base_state != m.prev_base) event(link::EventKind::kBase, base_state);
  m.primed = true;
  m.prev_mode = out.telemetry.mode;
  m.prev_faults = out.telemetry.fault_flags;
  m.prev_base = base_state;
  if (m.placed) {
    Ack a;
    a.kind = m.placed_kind;
    a.commit_id = m.placed_commit;
    a.frame = out.frame;
    a.result = out.param_ack.result;
    for (std::size_t i = 0; i < core::kParamCount; ++i) a.values[i] = ctl.params().value_at(i);
    (void)m.acks.try_push(a);  // 8 slots for at most one command in flight
    m.placed = false;
  }
  if (out.frame % kSnapshotDivider != 0) return;
  LinkSnapshot s;
  s.frame = out.frame;
  s.fault_flags = out.telemetry.fault_flags;
  s.mode = out.telemetry.mode;
  s.notifications = m.notifications;
  s.param_changes = out.telemetry.param_changes;
  s.markers_rejected = out.telemetry.markers_rejected;
  s.log_records_dropped = out.telemetry.log_records_dropped;
  s.log_dropped_frames = loop.log_dropped_frames;
  s.late_wakeups = loop.late_wakeups;
  const base::BaseStatus& bs = ctl.base_status();
  s.base_state = static_cast<std::uint8_t>(bs.state);
  s.base_stop_reasons = bs.stop_reasons;
  s.base_commands_sent = bs.commands_sent;
  s.base_frames_since_feedback = bs.frames_since_motion;
  s.base_standby_recoveries = bs.standby_recoveries;
  s.base_v_x_mps = bs.measured.v_x_mps;
  s.base_v_yaw_radps = bs.measured.v_yaw_radps;
  s.lra_dq_max_radps = max_abs(in.lra.dq_radps);
  s.fra_dq_max_radps = max_abs(in.fra.dq_radps);
  s.can_tx_dropped = bs.tx_dropped;
  const base::DecodeCounters& rc = ctl.base_rx_counters();
  s.can_rx_accepted = rc.accepted_only;
  for (std::uint32_t n : rc.per_frame) s.can_rx_accepted += n;
  s.can_rx_unknown_id = rc.unknown_id;
  s.can_rx_wrong_dlc = rc.wrong_dlc;
  s.has_bus = loop.bus != nullptr;
  if (loop.bus != nullptr) s.bus = *loop.bus;
  const auto& ex = ctl.executive();
  s.task_count = ex.task_count();
  for (std::size_t i = 0; i < s.task_count; ++i) s.tasks[i] = ex.stats(i);
  s.total_overruns = ex.total_overruns();
  for (std::size_t i = 0; i < core::kParamCount; ++i) s.values[i] = ctl.params().value_at(i);
  (void)m.snapshots.try_push(s);  // a full ring means the server thread is behind: skip one
}

// ---------------------------------------------------------------- server thread

void HostLinkServer::poll(int timeout_ms) {
  Impl& m = *impl_;
  pollfd p{m.fd, POLLIN, 0};
  (void)::poll(&p, 1, timeout_ms);
  for (int i = 0; i < 256; ++i) {
    std::uint8_t buf[link::kMaxFrame + 64];
    sockaddr_in peer{};
    socklen_t plen = sizeof peer;
    const ssize_t n =
        ::recvfrom(m.fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&peer), &plen);
    if (n < 0) break;
    m.drain();  // acknowledgements first, so answers never wait behind a burst of requests
    m.handle(buf, static_cast<std::size_t>(n), peer, log_complete_.load());
  }
  m.drain();
  if (m.inflight.active && now_ms() > m.inflight.deadline_ms) {
    m.inflight.active = false;
    m.send_error(m.inflight.peer, m.inflight.req, ErrorCode::kNoAnswer,
                 "the control loop did not take the command within 500 ms (has the run ended?)");
  }
}

void HostLinkServer::start_thread() {
  stop_ = false;
  thread_ = std::thread([this] {
    while (!stop_.load()) poll(5);
  });
}

void HostLinkServer::stop_thread() {
  if (!thread_.joinable()) return;
  stop_ = true;
  thread_.join();
}

LinkCounters HostLinkServer::counters() const { return impl_->counters; }

void HostLinkServer::Impl::drain() {
  Ack a;
  while (acks.try_pop(a)) on_ack(a);
  LinkEvent e;
  while (events.try_pop(e)) history.push(e);
  LinkSnapshot s;
  while (snapshots.try_pop(s)) {
    double values[core::kParamCount];
    std::memcpy(values, latest.values, sizeof values);
    latest = s;  // status fields: always the newest
    std::memcpy(latest.values, values, sizeof values);
    take_values(s.frame, s.values);
  }
}

void link_server::EventHistory::push(const LinkEvent& ev) {
  latest = ev.seq;
  if (count == HostLinkServer::kEventHistory) {
    e[head] = ev;  // overwrite the oldest
    head = (head + 1) % HostLinkServer::kEventHistory;
    return;
  }
  e[(head + count) % HostLinkServer::kEventHistory] = ev;
  ++count;
}

void HostLinkServer::Impl::take_values(std::uint64_t frame, const double* values) {
  if (frame < values_frame) return;  // an older snapshot than the last answer's values
  values_frame = frame;
  std::memcpy(latest.values, values, sizeof latest.values);
}

}  // namespace harmoni::hal
