// The host link's request handlers (server thread only): answers no larger than the request,
// status, parameters, commands and their answers, log download. Sessions, events and recovery
// are host_link_sessions.cpp; the real-time half is host_link.cpp.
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
#include "hal/loop/world.hpp"
#include "hal/posix/host_link_impl.hpp"

namespace harmoni::hal {
namespace {

using link::ErrorCode;
using link::MsgType;
using link_server::Ack;
using link_server::Command;
using link_server::InFlight;
using link_server::kAnswerTimeoutMs;
using link_server::kSessionIdleMs;
using link_server::now_ms;
using link_server::Session;

}  // namespace

std::size_t HostLinkServer::Impl::payload_room() const {
  const std::size_t overhead = link::kHeaderSize + (cfg.key != nullptr ? kLinkMacBytes : 0) + 4;
  if (answer_cap == SIZE_MAX) return link::kMaxPayload;
  if (answer_cap <= overhead) return 0;
  return std::min(link::kMaxPayload, answer_cap - overhead);
}

void HostLinkServer::Impl::send(const sockaddr_in& peer, const link::FrameHeader& req,
                                std::uint8_t type, const std::uint8_t* payload, std::size_t len) {
  if (len > payload_room()) {
    // Never more bytes back than came in, for anyone without the key.
    if (type == static_cast<std::uint8_t>(MsgType::kError)) {
      ++counters.unanswered_small;
      return;
    }
    send_error(peer, req, ErrorCode::kBadRequest,
               std::string(link::msg_type_name(req.type)) + ": the answer (" + std::to_string(len) +
                   " payload bytes) would be larger than the request (" +
                   std::to_string(answer_cap) + " bytes): pad requests to " +
                   std::to_string(link::kPaddedFrame) + " bytes as harmoni ctl does");
    return;
  }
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
  // An error is cut to what the request's size allows (u8 code, u8 length, the text).
  const std::size_t room = payload_room();
  if (room < 2) {
    ++counters.unanswered_small;
    return;
  }
  std::uint8_t p[300];
  const std::size_t n =
      link::encode_error(code, msg.substr(0, std::min<std::size_t>(room - 2, 255)), p, sizeof p);
  send(peer, req, static_cast<std::uint8_t>(MsgType::kError), p, n);
}

void HostLinkServer::Impl::handle(const std::uint8_t* buf, std::size_t n, const sockaddr_in& peer,
                                  bool log_complete) {
  answer_cap = n;  // until the request proves it carries the key
  dispatch(buf, n, peer, log_complete);
  answer_cap = SIZE_MAX;
}

void HostLinkServer::Impl::dispatch(const std::uint8_t* buf, std::size_t n, const sockaddr_in& peer,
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
    case MsgType::kEvents:
      on_events(f, peer);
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
  u64("markers_rejected", s.markers_rejected);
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
  u64("link.unanswered_small", counters.unanswered_small);
  // The real devices' lines ("follower: stopped: <libfranka's text>; current_errors: ..."), cut
  // to fit one entry.
  if (devices != nullptr) {
    for (const std::string& line : devices->status_lines()) {
      all.push_back({"device", link::StatusKind::kText, 0, 0.0, line.substr(0, 200)});
    }
  }
  if (!r.ok() || start > all.size()) {
    send_error(peer, f.h, ErrorCode::kBadRequest,
               "status: start " + std::to_string(start) + " is past the " +
                   std::to_string(all.size()) + " entries");
    return;
  }
  // u16 total u16 start u8 n, n x (str name, u8 kind, value); a page fits the request's size.
  std::uint8_t p[link::kMaxPayload];
  core::ByteWriter w(p, payload_room());
  w.u16(static_cast<std::uint16_t>(all.size()));
  w.u16(static_cast<std::uint16_t>(start));
  w.u8(0);  // patched below
  std::size_t n = 0;
  for (std::size_t i = start; i < all.size() && n < 255; ++i) {
    if (w.size() + link::status_entry_size(all[i]) > payload_room()) break;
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
  const std::size_t room = payload_room();
  const std::size_t per_page = room > 10 ? (room - 10) / 10 : 0;
  const std::size_t n = std::min(per_page, core::kParamCount - start);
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
    const std::size_t room = payload_room();
    if (want + 23 > room) want = room > 23 ? room - 23 : 0;  // the request's size bounds it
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
  if (static_cast<MsgType>(f.h.type) == MsgType::kRecover) {
    on_recover(f, peer);
    return;
  }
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
  } else if (static_cast<MsgType>(f.h.type) == MsgType::kKey) {
    c.kind = Command::kKey;
    c.keys = r.u8();
    if (c.keys == 0 || (c.keys & ~(app::kKeyGrasp | app::kKeyDrop)) != 0) {
      send_error(peer, f.h, ErrorCode::kBadRequest, "key needs g (grasp) or o (drop)");
      return;
    }
  } else if (static_cast<MsgType>(f.h.type) == MsgType::kModeForce) {
    c.kind = Command::kForce;
    c.force_mode = r.u8();
    if (c.force_mode != 1 && c.force_mode != 2) {
      send_error(peer, f.h, ErrorCode::kBadRequest, "mode force needs nav (1) or manip (2)");
      return;
    }
  } else {
    char msg[96];
    std::snprintf(msg, sizeof msg, "unknown command type 0x%02x (harmoni and harmoni-fw differ?)",
                  f.h.type);
    send_error(peer, f.h, ErrorCode::kUnknownType, msg);
    return;
  }
  if (!r.ok() || !link::only_padding(f, f.payload_len - r.remaining())) {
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
  if (a.kind != Command::kParams) {
    send(inflight.peer, inflight.req, inflight.req.type, p, w.size());
    return;
  }
  char reason[256];
  core::format_param_result(a.result, reason, sizeof reason);
  std::string note;
  std::string save_error;
  auto saved = link::SaveStatus::kNotPersisted;
  if (a.result.ok() && !cfg.param_path.empty()) {
    save_error = cfg.param_writer.save(cfg.param_path, a.values);
    saved = save_error.empty() ? link::SaveStatus::kSaved : link::SaveStatus::kFailed;
    note =
        save_error.empty()
            ? "saved to " + cfg.param_path + " (seq " + std::to_string(cfg.param_writer.seq()) + ")"
            : "applied on board, but it will not survive a restart: " + save_error;
    if (!save_error.empty()) std::fprintf(stderr, "harmoni-fw: %s\n", save_error.c_str());
  }
  w.u8(static_cast<std::uint8_t>(a.result.status));
  w.u16(a.result.id);
  w.u8(a.result.index);
  w.f64(a.result.value);
  w.str(reason);
  w.str(note.c_str());
  w.u8(static_cast<std::uint8_t>(saved));
  w.str(save_error.c_str());
  send(inflight.peer, inflight.req, inflight.req.type, p, w.size());
}

}  // namespace harmoni::hal
