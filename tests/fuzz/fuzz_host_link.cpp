// libFuzzer target for the host link's datagram decoder (hal/posix/host_link_protocol): any
// bytes from the network must decode, or be refused, without a crash or an out-of-bounds read;
// a decoded frame's payload and MAC lie inside the datagram. The MAC check, the Error payload
// and the self-describing status entries are decoded too. Build with clang (tests/fuzz); the
// default suite runs the same entry point through tests/fuzz/mutation_main.cpp.
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/core/byte_codec.hpp"
#include "hal/posix/host_link_key.hpp"
#include "hal/posix/host_link_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni::hal;
  static const LinkKey key = [] {
    (void)crypto_ready();
    std::uint8_t k[kLinkKeyBytes];
    for (std::size_t i = 0; i < kLinkKeyBytes; ++i) k[i] = static_cast<std::uint8_t>(0x40 + i);
    LinkKey l;
    l.set(k);
    return l;
  }();
  link::FrameView f;
  if (link::decode_frame(data, size, f) != link::DecodeStatus::kOk) return 0;
  const std::uint8_t* end = data + size;
  if (f.payload_len > size) __builtin_trap();
  if (f.payload_len > 0 && (f.payload < data || f.payload + f.payload_len > end)) __builtin_trap();
  if (f.mac != nullptr && (f.mac < data || f.mac + kLinkMacBytes > end)) __builtin_trap();
  if (f.mac_covered > size) __builtin_trap();
  (void)verify_frame(f, key);
  link::ErrorCode code{};
  std::string message;
  (void)link::decode_error(f, code, message);
  harmoni::core::ByteReader r(f.payload, f.payload_len);
  link::StatusEntry e;
  while (r.ok() && r.remaining() > 0 && link::decode_status_entry(r, e)) {
  }
  return 0;
}
