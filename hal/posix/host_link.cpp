#include "hal/posix/host_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/modes/mode_machine.hpp"

namespace harmoni::hal {
namespace {

using link::ErrorCode;
using link::MsgType;

constexpr std::uint32_t kFirstCommitId = 0x40000000u;  // apart from replayed/synthetic ids
constexpr std::int64_t kSessionIdleMs = 120000;
constexpr std::int64_t kAnswerTimeoutMs = 500;

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Command {
  enum Kind : std::uint8_t { kParams, kForce } kind = kParams;
  std::uint32_t commit_id = 0;
  core::FixedVector<core::ParamAssignment, core::kMaxParamBatch> items;
  std::uint8_t force_mode = 0;
};

struct Ack {
  Command::Kind kind = Command::kParams;
  std::uint32_t commit_id = 0;
  std::uint64_t frame = 0;
  core::ParamResult result;
  double values[core::kParamCount]{};
};

struct Session {
  std::uint64_t nonce = 0;
  std::uint64_t last_seq = 0;
  std::int64_t last_used_ms = 0;
};

// The request waiting for the firmware's answer.
struct InFlight {
  bool active = false;
  std::uint32_t commit_id = 0;
  sockaddr_in peer{};
  link::FrameHeader req;
  std::int64_t deadline_ms = 0;
};

}  // namespace

struct HostLinkServer::Impl {
  HostLinkConfig cfg;
  int fd = -1;
  // Real-time <-> server thread.
  core::SpscRing<Command, 8> commands;
  core::SpscRing<Ack, 8> acks;
  core::SpscRing<LinkSnapshot, 8> snapshots;
  // Real-time side only.
  Command held;  // popped but not yet placed (the frame already carried a commit)
  bool holding = false;
  std::uint32_t placed_commit = 0;
  Command::Kind placed_kind = Command::kParams;
  bool placed = false;
  std::uint64_t notifications = 0;
  // Server thread only.
  LinkSnapshot latest;
  std::vector<std::string> task_names;
  Session sessions[kSessions];
  InFlight inflight;
  std::uint32_t next_commit = kFirstCommitId;
  LinkCounters counters;
  int log_fd = -1;

  void handle(const std::uint8_t* buf, std::size_t n, const sockaddr_in& peer, bool log_complete);
  void send(const sockaddr_in& peer, const link::FrameHeader& req, std::uint8_t type,
            const std::uint8_t* payload, std::size_t len);
  void send_error(const sockaddr_in& peer, const link::FrameHeader& req, ErrorCode code,
                  const std::string& msg);
  bool authenticate(const link::FrameView& f, const sockaddr_in& peer);
  void on_hello(const link::FrameView& f, const sockaddr_in& peer);
  void on_status(const link::FrameView& f, const sockaddr_in& peer);
  void on_param_list(const link::FrameView& f, const sockaddr_in& peer);
  void on_param_get(const link::FrameView& f, const sockaddr_in& peer);
  void on_log(const link::FrameView& f, const sockaddr_in& peer, bool log_complete);
  void on_command(const link::FrameView& f, const sockaddr_in& peer);
  void on_ack(const Ack& a);
  void take_values(std::uint64_t frame, const double* values);
  void drain();
  std::uint64_t values_frame = 0;
};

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
  m.latest.frame = ctl.frame();
  m.latest.task_count = ex.task_count();
  for (std::size_t i = 0; i < core::kParamCount; ++i) m.latest.values[i] = ctl.params().value_at(i);
  return {};
}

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
  } else {
    in.force_mode = m.held.force_mode;
  }
  m.placed = true;
  m.placed_kind = m.held.kind;
  m.placed_commit = m.held.commit_id;
  m.holding = false;
}

void HostLinkServer::frame_output(const app::CycleOutput& out, const app::Controller& ctl,
                                  const LoopStats& loop) {
  Impl& m = *impl_;
  m.notifications += out.notifications.size();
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
  s.log_records_dropped = out.telemetry.log_records_dropped;
  s.log_dropped_frames = loop.log_dropped_frames;
  s.late_wakeups = loop.late_wakeups;
  const base::BaseStatus& bs = ctl.base_status();
  s.base_state = static_cast<std::uint8_t>(bs.state);
  s.base_stop_reasons = bs.stop_reasons;
  s.base_commands_sent = bs.commands_sent;
  s.base_frames_since_feedback = bs.frames_since_motion;
  s.base_standby_recoveries = bs.standby_recoveries;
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
  LinkSnapshot s;
  while (snapshots.try_pop(s)) {
    double values[core::kParamCount];
    std::memcpy(values, latest.values, sizeof values);
    latest = s;  // status fields: always the newest
    std::memcpy(latest.values, values, sizeof values);
    take_values(s.frame, s.values);
  }
}

