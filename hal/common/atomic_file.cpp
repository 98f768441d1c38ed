#include "hal/common/atomic_file.hpp"

#include <cerrno>
#include <cstring>

namespace harmoni::hal {

AtomicFile::~AtomicFile() {
  if (f_ != nullptr) std::fclose(f_);
  if (!committed_ && !tmp_.empty()) std::remove(tmp_.c_str());
}

std::string AtomicFile::open(const std::string& path) {
  path_ = path;
  tmp_ = path + ".tmp";
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (f_ == nullptr) {
    const std::string e = "cannot write '" + tmp_ + "': " + std::strerror(errno);
    tmp_.clear();  // nothing to remove
    return e;
  }
  return {};
}

std::string AtomicFile::commit() {
  if (f_ == nullptr) return "'" + path_ + "' is not open";
  const bool written = std::ferror(f_) == 0;
  const int close_rc = std::fclose(f_);
  const int close_errno = errno;
  f_ = nullptr;
  if (!written || close_rc != 0) {
    return "writing '" + path_ + "' failed: " + std::strerror(written ? close_errno : EIO);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    return "cannot rename '" + tmp_ + "' to '" + path_ + "': " + std::strerror(errno);
  }
  committed_ = true;
  return {};
}

std::string write_file_atomically(const std::string& path, const void* data, std::size_t n) {
  AtomicFile f;
  std::string e = f.open(path);
  if (!e.empty()) return e;
  if (n > 0 && std::fwrite(data, 1, n, f.file()) != n) {
    return "writing '" + path + "' failed: " + std::strerror(errno);
  }
  return f.commit();
}

}  // namespace harmoni::hal
