#pragma once
// Host-link frames (DESIGN §5), pure encode/decode shared by harmoni-fw and `harmoni ctl`.
//
//   frame := u16 magic 0x4C48 ("HL") u8 version u8 type u8 flags u64 session u64 seq
//            u16 payload_len payload [mac: 32 bytes if flags & kFlagAuth] u32 crc32(all before)
//
// All integers little-endian. The MAC (crypto_auth, HMAC-SHA-512-256) covers every byte before
// it, so type, session and sequence number are authenticated with the payload. A command that
// changes anything (type >= kFirstCommand) must carry a MAC, a session nonce the server issued
// in answer to a hello, and a sequence number above the last one it accepted in that session;
// anything else is refused with an Error frame saying why. A response echoes the request's
// type | 0x80, session and seq; when the target has a key, every answer carries a MAC too, and
// a client holding the key accepts no unsigned or badly signed answer (error frames excepted:
// they change nothing and are shown as they are).
//
// Payloads (request -> answer):
//   hello       -                      -> u64 session_nonce u32 param_table_hash u32 build_id
//                                         u8 has_key
//   status      [u16 start]            -> u16 total u16 start u8 n,
//                                         n x (str name, u8 kind, u64 | f64 | str value)
//   param list  u16 start              -> u32 table_hash u16 total u16 start u16 n,
//                                         n x (u16 id, f64 value)
//   param get   u16 id                 -> u16 id f64 value
//   log info    -                      -> u64 size u8 complete str path
//   log read    u64 offset u16 max     -> u64 offset u64 size u8 complete u16 n bytes[n]
//                                         u32 crc32(bytes)
//   log crc     u64 length             -> u64 length u32 crc32(log[0, length))
//   param set*  u8 n, n x (u16 id, u8 type, f64 value)
//                                      -> u32 commit u64 frame u8 status u16 id u8 index
//                                         f64 value str reason str note
//   events      u64 since              -> u64 latest u8 n, n x (u64 seq, u64 frame, u8 EventKind,
//                                         u64 value): the events after `since` that are still
//                                         kept (since = ~0: none, only the latest seq)
//   param set*  ...                       ... u8 saved (SaveStatus) str save_error
//   mode force* u8 mode (1 nav, 2 manip) -> u32 commit u64 frame
//   key*        u8 keys (OperatorKey bits) -> u32 commit u64 frame
//   recover*    -                      -> u8 ok str message
//   error       (answer only)          u8 ErrorCode str message
// (* authenticated commands)
//
// No amplification: an answer to anything but an authenticated command is never larger than
// the request it answers. The client pads every request to kPaddedFrame bytes (zeros after the
// payload's fields, inside the payload), so every answer fits; a shorter request gets a shorter
// answer (status and param list pages shrink to fit, an error message is cut to fit) or, when
// not even an error fits, none at all.
//
// Sessions: the nonce a hello answers is a cookie (an issue counter and a keyed hash of it), so
// a hello takes no slot on the target; a session gets one of the kSessions slots only with its
// first authenticated command, and only another authenticated session can take that slot.
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/core/byte_codec.hpp"
#include "hal/posix/host_link_key.hpp"