void HostLinkServer::Impl::take_values(std::uint64_t frame, const double* values) {
  if (frame < values_frame) return;  // an older snapshot than the last answer's values
  values_frame = frame;
  std::memcpy(latest.values, values, sizeof latest.values);
}

void HostLinkServer::Impl::send(const sockaddr_in& peer, const link::FrameHeader& req,
                                std::uint8_t type, const std::uint8_t* payload, std::size_t len) {
  link::FrameHeader h = req;
  h.version = link::kVersion;
  h.type = type | link::kResponseBit;
  h.flags = 0;
  std::uint8_t out[link::kMaxFrame];
  // With a key, every answer is signed, so the host can tell the target's answers from forged ones.
  const std::size_t n = link::encode_frame(h, payload, len, cfg.key, out, sizeof out);
  if (n == 0) return;
  (void)::sendto(fd, out, n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&peer), sizeof peer);
}

void HostLinkServer::Impl::send_error(const sockaddr_in& peer, const link::FrameHeader& req,
                                      ErrorCode code, const std::string& msg) {
  std::uint8_t p[300];
  const std::size_t n = link::encode_error(code, msg, p, sizeof p);
  send(peer, req, static_cast<std::uint8_t>(MsgType::kError), p, n);
}

void HostLinkServer::Impl::handle(const std::uint8_t* buf, std::size_t n, const sockaddr_in& peer,
                                  bool log_complete) {
  ++counters.requests;
  link::FrameView f;
  const link::DecodeStatus st = link::decode_frame(buf, n, f);
  if (st == link::DecodeStatus::kNotOurs) {
    ++counters.bad_frames;
    return;  // not ours: no answer, so the link cannot be used to reflect traffic
  }
  if (st != link::DecodeStatus::kOk) {
    ++counters.bad_frames;
    std::string msg = link::decode_status_text(st);
    if (st == link::DecodeStatus::kBadVersion) {
      msg = "host-link protocol version " + std::to_string(f.h.version) +
            " is not supported; this harmoni-fw speaks version " + std::to_string(link::kVersion);
    }
    send_error(
        peer, f.h,
        st == link::DecodeStatus::kBadVersion ? ErrorCode::kBadVersion : ErrorCode::kBadFrame, msg);
    return;
  }
  if ((f.h.type & link::kResponseBit) != 0) return;  // an answer sent to us: ignore
  if (link::is_command(f.h.type)) {
    if (!authenticate(f, peer)) return;
    on_command(f, peer);
    return;
  }
  switch (static_cast<MsgType>(f.h.type)) {
    case MsgType::kHello:
      on_hello(f, peer);
      return;
    case MsgType::kStatus:
      on_status(f, peer);
      return;
    case MsgType::kParamList:
      on_param_list(f, peer);
      return;
    case MsgType::kParamGet:
      on_param_get(f, peer);
      return;
    case MsgType::kLogInfo:
    case MsgType::kLogRead:
    case MsgType::kLogCrc:
      on_log(f, peer, log_complete);
      return;
    default: {
      char msg[96];
      std::snprintf(msg, sizeof msg, "unknown request type 0x%02x (harmoni and harmoni-fw differ?)",
                    f.h.type);
      send_error(peer, f.h, ErrorCode::kUnknownType, msg);
      return;
    }
  }
}

bool HostLinkServer::Impl::authenticate(const link::FrameView& f, const sockaddr_in& peer) {
  const char* what = link::msg_type_name(f.h.type);
  if (cfg.key == nullptr) {
    ++counters.auth_refused;
    send_error(
        peer, f.h, ErrorCode::kNoKey,
        std::string(what) +
            " refused: this target (harmoni-fw or harmoni sim) was started without --key, so "
            "nothing can be changed over the link");
    return false;
  }
  if (f.mac == nullptr) {
    ++counters.auth_refused;
    send_error(peer, f.h, ErrorCode::kNeedsAuth,
               std::string(what) +
                   " changes the target and must be authenticated: give --key FILE (the key "
                   "the target was started with)");
    return false;
  }
  Session* s = nullptr;
  for (auto& e : sessions) {
    if (e.nonce != 0 && e.nonce == f.h.session) s = &e;
  }
  const std::int64_t now = now_ms();
  if (s == nullptr || now - s->last_used_ms > kSessionIdleMs) {
    ++counters.auth_refused;
    send_error(peer, f.h, ErrorCode::kStaleSession,
               "unknown or expired session: say hello again (harmoni ctl does this itself)");
    return false;
  }
  if (!link::verify_frame(f, *cfg.key)) {
    ++counters.auth_refused;
    send_error(peer, f.h, ErrorCode::kBadMac,
               std::string(what) +
                   " refused: authentication failed, the key does not match the one "
                   "the target was started with (check --key)");
    return false;
  }
  if (f.h.seq <= s->last_seq) {
    ++counters.replays_refused;
    send_error(peer, f.h, ErrorCode::kReplay,
               "replayed or stale packet refused: sequence number " + std::to_string(f.h.seq) +
                   " is not above the last accepted " + std::to_string(s->last_seq));
    return false;
  }
  s->last_seq = f.h.seq;
  s->last_used_ms = now;
  return true;
}

