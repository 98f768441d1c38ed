#pragma once
// The host link's shared key and message authentication (DESIGN §5). The MAC is libsodium's
// crypto_auth (HMAC-SHA-512-256); nothing here is home-made crypto. The key file holds either
// 32 raw bytes or 64 hex digits (whitespace around them is ignored).
#include <cstddef>
#include <cstdint>
#include <string>

namespace harmoni::hal {

inline constexpr std::size_t kLinkKeyBytes = 32;  // crypto_auth_KEYBYTES
inline constexpr std::size_t kLinkMacBytes = 32;  // crypto_auth_BYTES

class LinkKey {
 public:
  ~LinkKey();
  // Returns "" on success, else a sentence naming the file and what is wrong with it. A key
  // file that group or others may read or write loads, with a warning (warning()).
  std::string load(const std::string& path);
  // After load: "" or a sentence saying the file's mode lets others at the key.
  const std::string& warning() const { return warning_; }
  // For tests and `harmoni ctl keygen`.
  void set(const std::uint8_t (&bytes)[kLinkKeyBytes]);
  bool valid() const { return valid_; }

  void mac(const std::uint8_t* data, std::size_t len, std::uint8_t* out) const;
  bool verify(const std::uint8_t* data, std::size_t len, const std::uint8_t* mac) const;

 private:
  std::uint8_t key_[kLinkKeyBytes]{};
  bool valid_ = false;
  std::string warning_;
};

// sodium_init once; false if libsodium could not initialise (no entropy source).
bool crypto_ready();
// A random non-zero 64-bit value from libsodium's CSPRNG (session nonces).
std::uint64_t random_u64();
// Writes a fresh random key as 64 hex digits, file mode 0600, atomically: into a new temporary
// file beside it, then linked (or renamed) into place, so a failed write leaves nothing at
// `path`. A valid key already there is never replaced; a file there that is not a valid key
// (0 bytes or short: a keygen that failed before atomic writes) is replaced, and `replaced`
// (if given) says so. Anything but a regular file at `path` is refused. Returns "" or the error.
std::string write_new_key(const std::string& path, bool* replaced = nullptr);

}  // namespace harmoni::hal
