#include "hal/posix/host_link_key.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace harmoni::hal {

static_assert(kLinkKeyBytes == crypto_auth_KEYBYTES, "key size follows libsodium");
static_assert(kLinkMacBytes == crypto_auth_BYTES, "MAC size follows libsodium");

namespace {

int hex_digit(int c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

const char* kKeyHint = "make one with: harmoni ctl keygen FILE";

}  // namespace

bool crypto_ready() {
  static const bool ok = sodium_init() >= 0;
  return ok;
}

std::uint64_t random_u64() {
  std::uint64_t v = 0;
  while (v == 0) randombytes_buf(&v, sizeof v);
  return v;
}

LinkKey::~LinkKey() { sodium_memzero(key_, sizeof key_); }

void LinkKey::set(const std::uint8_t (&bytes)[kLinkKeyBytes]) {
  std::memcpy(key_, bytes, sizeof key_);
  valid_ = true;
}

std::string LinkKey::load(const std::string& path) {
  valid_ = false;
  warning_.clear();
  if (!crypto_ready()) return "libsodium could not initialise (no entropy source?)";
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return "cannot read key file '" + path + "': " + std::strerror(errno) + " (" + kKeyHint + ")";
  }
  struct stat st {};
  if (::fstat(::fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
    std::fclose(f);
    return "key file '" + path + "' is not a regular file (" + kKeyHint + ")";
  }
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    warning_ = "key file '" + path + "' has mode " + mode +
               ": group or others can read or change the key (chmod 600 '" + path + "')";
  }
  std::vector<std::uint8_t> raw(257);
  const std::size_t n = std::fread(raw.data(), 1, raw.size(), f);
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) return "cannot read key file '" + path + "': read error";
  raw.resize(n);
  if (n == kLinkKeyBytes) {
    std::memcpy(key_, raw.data(), kLinkKeyBytes);
    sodium_memzero(raw.data(), raw.size());
    valid_ = true;
    return {};
  }
  // Otherwise: 64 hex digits, optionally surrounded by whitespace.
  std::size_t b = 0;
  std::size_t e = n;
  while (b < e && std::isspace(raw[b])) ++b;
  while (e > b && std::isspace(raw[e - 1])) --e;
  if (e - b != 2 * kLinkKeyBytes) {
    sodium_memzero(raw.data(), raw.size());
    return "key file '" + path + "' holds " + std::to_string(n) +
           " bytes; it needs exactly 32 raw bytes or 64 hex digits (" + kKeyHint + ")";
  }
  for (std::size_t i = 0; i < kLinkKeyBytes; ++i) {
    const int hi = hex_digit(raw[b + 2 * i]);
    const int lo = hex_digit(raw[b + 2 * i + 1]);
    if (hi < 0 || lo < 0) {
      sodium_memzero(raw.data(), raw.size());
      sodium_memzero(key_, sizeof key_);
      return "key file '" + path + "' is not 64 hex digits: bad character at position " +
             std::to_string(2 * i + (hi < 0 ? 0 : 1) + 1);
    }
    key_[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  sodium_memzero(raw.data(), raw.size());
  valid_ = true;
  return {};
}

void LinkKey::mac(const std::uint8_t* data, std::size_t len, std::uint8_t* out) const {
  crypto_auth(out, data, len, key_);
}

bool LinkKey::verify(const std::uint8_t* data, std::size_t len, const std::uint8_t* mac) const {
  return valid_ && crypto_auth_verify(mac, data, len, key_) == 0;
}

std::string write_new_key(const std::string& path, bool* replaced) {
  if (replaced != nullptr) *replaced = false;
  if (!crypto_ready()) return "libsodium could not initialise (no entropy source?)";
  // What is at path now: nothing, a valid key (kept), or a damaged one (replaced).
  bool replace = false;
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      return "cannot create key file '" + path + "': something that is not a regular file is there";
    }
    LinkKey existing;
    if (existing.load(path).empty()) {
      return "cannot create key file '" + path +
             "': File exists (refusing to overwrite an existing key)";
    }
    // Shorter than a hex key and not a key: what a failed keygen leaves. Anything longer may be
    // someone's file at a mistyped path: kept.
    if (st.st_size >= static_cast<off_t>(2 * kLinkKeyBytes)) {
      return "cannot create key file '" + path +
             "': a file that is not a key is there (refusing to overwrite it; move it away)";
    }
    replace = true;
  } else if (errno != ENOENT) {
    return "cannot create key file '" + path + "': " + std::strerror(errno);
  }
  std::uint8_t key[kLinkKeyBytes];
  crypto_auth_keygen(key);
  char hex[2 * kLinkKeyBytes + 2];
  sodium_bin2hex(hex, sizeof hex, key, sizeof key);
  sodium_memzero(key, sizeof key);
  std::size_t len = 2 * kLinkKeyBytes;
  hex[len++] = '\n';
  // The temporary: beside path (same file system), new (O_EXCL: never through a planted link).
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".tmp%016llx",
                static_cast<unsigned long long>(random_u64()));
  const std::string tmp = path + suffix;
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0600);
  if (fd < 0) {
    sodium_memzero(hex, sizeof hex);
    return "cannot create key file '" + path + "': " + std::strerror(errno);
  }
  const bool wrote = ::write(fd, hex, len) == static_cast<ssize_t>(len) && ::fsync(fd) == 0;
  sodium_memzero(hex, sizeof hex);
  const int write_errno = errno;
  if (::close(fd) != 0 || !wrote) {
    ::unlink(tmp.c_str());
    return "cannot write key file '" + path + "': " + std::strerror(write_errno) +
           " (nothing was left at that path)";
  }
  // link() refuses when a key appeared at path meanwhile; rename() replaces the damaged one.
  const bool placed =
      replace ? ::rename(tmp.c_str(), path.c_str()) == 0 : ::link(tmp.c_str(), path.c_str()) == 0;
  const int place_errno = errno;
  if (!replace || !placed) ::unlink(tmp.c_str());
  if (!placed) {
    return "cannot create key file '" + path + "': " + std::strerror(place_errno) +
           (place_errno == EEXIST ? " (refusing to overwrite an existing key)" : "");
  }
  if (replaced != nullptr) *replaced = replace;
  return {};
}

}  // namespace harmoni::hal