void HostLinkServer::Impl::on_hello(const link::FrameView& f, const sockaddr_in& peer) {
  // A fresh nonce per hello: replays from an older session (or an older boot) never match.
  Session* slot = &sessions[0];
  for (auto& e : sessions) {
    if (e.last_used_ms < slot->last_used_ms) slot = &e;
  }
  *slot = Session{random_u64(), 0, now_ms()};
  std::uint8_t p[32];
  core::ByteWriter w(p, sizeof p);
  w.u64(slot->nonce);
  w.u32(core::param_table_hash());
  w.u32(cfg.build_id);
  w.u8(cfg.key != nullptr ? 1 : 0);
  send(peer, f.h, f.h.type, p, w.size());
}

void HostLinkServer::Impl::on_status(const link::FrameView& f, const sockaddr_in& peer) {
  // The request may carry u16 start (the first entry wanted; none means 0): the list is longer
  // than one frame, so it comes in pages, like the parameter list.
  core::ByteReader r(f.payload, f.payload_len);
  const std::size_t start = f.payload_len >= 2 ? r.u16() : 0;
  std::vector<link::StatusEntry> all;
  auto u64 = [&](const std::string& name, std::uint64_t v) {
    all.push_back({name, link::StatusKind::kU64, v, 0.0, {}});
  };
  auto f64 = [&](const std::string& name, double v) {
    all.push_back({name, link::StatusKind::kF64, 0, v, {}});
  };
  auto text = [&](const std::string& name, const char* v) {
    all.push_back({name, link::StatusKind::kText, 0, 0.0, v});
  };
  const LinkSnapshot& s = latest;
  u64("frame", s.frame);
  u64("mode", s.mode);
  text("mode.name", modes::mode_name(static_cast<modes::Mode>(s.mode)));
  u64("fault_flags", s.fault_flags);
  char faults[200];
  text("faults", app::format_fault_flags(s.fault_flags, faults, sizeof faults));
  u64("notifications", s.notifications);
  u64("param_changes", s.param_changes);
  u64("log.records_dropped", s.log_records_dropped);
  u64("log.dropped_frames", s.log_dropped_frames);
  u64("loop.late_wakeups", s.late_wakeups);
  u64("exec.overruns", s.total_overruns);
  for (std::size_t i = 0; i < s.task_count && i < task_names.size(); ++i) {
    const std::string t = "task." + task_names[i];
    u64(t + ".runs", s.tasks[i].runs);
    f64(t + ".max_us", static_cast<double>(s.tasks[i].max_ns) / 1e3);
    u64(t + ".overruns", s.tasks[i].overruns);
  }
  text("base.state", base::base_state_name(static_cast<base::BaseState>(s.base_state)));
  u64("base.stop_reasons", s.base_stop_reasons);
  u64("base.commands_sent", s.base_commands_sent);
  u64("base.frames_since_feedback", s.base_frames_since_feedback);
  u64("base.standby_recoveries", s.base_standby_recoveries);
  u64("can.rx_accepted", s.can_rx_accepted);
  u64("can.rx_unknown_id", s.can_rx_unknown_id);
  u64("can.rx_wrong_dlc", s.can_rx_wrong_dlc);
  u64("can.tx_dropped", s.can_tx_dropped);
  if (s.has_bus) {
    for (std::size_t i = 0; i < kCanStatFieldCount; ++i) {
      u64(std::string("can.bus.") + kCanStatFields[i].name, s.bus.*kCanStatFields[i].member);
    }
  }
  u64("link.requests", counters.requests);
  u64("link.bad_frames", counters.bad_frames);
  u64("link.auth_refused", counters.auth_refused);
  u64("link.replays_refused", counters.replays_refused);
  u64("link.commands_accepted", counters.commands_accepted);
  if (!r.ok() || start > all.size()) {
    send_error(peer, f.h, ErrorCode::kBadRequest,
               "status: start " + std::to_string(start) + " is past the " +
                   std::to_string(all.size()) + " entries");
    return;
  }
  // u16 total u16 start u8 n, n x (str name, u8 kind, value)
  std::uint8_t p[link::kMaxPayload];
  core::ByteWriter w(p, sizeof p);
  w.u16(static_cast<std::uint16_t>(all.size()));
  w.u16(static_cast<std::uint16_t>(start));
  w.u8(0);  // patched below
  std::size_t n = 0;
  for (std::size_t i = start; i < all.size() && n < 255; ++i) {
    if (w.size() + link::status_entry_size(all[i]) > sizeof p) break;
    link::encode_status_entry(w, all[i]);
    ++n;
  }
  p[4] = static_cast<std::uint8_t>(n);
  if (!w.ok() || (n == 0 && start < all.size())) {
    send_error(peer, f.h, ErrorCode::kBadRequest, "status entry does not fit in one frame");
    return;
  }
  send(peer, f.h, f.h.type, p, w.size());
}

