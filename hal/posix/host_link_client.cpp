#include "hal/posix/host_link_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/crc32.hpp"

namespace harmoni::hal {
namespace {

using link::MsgType;

std::vector<std::uint8_t> payload_of(std::initializer_list<std::uint8_t> b) { return b; }

class Pack {
 public:
  Pack& u8(std::uint8_t v) { return put(v, 1); }
  Pack& u16(std::uint16_t v) { return put(v, 2); }
  Pack& u64(std::uint64_t v) { return put(v, 8); }
  Pack& f64(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    return put(b, 8);
  }
  std::vector<std::uint8_t> bytes;

 private:
  Pack& put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
};

}  // namespace

HostLinkClient::~HostLinkClient() {
  if (fd_ >= 0) ::close(fd_);
}

std::string HostLinkClient::open(const std::string& endpoint) {
  std::string addr;
  std::uint16_t port = 0;
  std::string err;
  if (!link::parse_endpoint(endpoint, addr, port, err)) return err;
  endpoint_ = addr + ":" + std::to_string(port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return std::string("cannot create a UDP socket: ") + std::strerror(errno);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, addr.c_str(), &a.sin_addr);
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    return "cannot reach " + endpoint_ + ": " + std::strerror(errno);
  }
  return {};
}

std::string HostLinkClient::build(link::MsgType type, const std::vector<std::uint8_t>& payload) {
  link::FrameHeader h;
  h.type = static_cast<std::uint8_t>(type);
  h.session = session_;
  h.seq = ++seq_;
  std::vector<std::uint8_t> out(link::kMaxFrame);
  const bool sign = link::is_command(h.type) && key_ != nullptr;
  // Every request is padded to a full payload, so no answer needs to be larger than its request.
  std::vector<std::uint8_t> padded = payload;
  if (padded.size() < link::kMaxPayload) padded.resize(link::kMaxPayload, 0);
  const std::size_t n = link::encode_frame(h, padded.data(), padded.size(), sign ? key_ : nullptr,
                                           out.data(), out.size());
  if (n == 0) return "request too large for one frame";
  out.resize(n);
  last_sent_ = out;
  return {};
}

std::string HostLinkClient::exchange(const std::vector<std::uint8_t>& frame, std::uint64_t seq,
                                     LinkReply& reply) {
  if (fd_ < 0) return "link not open";
  if (::send(fd_, frame.data(), frame.size(), 0) < 0 && errno != ECONNREFUSED) {
    return "cannot send to " + endpoint_ + ": " + std::strerror(errno);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms_);
  std::uint8_t buf[link::kMaxFrame + 64];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return "timeout";
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n < 0) {
      if (errno == ECONNREFUSED) return "refused";  // ICMP port unreachable: nobody listens
      continue;
    }
    link::FrameView f;
    if (link::decode_frame(buf, static_cast<std::size_t>(n), f) != link::DecodeStatus::kOk) {
      continue;  // a damaged answer: wait for the retry
    }
    if (f.h.seq != seq || (f.h.type & link::kResponseBit) == 0) continue;  // an older answer
    reply = LinkReply{};
    reply.h = f.h;
    reply.payload.assign(f.payload, f.payload + f.payload_len);
    reply.is_error = link::decode_error(f, reply.code, reply.message);
    reply.has_mac = f.mac != nullptr;
    reply.signed_ok = key_ != nullptr && f.mac != nullptr && link::verify_frame(f, *key_);
    return {};
  }
}

std::string HostLinkClient::check_signed(const LinkReply& reply) const {
  // Error answers only refuse; they are shown whatever their MAC says.
  if (key_ == nullptr || reply.is_error || reply.signed_ok) return {};
  if (!reply.has_mac) {
    return "the answer from " + endpoint_ +
           " is not signed: the target runs without --key (or the answer is forged)";
  }
  return "authentication failed: the answer from " + endpoint_ +
         " is signed with another key than --key's (or it is forged)";
}

std::string HostLinkClient::send_raw(const std::vector<std::uint8_t>& frame, std::uint64_t seq,
                                     LinkReply& reply) {
  const std::string e = exchange(frame, seq, reply);
  if (e.empty()) return {};
  return "no answer from " + endpoint_;
}

