// The host link's sessions and the robot's requests (server thread only): authentication, the
// hello cookies and the authenticated slots, the event history behind `ctl watch`, and
// `ctl recover`. The other request handlers are host_link_handlers.cpp.
#include <sodium.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "hal/loop/world.hpp"
#include "hal/posix/host_link_impl.hpp"

namespace harmoni::hal {
namespace {

using link::ErrorCode;
using link::MsgType;
using link_server::kSessionIdleMs;
using link_server::now_ms;
using link_server::Session;

}  // namespace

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
  if (!link::verify_frame(f, *cfg.key)) {
    ++counters.auth_refused;
    send_error(peer, f.h, ErrorCode::kBadMac,
               std::string(what) +
                   " refused: authentication failed, the key does not match the one "
                   "the target was started with (check --key)");
    return false;
  }
  // The frame carries the key: its answer may be larger than it is.
  answer_cap = SIZE_MAX;
  const std::int64_t now = now_ms();
  Session* s = nullptr;
  for (auto& e : sessions) {
    if (e.nonce != 0 && e.nonce == f.h.session) s = &e;
  }
  if (s != nullptr && now - s->last_used_ms > kSessionIdleMs) {
    retired = std::max(retired, static_cast<std::uint32_t>(s->nonce >> 32));
    *s = Session{};
    s = nullptr;
  } else if (s == nullptr && cookie_ok(f.h.session)) {
    s = admit(f.h.session, now);
  }
  if (s == nullptr) {
    ++counters.auth_refused;
    send_error(peer, f.h, ErrorCode::kStaleSession,
               "unknown or expired session: say hello again (harmoni ctl does this itself)");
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

// A hello's nonce is a cookie: u32 issue counter, u32 keyed hash of it. It takes no slot, so a
// flood of hellos evicts nobody; the session gets a slot with its first authenticated command.
std::uint64_t HostLinkServer::Impl::make_cookie() {
  static_assert(sizeof cookie_key == crypto_shorthash_KEYBYTES, "the cookie key is SipHash's");
  if (cookies_issued == UINT32_MAX) {
    // The counter is spent (4e9 hellos): a new cookie key, and every session says hello again
    // (harmoni ctl does that by itself), rather than a wrap that `retired` would refuse forever.
    randombytes_buf(cookie_key, sizeof cookie_key);
    cookies_issued = 0;
    retired = 0;
    for (auto& e : sessions) e = Session{};
  }
  const std::uint32_t n = ++cookies_issued;
  std::uint8_t tag[crypto_shorthash_BYTES];
  crypto_shorthash(tag, reinterpret_cast<const unsigned char*>(&n), sizeof n, cookie_key);
  std::uint32_t t = 0;
  std::memcpy(&t, tag, sizeof t);
  return (static_cast<std::uint64_t>(n) << 32) | t;
}

bool HostLinkServer::Impl::cookie_ok(std::uint64_t nonce) const {
  const auto n = static_cast<std::uint32_t>(nonce >> 32);
  // A cookie at or below `retired` belonged to a session that lost its slot: admitting it again
  // would restart its sequence numbers and let its old packets replay.
  if (n == 0 || n > cookies_issued || n <= retired) return false;
  std::uint8_t tag[crypto_shorthash_BYTES];
  crypto_shorthash(tag, reinterpret_cast<const unsigned char*>(&n), sizeof n, cookie_key);
  std::uint32_t t = 0;
  std::memcpy(&t, tag, sizeof t);
  return t == static_cast<std::uint32_t>(nonce);
}

Session* HostLinkServer::Impl::admit(std::uint64_t nonce, std::int64_t now) {
  // A free slot, else the least recently used authenticated session's.
  Session* slot = &sessions[0];
  for (auto& e : sessions) {
    if (e.nonce == 0) {
      slot = &e;
      break;
    }
    if (e.last_used_ms < slot->last_used_ms) slot = &e;
  }
  if (slot->nonce != 0) retired = std::max(retired, static_cast<std::uint32_t>(slot->nonce >> 32));
  *slot = Session{nonce, 0, now};
  return slot;
}

void HostLinkServer::Impl::on_hello(const link::FrameView& f, const sockaddr_in& peer) {
  // A fresh nonce per hello: replays from an older session (or an older boot) never match.
  std::uint8_t p[32];
  core::ByteWriter w(p, sizeof p);
  w.u64(make_cookie());
  w.u32(core::param_table_hash());
  w.u32(cfg.build_id);
  w.u8(cfg.key != nullptr ? 1 : 0);
  send(peer, f.h, f.h.type, p, w.size());
}

void HostLinkServer::Impl::on_events(const link::FrameView& f, const sockaddr_in& peer) {
  // u64 since -> u64 latest u8 n, n x (u64 seq, u64 frame, u8 kind, u64 value)
  core::ByteReader r(f.payload, f.payload_len);
  const std::uint64_t since = r.u64();
  if (!r.ok()) {
    send_error(peer, f.h, ErrorCode::kBadRequest, "events: the request needs u64 since");
    return;
  }
  std::uint8_t p[link::kMaxPayload];
  core::ByteWriter w(p, sizeof p);
  w.u64(history.latest);
  w.u8(0);  // patched below
  const std::size_t room = payload_room();
  std::size_t n = 0;
  for (std::size_t i = 0; i < history.count && n < 255; ++i) {
    const LinkEvent& e = history.at(i);
    if (e.seq <= since) continue;
    if (w.size() + link::kEventBytes > room) break;
    w.u64(e.seq);
    w.u64(e.frame);
    w.u8(e.kind);
    w.u64(e.value);
    ++n;
  }
  p[8] = static_cast<std::uint8_t>(n);
  send(peer, f.h, f.h.type, p, w.size());
}

std::string HostLinkServer::Impl::still_reason() const {
  const LinkSnapshot& s = latest;
  char b[160];
  if (std::fabs(s.base_v_x_mps) >= kStillBase_mps ||
      std::fabs(s.base_v_yaw_radps) >= kStillBase_radps) {
    std::snprintf(b, sizeof b, "the base is moving (%.3f m/s, %.3f rad/s measured)", s.base_v_x_mps,
                  s.base_v_yaw_radps);
    return b;
  }
  const struct {
    const char* name;
    std::uint32_t lost;
    double dq;
  } arms[] = {{"leader", app::kFaultLraStateLost, s.lra_dq_max_radps},
              {"follower", app::kFaultFraStateLost, s.fra_dq_max_radps}};
  for (const auto& a : arms) {
    if ((s.fault_flags & a.lost) == 0 && a.dq >= kStillArm_radps) {
      std::snprintf(b, sizeof b,
                    "the %s arm is moving (|dq| up to %.3f rad/s, still is below %.2f)", a.name,
                    a.dq, kStillArm_radps);
      return b;
    }
  }
  return {};
}

void HostLinkServer::Impl::on_recover(const link::FrameView& f, const sockaddr_in& peer) {
  if (!link::only_padding(f, 0)) {
    send_error(peer, f.h, ErrorCode::kBadRequest, "recover: malformed request");
    return;
  }
  if (devices == nullptr) {
    send_error(peer, f.h, ErrorCode::kRefused, "nothing to recover: this run has no real devices");
    return;
  }
  if (const std::string why = still_reason(); !why.empty()) {
    send_error(peer, f.h, ErrorCode::kRefused,
               "recover refused: " + why + "; recover only when everything is still");
    return;
  }
  const std::string why = devices->recover();  // may block for seconds: the server thread only
  std::uint8_t p[300];
  core::ByteWriter w(p, sizeof p);
  w.u8(why.empty() ? 1 : 0);
  w.str(why.empty() ? "recovered" : why.c_str());
  send(peer, f.h, f.h.type, p, w.size());
}

}  // namespace harmoni::hal
