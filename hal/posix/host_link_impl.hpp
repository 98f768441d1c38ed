#pragma once
// Private to the host link's files: the state the real-time half (host_link.cpp: the frame
// hooks, the server thread, the rings) and the request handlers (host_link_handlers.cpp: one
// function per request type, log download; host_link_sessions.cpp: authentication, sessions,
// events, recovery) share.
#include <netinet/in.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/posix/host_link.hpp"

namespace harmoni::hal {
namespace link_server {

using link::ErrorCode;
using link::MsgType;

constexpr std::uint32_t kFirstCommitId = 0x40000000u;  // apart from replayed/synthetic ids
constexpr std::int64_t kSessionIdleMs = 120000;
constexpr std::int64_t kAnswerTimeoutMs = 500;

inline std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Command {
  enum Kind : std::uint8_t { kParams, kForce, kKey } kind = kParams;
  std::uint32_t commit_id = 0;
  core::FixedVector<core::ParamAssignment, core::kMaxParamBatch> items;
  std::uint8_t force_mode = 0;
  std::uint8_t keys = 0;
};

struct Ack {
  Command::Kind kind = Command::kParams;
  std::uint32_t commit_id = 0;
  std::uint64_t frame = 0;
  core::ParamResult result;
  double values[core::kParamCount]{};
};

// An authenticated session's slot (nonce 0: free).
struct Session {
  std::uint64_t nonce = 0;
  std::uint64_t last_seq = 0;
  std::int64_t last_used_ms = 0;
};

// The events the server thread keeps for `events` requests, oldest first.
struct EventHistory {
  LinkEvent e[HostLinkServer::kEventHistory]{};
  std::size_t head = 0;  // the oldest
  std::size_t count = 0;
  std::uint64_t latest = 0;  // the newest seq the real-time side gave out (gaps: ring full)
  void push(const LinkEvent& ev);
  const LinkEvent& at(std::size_t i) const { return e[(head + i) % HostLinkServer::kEventHistory]; }
};

// The request waiting for the firmware's answer.
struct InFlight {
  bool active = false;
  std::uint32_t commit_id = 0;
  sockaddr_in peer{};
  link::FrameHeader req;
  std::int64_t deadline_ms = 0;
};

}  // namespace link_server

struct HostLinkServer::Impl {
  using Command = link_server::Command;
  using Ack = link_server::Ack;
  using Session = link_server::Session;
  using InFlight = link_server::InFlight;
  using EventHistory = link_server::EventHistory;

  HostLinkConfig cfg;
  int fd = -1;
  // Real-time <-> server thread.
  core::SpscRing<Command, 8> commands;
  core::SpscRing<Ack, 8> acks;
  core::SpscRing<LinkSnapshot, 8> snapshots;
  core::SpscRing<LinkEvent, 64> events;
  // Real-time side only.
  Command held;  // popped but not yet placed (the frame already carried a commit)
  bool holding = false;
  std::uint32_t placed_commit = 0;
  Command::Kind placed_kind = Command::kParams;
  bool placed = false;
  std::uint64_t notifications = 0;
  bool primed = false;  // the previous frame's mode, faults and base state are known
  std::uint8_t prev_mode = 0;
  std::uint32_t prev_faults = 0;
  std::uint8_t prev_base = 0;
  std::uint64_t event_seq = 0;
  // Server thread only.
  LinkSnapshot latest;
  std::vector<std::string> task_names;
  Session sessions[kSessions];
  std::uint8_t cookie_key[16]{};     // keys the hello cookies (per boot)
  std::uint32_t cookies_issued = 0;  // the counter in the newest cookie
  std::uint32_t retired = 0;         // cookies up to this counter are never admitted again
  EventHistory history;
  Devices* devices = nullptr;
  // The largest answer this request may get: the request's own length unless it is an
  // authenticated command (no amplification for anyone without the key).
  std::size_t answer_cap = SIZE_MAX;
  InFlight inflight;
  std::uint32_t next_commit = link_server::kFirstCommitId;
  LinkCounters counters;
  int log_fd = -1;

  void handle(const std::uint8_t* buf, std::size_t n, const sockaddr_in& peer, bool log_complete);
  void dispatch(const std::uint8_t* buf, std::size_t n, const sockaddr_in& peer, bool log_complete);
  void send(const sockaddr_in& peer, const link::FrameHeader& req, std::uint8_t type,
            const std::uint8_t* payload, std::size_t len);
  void send_error(const sockaddr_in& peer, const link::FrameHeader& req, link::ErrorCode code,
                  const std::string& msg);
  bool authenticate(const link::FrameView& f, const sockaddr_in& peer);
  std::uint64_t make_cookie();
  bool cookie_ok(std::uint64_t nonce) const;
  Session* admit(std::uint64_t nonce, std::int64_t now);
  // The payload bytes an answer may carry under answer_cap.
  std::size_t payload_room() const;
  void on_events(const link::FrameView& f, const sockaddr_in& peer);
  void on_recover(const link::FrameView& f, const sockaddr_in& peer);
  std::string still_reason() const;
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

}  // namespace harmoni::hal