namespace harmoni::hal::link {

inline constexpr std::uint16_t kMagic = 0x4C48;
// 2: paged status, signed answers; 3: padded requests, events, key, recover, save status
inline constexpr std::uint8_t kVersion = 3;
inline constexpr std::uint8_t kFlagAuth = 0x01;
inline constexpr std::size_t kHeaderSize = 2 + 1 + 1 + 1 + 8 + 8 + 2;
inline constexpr std::size_t kMaxPayload = 1400;
inline constexpr std::size_t kMaxFrame = kHeaderSize + kMaxPayload + kLinkMacBytes + 4;
// Every request the client sends is this long (its payload padded with zeros).
inline constexpr std::size_t kPaddedFrame = kHeaderSize + kMaxPayload + 4;
inline constexpr std::size_t kLogChunk = 1024;  // log bytes per LogRead answer
inline constexpr std::uint16_t kDefaultPort = 47800;

enum class MsgType : std::uint8_t {
  kHello = 0x01,
  kStatus = 0x02,
  kParamList = 0x03,
  kParamGet = 0x04,
  kLogInfo = 0x05,
  kLogRead = 0x06,
  kLogCrc = 0x07,
  kEvents = 0x08,
  kParamSet = 0x20,  // commands from here on: authenticated
  kModeForce = 0x21,
  kKey = 0x22,
  kRecover = 0x23,
  kError = 0x7F,
};
inline constexpr std::uint8_t kFirstCommand = 0x20;
inline constexpr std::uint8_t kResponseBit = 0x80;

bool is_command(std::uint8_t type);
const char* msg_type_name(std::uint8_t type);

enum class ErrorCode : std::uint8_t {
  kBadFrame = 1,
  kBadVersion,
  kUnknownType,
  kBadRequest,
  kNeedsAuth,
  kNoKey,
  kBadMac,
  kStaleSession,
  kReplay,
  kBusy,
  kNoAnswer,
  kNoLog,
  kRefused,  // the command is understood but refused now (recover while moving)
};

// What an `events` answer carries: a change the real-time side saw, with its frame.
enum class EventKind : std::uint8_t {
  kMode = 1,          // value: the new modes::Mode
  kNotification = 2,  // value: app::Notification
  kFaults = 3,        // value: the new fault flags
  kBase = 4,          // value: the new base::BaseState
};
inline constexpr std::size_t kEventBytes = 8 + 8 + 1 + 8;

// Whether a param set's accepted change reached the parameter file.
enum class SaveStatus : std::uint8_t {
  kNotPersisted = 0,  // the target runs without --params
  kSaved = 1,
  kFailed = 2,  // applied on board, but it will not survive a restart
};

struct FrameHeader {
  std::uint8_t version = kVersion;
  std::uint8_t type = 0;
  std::uint8_t flags = 0;
  std::uint64_t session = 0;
  std::uint64_t seq = 0;
};

// A decoded frame pointing into the caller's buffer.
struct FrameView {
  FrameHeader h;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_len = 0;
  const std::uint8_t* mac = nullptr;  // null if the frame carries none
  const std::uint8_t* frame = nullptr;
  std::size_t mac_covered = 0;  // bytes the MAC covers (header + payload)
};

enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kNotOurs,  // too short or no magic: not a host-link frame, ignored without answer
  kBadVersion,
  kBadLength,
  kBadCrc,
};
const char* decode_status_text(DecodeStatus s);

// Encodes a frame; signs it when `key` is given. Returns its length, 0 if it does not fit.
std::size_t encode_frame(const FrameHeader& h, const std::uint8_t* payload, std::size_t len,
                         const LinkKey* key, std::uint8_t* out, std::size_t cap);
DecodeStatus decode_frame(const std::uint8_t* buf, std::size_t len, FrameView& out);
bool verify_frame(const FrameView& f, const LinkKey& key);
// True if the payload's bytes from `used` on are the client's zero padding.
bool only_padding(const FrameView& f, std::size_t used);

// Payload of an Error frame: u8 code, str message.
std::size_t encode_error(ErrorCode code, const std::string& message, std::uint8_t* out,
                         std::size_t cap);
bool decode_error(const FrameView& f, ErrorCode& code, std::string& message);

// Status answers are self-describing (name, kind, value) so fields can be added as the
// controller grows without a protocol change.
enum class StatusKind : std::uint8_t { kU64 = 0, kF64 = 1, kText = 2 };

// One status entry: a name and a value of its kind.
struct StatusEntry {
  std::string name;
  StatusKind kind = StatusKind::kU64;
  std::uint64_t u = 0;
  double f = 0.0;
  std::string text;
};
// Its encoded size, and the entry in and out of a status answer (str name, u8 kind, value).
std::size_t status_entry_size(const StatusEntry& e);
void encode_status_entry(core::ByteWriter& w, const StatusEntry& e);
bool decode_status_entry(core::ByteReader& r, StatusEntry& e);

// "ADDR:PORT", ":PORT" or "PORT" (address defaults to 127.0.0.1). IPv4 only.
bool parse_endpoint(const std::string& s, std::string& addr, std::uint16_t& port,
                    std::string& error);

}  // namespace harmoni::hal::link
