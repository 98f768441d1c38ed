#pragma once
// A file written beside its real name (NAME.tmp) and renamed over it once complete, so a failed
// or interrupted write never leaves a half-written file under the real name, nor removes the
// old one. Host side only (stdio).
#include <cstdio>
#include <string>

namespace harmoni::hal {

class AtomicFile {
 public:
  AtomicFile() = default;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  // Opens NAME.tmp for writing. Returns an error message or "".
  std::string open(const std::string& path);
  std::FILE* file() const { return f_; }
  // Flushes, closes and renames NAME.tmp to NAME. Returns an error message or "" (on an error
  // the temporary file is removed and NAME is as it was).
  std::string commit();

 private:
  std::FILE* f_ = nullptr;
  std::string path_, tmp_;
  bool committed_ = false;
};

// The whole of `data` into `path` through an AtomicFile. Returns an error message or "".
std::string write_file_atomically(const std::string& path, const void* data, std::size_t n);

}  // namespace harmoni::hal