std::string HostLinkClient::request(link::MsgType type, const std::vector<std::uint8_t>& payload,
                                    LinkReply& reply) {
  const bool command = link::is_command(static_cast<std::uint8_t>(type));
  bool rehello = false;
  for (int attempt = 0; attempt < tries_; ++attempt) {
    if (command && key_ != nullptr && session_ == 0) {
      HelloInfo hi;
      const std::string e = hello(hi);
      if (!e.empty()) return e;
    }
    // Every try is a new frame with a new sequence number: the target refuses repeats.
    std::string e = build(type, payload);
    if (!e.empty()) return e;
    e = exchange(last_sent_, seq_, reply);
    if (e == "refused") {
      return "nothing listens on " + endpoint_ +
             " (connection refused): is harmoni-fw (or harmoni sim) running with --link " +
             endpoint_ + "?";
    }
    if (e.empty()) {
      if (reply.is_error && reply.code == link::ErrorCode::kStaleSession && !rehello) {
        rehello = true;  // the target restarted or forgot us: one fresh handshake
        session_ = 0;
        --attempt;
        continue;
      }
      return check_signed(reply);
    }
  }
  char b[64];
  std::snprintf(b, sizeof b, "%.1f s", tries_ * timeout_ms_ / 1000.0);
  return "no answer from " + endpoint_ + " within " + b + " (" + std::to_string(tries_) +
         " tries): is harmoni-fw (or harmoni sim) running with --link " + endpoint_ + "?";
}

std::string HostLinkClient::hello(HelloInfo& out) {
  LinkReply r;
  const std::uint64_t keep = session_;
  session_ = 0;
  std::string e;
  for (int attempt = 0; attempt < tries_; ++attempt) {
    e = build(MsgType::kHello, {});
    if (!e.empty()) return e;
    e = exchange(last_sent_, seq_, r);
    if (e == "refused") {
      return "nothing listens on " + endpoint_ +
             " (connection refused): is harmoni-fw (or harmoni sim) running with --link " +
             endpoint_ + "?";
    }
    if (e.empty()) break;
  }
  if (!e.empty()) {
    session_ = keep;
    return "no answer from " + endpoint_ + ": is harmoni-fw (or harmoni sim) running with --link " +
           endpoint_ + "?";
  }
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  out.session = rd.u64();
  out.param_table_hash = rd.u32();
  out.build_id = rd.u32();
  out.has_key = rd.u8() != 0;
  if (!rd.ok()) return "malformed hello answer from " + endpoint_;
  // A target without a key answers unsigned (and will refuse commands, saying so).
  if (out.has_key) {
    const std::string why = check_signed(r);
    if (!why.empty()) return why;
  }
  session_ = out.session;
  seq_ = 0;  // sequence numbers count per session
  return {};
}

std::string HostLinkClient::status(std::vector<StatusEntry>& out) {
  out.clear();
  std::size_t total = 1;
  while (out.size() < total) {
    LinkReply r;
    std::string e =
        request(MsgType::kStatus, Pack().u16(static_cast<std::uint16_t>(out.size())).bytes, r);
    if (!e.empty()) return e;
    if (r.is_error) return r.message;
    core::ByteReader rd(r.payload.data(), r.payload.size());
    total = rd.u16();
    const std::size_t start = rd.u16();
    const std::size_t n = rd.u8();
    if (!rd.ok() || start != out.size() || (n == 0 && out.size() < total)) {
      return "malformed status answer from " + endpoint_;
    }
    for (std::size_t i = 0; i < n; ++i) {
      StatusEntry s;
      if (!link::decode_status_entry(rd, s)) break;
      out.push_back(s);
    }
    if (!rd.ok()) return "malformed status answer from " + endpoint_;
  }
  return {};
}

std::string HostLinkClient::param_values(std::uint32_t& table_hash,
                                         std::vector<core::ParamAssignment>& out) {
  out.clear();
  std::size_t total = 1;
  while (out.size() < total) {
    LinkReply r;
    const std::string e =
        request(MsgType::kParamList, Pack().u16(static_cast<std::uint16_t>(out.size())).bytes, r);
    if (!e.empty()) return e;
    if (r.is_error) return r.message;
    core::ByteReader rd(r.payload.data(), r.payload.size());
    table_hash = rd.u32();
    total = rd.u16();
    const std::size_t start = rd.u16();
    const std::size_t n = rd.u16();
    if (!rd.ok() || start != out.size() || (n == 0 && out.size() < total)) {
      return "malformed param list answer from " + endpoint_;
    }
    for (std::size_t i = 0; i < n; ++i) {
      core::ParamAssignment a;
      a.id = rd.u16();
      a.value.value = rd.f64();
      const core::ParamDef* d = core::find_param(a.id);
      a.value.type = d ? d->type : core::ParamType::Float;
      out.push_back(a);
    }
    if (!rd.ok()) return "malformed param list answer from " + endpoint_;
  }
  return {};
}

