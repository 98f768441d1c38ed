#include "hal/posix/host_link_protocol.hpp"

#include <arpa/inet.h>

#include <cerrno>
#include <cstdlib>

#include "firmware/core/crc32.hpp"

namespace harmoni::hal::link {

bool is_command(std::uint8_t type) {
  return type >= kFirstCommand && type < static_cast<std::uint8_t>(MsgType::kError);
}

const char* msg_type_name(std::uint8_t type) {
  switch (static_cast<MsgType>(type & ~kResponseBit)) {
    case MsgType::kHello:
      return "hello";
    case MsgType::kStatus:
      return "status";
    case MsgType::kParamList:
      return "param list";
    case MsgType::kParamGet:
      return "param get";
    case MsgType::kLogInfo:
      return "log info";
    case MsgType::kLogRead:
      return "log read";
    case MsgType::kLogCrc:
      return "log crc";
    case MsgType::kEvents:
      return "events";
    case MsgType::kParamSet:
      return "param set";
    case MsgType::kModeForce:
      return "mode force";
    case MsgType::kKey:
      return "key";
    case MsgType::kRecover:
      return "recover";
    case MsgType::kError:
      return "error";
  }
  return "unknown";
}

const char* decode_status_text(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kNotOurs:
      return "not a host-link frame";
    case DecodeStatus::kBadVersion:
      return "unsupported host-link protocol version";
    case DecodeStatus::kBadLength:
      return "frame length does not match its payload length";
    case DecodeStatus::kBadCrc:
      return "frame CRC mismatch (corrupted datagram)";
  }
  return "?";
}

std::size_t encode_frame(const FrameHeader& h, const std::uint8_t* payload, std::size_t len,
                         const LinkKey* key, std::uint8_t* out, std::size_t cap) {
  if (len > kMaxPayload) return 0;
  const bool auth = key != nullptr && key->valid();
  core::ByteWriter w(out, cap);
  w.u16(kMagic);
  w.u8(h.version);
  w.u8(h.type);
  w.u8(static_cast<std::uint8_t>(auth ? (h.flags | kFlagAuth) : (h.flags & ~kFlagAuth)));
  w.u64(h.session);
  w.u64(h.seq);
  w.u16(static_cast<std::uint16_t>(len));
  w.bytes(payload, len);
  if (!w.ok()) return 0;
  if (auth) {
    std::uint8_t mac[kLinkMacBytes];
    key->mac(out, w.size(), mac);
    w.bytes(mac, sizeof mac);
  }
  w.u32(core::crc32(out, w.size()));
  return w.ok() ? w.size() : 0;
}

DecodeStatus decode_frame(const std::uint8_t* buf, std::size_t len, FrameView& out) {
  out = FrameView{};
  core::ByteReader r(buf, len);
  if (len < kHeaderSize + 4 || r.u16() != kMagic) return DecodeStatus::kNotOurs;
  out.h.version = r.u8();
  out.h.type = r.u8();
  out.h.flags = r.u8();
  out.h.session = r.u64();
  out.h.seq = r.u64();
  const std::size_t plen = r.u16();
  const std::size_t mac_len = (out.h.flags & kFlagAuth) ? kLinkMacBytes : 0;
  if (len != kHeaderSize + plen + mac_len + 4) return DecodeStatus::kBadLength;
  std::uint32_t crc = 0;
  for (int i = 0; i < 4; ++i) crc |= static_cast<std::uint32_t>(buf[len - 4 + i]) << (8 * i);
  if (core::crc32(buf, len - 4) != crc) return DecodeStatus::kBadCrc;
  // The version is judged only on an intact frame, so a bit flip reads as corruption.
  if (out.h.version != kVersion) return DecodeStatus::kBadVersion;
  out.payload = buf + kHeaderSize;
  out.payload_len = plen;
  out.mac = mac_len ? buf + kHeaderSize + plen : nullptr;
  out.frame = buf;
  out.mac_covered = kHeaderSize + plen;
  return DecodeStatus::kOk;
}

bool only_padding(const FrameView& f, std::size_t used) {
  if (used > f.payload_len) return false;
  for (std::size_t i = used; i < f.payload_len; ++i) {
    if (f.payload[i] != 0) return false;
  }
  return true;
}

bool verify_frame(const FrameView& f, const LinkKey& key) {
  return f.mac != nullptr && key.verify(f.frame, f.mac_covered, f.mac);
}

std::size_t encode_error(ErrorCode code, const std::string& message, std::uint8_t* out,
                         std::size_t cap) {
  core::ByteWriter w(out, cap);
  w.u8(static_cast<std::uint8_t>(code));
  w.str(message.c_str());
  return w.ok() ? w.size() : 0;
}

bool decode_error(const FrameView& f, ErrorCode& code, std::string& message) {
  if (f.h.type != (static_cast<std::uint8_t>(MsgType::kError) | kResponseBit)) return false;
  core::ByteReader r(f.payload, f.payload_len);
  code = static_cast<ErrorCode>(r.u8());
  char buf[256];
  r.str(buf, sizeof buf);
  if (!r.ok()) return false;
  message = buf;
  return true;
}

std::size_t status_entry_size(const StatusEntry& e) {
  return 1 + e.name.size() + 1 + (e.kind == StatusKind::kText ? 1 + e.text.size() : 8);
}

void encode_status_entry(core::ByteWriter& w, const StatusEntry& e) {
  w.str(e.name.c_str());
  w.u8(static_cast<std::uint8_t>(e.kind));
  if (e.kind == StatusKind::kU64) {
    w.u64(e.u);
  } else if (e.kind == StatusKind::kF64) {
    w.f64(e.f);
  } else {
    w.str(e.text.c_str());
  }
}

bool decode_status_entry(core::ByteReader& r, StatusEntry& e) {
  char name[256];
  r.str(name, sizeof name);
  e.name = name;
  e.kind = static_cast<StatusKind>(r.u8());
  if (e.kind == StatusKind::kU64) {
    e.u = r.u64();
  } else if (e.kind == StatusKind::kF64) {
    e.f = r.f64();
  } else {
    char t[256];
    r.str(t, sizeof t);
    e.text = t;
  }
  return r.ok();
}

bool parse_endpoint(const std::string& s, std::string& addr, std::uint16_t& port,
                    std::string& error) {
  const std::size_t colon = s.rfind(':');
  addr = colon == std::string::npos || colon == 0 ? "127.0.0.1" : s.substr(0, colon);
  const std::string p = colon == std::string::npos ? s : s.substr(colon + 1);
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(p.c_str(), &end, 10);
  if (p.empty() || errno != 0 || *end != '\0' || v > 65535) {
    error = "'" + s + "' is not ADDR:PORT (e.g. 127.0.0.1:" + std::to_string(kDefaultPort) + ")";
    return false;
  }
  in_addr a{};
  if (inet_pton(AF_INET, addr.c_str(), &a) != 1) {
    error = "'" + addr + "' is not an IPv4 address (e.g. 127.0.0.1)";
    return false;
  }
  port = static_cast<std::uint16_t>(v);
  return true;
}

}  // namespace harmoni::hal::link