void HostLinkServer::Impl::on_param_list(const link::FrameView& f, const sockaddr_in& peer) {
  core::ByteReader r(f.payload, f.payload_len);
  const std::size_t start = r.u16();
  if (!r.ok() || start > core::kParamCount) {
    send_error(peer, f.h, ErrorCode::kBadRequest, "param list: bad start index");
    return;
  }
  constexpr std::size_t kPerPage = (link::kMaxPayload - 16) / 10;
  const std::size_t n = std::min(kPerPage, core::kParamCount - start);
  std::uint8_t p[link::kMaxPayload];
  core::ByteWriter w(p, sizeof p);
  w.u32(core::param_table_hash());
  w.u16(static_cast<std::uint16_t>(core::kParamCount));
  w.u16(static_cast<std::uint16_t>(start));
  w.u16(static_cast<std::uint16_t>(n));
  for (std::size_t i = start; i < start + n; ++i) {
    w.u16(core::kParamTable[i].id);
    w.f64(latest.values[i]);
  }
  send(peer, f.h, f.h.type, p, w.size());
}

void HostLinkServer::Impl::on_param_get(const link::FrameView& f, const sockaddr_in& peer) {
  core::ByteReader r(f.payload, f.payload_len);
  const std::uint16_t id = r.u16();
  const std::size_t i = core::param_index(id);
  if (!r.ok() || i == core::kParamCount) {
    send_error(peer, f.h, ErrorCode::kBadRequest,
               "param get: unknown parameter id " + std::to_string(id));
    return;
  }
  std::uint8_t p[16];
  core::ByteWriter w(p, sizeof p);
  w.u16(id);
  w.f64(latest.values[i]);
  send(peer, f.h, f.h.type, p, w.size());
}

void HostLinkServer::Impl::on_log(const link::FrameView& f, const sockaddr_in& peer,
                                  bool log_complete) {
  if (cfg.log_path.empty()) {
    send_error(peer, f.h, ErrorCode::kNoLog, "this harmoni-fw writes no log (start it with --log)");
    return;
  }
  if (log_fd < 0) log_fd = ::open(cfg.log_path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (log_fd < 0 || ::fstat(log_fd, &st) != 0) {
    send_error(peer, f.h, ErrorCode::kNoLog,
               "cannot read the log '" + cfg.log_path + "': " + std::strerror(errno));
    return;
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  core::ByteReader r(f.payload, f.payload_len);
  std::uint8_t p[link::kMaxPayload];
  core::ByteWriter w(p, sizeof p);
  const auto type = static_cast<MsgType>(f.h.type);
  if (type == MsgType::kLogInfo) {
    w.u64(size);
    w.u8(log_complete ? 1 : 0);
    w.str(cfg.log_path.c_str());
  } else if (type == MsgType::kLogRead) {
    const std::uint64_t off = r.u64();
    std::size_t want = r.u16();
    if (!r.ok() || off > size) {
      send_error(peer, f.h, ErrorCode::kBadRequest,
                 "log read at offset " + std::to_string(off) + " but the log has " +
                     std::to_string(size) + " bytes");
      return;
    }
    if (want > link::kLogChunk) want = link::kLogChunk;
    if (want > size - off) want = static_cast<std::size_t>(size - off);
    std::uint8_t chunk[link::kLogChunk];
    const ssize_t got = want ? ::pread(log_fd, chunk, want, static_cast<off_t>(off)) : 0;
    if (got < 0) {
      send_error(peer, f.h, ErrorCode::kNoLog,
                 std::string("log read failed: ") + std::strerror(errno));
      return;
    }
    const auto n = static_cast<std::size_t>(got);
    w.u64(off);
    w.u64(size);
    w.u8(log_complete ? 1 : 0);
    w.u16(static_cast<std::uint16_t>(n));
    w.bytes(chunk, n);
    w.u32(core::crc32(chunk, n));
  } else {
    const std::uint64_t len = r.u64();
    if (!r.ok() || len > size) {
      send_error(
          peer, f.h, ErrorCode::kBadRequest,
          "log CRC over " + std::to_string(len) + " bytes but the log has " + std::to_string(size));
      return;
    }
    std::uint32_t crc = 0;
    std::vector<std::uint8_t> buf(1 << 16);
    for (std::uint64_t at = 0; at < len;) {
      const std::size_t want =
          static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), len - at));
      const ssize_t got = ::pread(log_fd, buf.data(), want, static_cast<off_t>(at));
      if (got <= 0) {
        send_error(peer, f.h, ErrorCode::kNoLog, "log read failed during the CRC");
        return;
      }
      crc = core::crc32(buf.data(), static_cast<std::size_t>(got), crc);
      at += static_cast<std::uint64_t>(got);
    }
    w.u64(len);
    w.u32(crc);
  }
  send(peer, f.h, f.h.type, p, w.size());
}