std::string HostLinkClient::param_set(const std::vector<core::ParamAssignment>& items,
                                      ParamSetReply& out) {
  Pack p;
  p.u8(static_cast<std::uint8_t>(items.size()));
  for (const auto& a : items) {
    p.u16(a.id).u8(static_cast<std::uint8_t>(a.value.type)).f64(a.value.value);
  }
  LinkReply r;
  const std::string e = request(MsgType::kParamSet, p.bytes, r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  out.commit_id = rd.u32();
  out.frame = rd.u64();
  out.result.status = static_cast<core::ParamStatus>(rd.u8());
  out.result.id = rd.u16();
  out.result.index = rd.u8();
  out.result.value = rd.f64();
  char b[256];
  rd.str(b, sizeof b);
  out.reason = b;
  rd.str(b, sizeof b);
  out.note = b;
  out.saved = static_cast<link::SaveStatus>(rd.u8());
  rd.str(b, sizeof b);
  out.save_error = b;
  if (!rd.ok()) return "malformed param set answer from " + endpoint_;
  return {};
}

std::string HostLinkClient::key(std::uint8_t keys, std::uint64_t& frame) {
  LinkReply r;
  const std::string e = request(MsgType::kKey, payload_of({keys}), r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  (void)rd.u32();
  frame = rd.u64();
  return rd.ok() ? std::string() : "malformed key answer from " + endpoint_;
}

std::string HostLinkClient::recover(std::string& message) {
  LinkReply r;
  const std::string e = request(MsgType::kRecover, {}, r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  const bool ok = rd.u8() != 0;
  char b[256];
  rd.str(b, sizeof b);
  if (!rd.ok()) return "malformed recover answer from " + endpoint_;
  message = b;
  return ok ? std::string() : message;
}

std::string HostLinkClient::events(std::uint64_t since, std::uint64_t& latest,
                                   std::vector<LinkEventView>& out) {
  out.clear();
  LinkReply r;
  const std::string e = request(MsgType::kEvents, Pack().u64(since).bytes, r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  latest = rd.u64();
  const std::size_t n = rd.u8();
  for (std::size_t i = 0; i < n && rd.ok(); ++i) {
    LinkEventView v;
    v.seq = rd.u64();
    v.frame = rd.u64();
    v.kind = static_cast<link::EventKind>(rd.u8());
    v.value = rd.u64();
    out.push_back(v);
  }
  return rd.ok() ? std::string() : "malformed events answer from " + endpoint_;
}

std::string HostLinkClient::mode_force(std::uint8_t mode, std::uint64_t& frame) {
  LinkReply r;
  const std::string e = request(MsgType::kModeForce, payload_of({mode}), r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  (void)rd.u32();
  frame = rd.u64();
  return rd.ok() ? std::string() : "malformed mode force answer from " + endpoint_;
}

std::string HostLinkClient::log_info(std::uint64_t& size, bool& complete) {
  LinkReply r;
  const std::string e = request(MsgType::kLogInfo, {}, r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  size = rd.u64();
  complete = rd.u8() != 0;
  return rd.ok() ? std::string() : "malformed log info answer from " + endpoint_;
}

std::string HostLinkClient::log_read(std::uint64_t offset, std::size_t max, LogChunk& out) {
  LinkReply r;
  const std::string e =
      request(MsgType::kLogRead, Pack().u64(offset).u16(static_cast<std::uint16_t>(max)).bytes, r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  out.offset = rd.u64();
  out.size = rd.u64();
  out.complete = rd.u8() != 0;
  const std::size_t n = rd.u16();
  out.bytes.resize(n);
  rd.bytes(out.bytes.data(), n);
  const std::uint32_t crc = rd.u32();
  if (!rd.ok() || out.offset != offset) return "malformed log chunk from " + endpoint_;
  if (core::crc32(out.bytes.data(), n) != crc) {
    return "log chunk at offset " + std::to_string(offset) + " fails its CRC";
  }
  return {};
}

std::string HostLinkClient::log_crc(std::uint64_t length, std::uint32_t& crc) {
  LinkReply r;
  const std::string e = request(MsgType::kLogCrc, Pack().u64(length).bytes, r);
  if (!e.empty()) return e;
  if (r.is_error) return r.message;
  core::ByteReader rd(r.payload.data(), r.payload.size());
  const std::uint64_t len = rd.u64();
  crc = rd.u32();
  return rd.ok() && len == length ? std::string() : "malformed log CRC answer from " + endpoint_;
}

}  // namespace harmoni::hal