void HostLinkServer::Impl::on_command(const link::FrameView& f, const sockaddr_in& peer) {
  if (inflight.active) {
    send_error(peer, f.h, ErrorCode::kBusy, "another change is being applied; try again");
    return;
  }
  Command c;
  core::ByteReader r(f.payload, f.payload_len);
  if (static_cast<MsgType>(f.h.type) == MsgType::kParamSet) {
    c.kind = Command::kParams;
    const std::size_t n = r.u8();
    if (!r.ok() || n == 0 || n > core::kMaxParamBatch) {
      send_error(peer, f.h, ErrorCode::kBadRequest,
                 "param set needs 1 to " + std::to_string(core::kMaxParamBatch) +
                     " parameters in one change");
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      core::ParamAssignment a;
      a.id = r.u16();
      const std::uint8_t t = r.u8();
      a.value.value = r.f64();
      if (t > static_cast<std::uint8_t>(core::ParamType::Bool)) {
        send_error(peer, f.h, ErrorCode::kBadRequest, "param set: bad value type");
        return;
      }
      a.value.type = static_cast<core::ParamType>(t);
      c.items.push_back(a);
    }
  } else {
    c.kind = Command::kForce;
    c.force_mode = r.u8();
    if (c.force_mode != 1 && c.force_mode != 2) {
      send_error(peer, f.h, ErrorCode::kBadRequest, "mode force needs nav (1) or manip (2)");
      return;
    }
  }
  if (!r.ok() || r.remaining() != 0) {
    send_error(peer, f.h, ErrorCode::kBadRequest,
               std::string(link::msg_type_name(f.h.type)) + ": malformed request");
    return;
  }
  c.commit_id = next_commit++;
  if (!commands.try_push(c)) {
    send_error(peer, f.h, ErrorCode::kBusy, "command queue full; try again");
    return;
  }
  ++counters.commands_accepted;
  inflight = InFlight{true, c.commit_id, peer, f.h, now_ms() + kAnswerTimeoutMs};
}

void HostLinkServer::Impl::on_ack(const Ack& a) {
  take_values(a.frame, a.values);
  if (!inflight.active || inflight.commit_id != a.commit_id) return;
  inflight.active = false;
  std::uint8_t p[link::kMaxPayload];
  core::ByteWriter w(p, sizeof p);
  w.u32(a.commit_id);
  w.u64(a.frame);
  if (a.kind == Command::kForce) {
    send(inflight.peer, inflight.req, inflight.req.type, p, w.size());
    return;
  }
  char reason[256];
  core::format_param_result(a.result, reason, sizeof reason);
  std::string note;
  if (a.result.ok() && !cfg.param_path.empty()) {
    const std::string err = cfg.param_writer.save(cfg.param_path, a.values);
    note = err.empty() ? "saved to " + cfg.param_path + " (seq " +
                             std::to_string(cfg.param_writer.seq()) + ")"
                       : "applied, but " + err;
    if (!err.empty()) std::fprintf(stderr, "harmoni-fw: %s\n", err.c_str());
  }
  w.u8(static_cast<std::uint8_t>(a.result.status));
  w.u16(a.result.id);
  w.u8(a.result.index);
  w.f64(a.result.value);
  w.str(reason);
  w.str(note.c_str());
  send(inflight.peer, inflight.req, inflight.req.type, p, w.size());
}

}  // namespace harmoni::hal
