#include "hal/common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <random>

#include "hal/common/read_file.hpp"

namespace harmoni::hal {
namespace {

enum class Plan { kReplace, kInPlace };

std::string err_text(const std::string& what, const std::string& path, int e) {
  return what + " '" + path + "': " + std::strerror(e);
}

// How to write `path`: replace `target` (the path, or a symbolic link's resolved target) or
// write `path` in place. Returns "" or why it is refused.
std::string plan_output(const std::string& path, Plan& plan, std::string& target) {
  target = path;
  plan = Plan::kReplace;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return {};
    return err_text("cannot write", path, errno);
  }
  if (S_ISLNK(st.st_mode)) {
    if (::stat(path.c_str(), &st) != 0) {
      return "cannot write '" + path + "': it is a symbolic link to nothing (" +
             std::strerror(errno) + ")";
    }
    if (S_ISREG(st.st_mode)) {
      char buf[PATH_MAX];
      if (::realpath(path.c_str(), buf) == nullptr) return err_text("cannot resolve", path, errno);
      target = buf;
      return {};
    }
  }
  if (S_ISREG(st.st_mode)) return {};
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
    plan = Plan::kInPlace;
    return {};
  }
  return "cannot write '" + path + "': it is " + file_kind(st.st_mode) +
         (S_ISDIR(st.st_mode) ? " (give a file name)" : ", not a file or a character device");
}

// Opens a device or FIFO for writing without waiting for a reader.
std::string open_in_place(const std::string& path, std::FILE*& f) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    if (errno == ENXIO) return "cannot write '" + path + "': it is a FIFO nobody reads";
    return err_text("cannot write", path, errno);
  }
  const int fl = ::fcntl(fd, F_GETFL);
  if (fl >= 0) (void)::fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);  // writes may wait for the reader
  f = ::fdopen(fd, "wb");
  if (f == nullptr) {
    ::close(fd);
    return err_text("cannot write", path, errno);
  }
  return {};
}

std::string dir_of(const std::string& p) {
  const std::size_t slash = p.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : p.substr(0, slash);
}

std::string base_of(const std::string& p) {
  const std::size_t slash = p.rfind('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

}  // namespace

AtomicFile::~AtomicFile() {
  if (f_ != nullptr) std::fclose(f_);
  if (!committed_ && !tmp_.empty()) ::unlink(tmp_.c_str());
}

std::string AtomicFile::open(const std::string& path) {
  path_ = path;
  Plan plan = Plan::kReplace;
  if (std::string e = plan_output(path, plan, target_); !e.empty()) return e;
  if (plan == Plan::kInPlace) {
    in_place_ = true;
    return open_in_place(path, f_);
  }
  if (!target_.empty() && target_.back() == '/') {
    return "cannot write '" + path + "': the name ends in '/' (give a file name)";
  }
  // A fresh name each try; O_EXCL|O_NOFOLLOW: never an existing file, never through a symlink.
  std::random_device rd;
  std::mt19937_64 rng((static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                      static_cast<std::uint64_t>(::getpid()));
  const std::string stem = dir_of(target_) + "/." + base_of(target_) + ".tmp.";
  struct stat old {};
  const bool had_old = ::stat(target_.c_str(), &old) == 0;
  for (int attempt = 0; attempt < 64; ++attempt) {
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%016llx", static_cast<unsigned long long>(rng()));
    const std::string tmp = stem + suffix;
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST) continue;
    if (fd < 0) return err_text("cannot write", path, errno);
    tmp_ = tmp;
    if (had_old) (void)::fchmod(fd, old.st_mode & 07777);  // the replacement keeps the mode
    f_ = ::fdopen(fd, "wb");
    if (f_ == nullptr) {
      ::close(fd);
      return err_text("cannot write", path, errno);
    }
    return {};
  }
  return "cannot write '" + path + "': no free temporary name beside it";
}

std::string AtomicFile::commit() {
  if (f_ == nullptr) return "'" + path_ + "' is not open";
  const bool flushed = std::fflush(f_) == 0;
  const int flush_errno = errno;
  const bool written = flushed && std::ferror(f_) == 0;
  const int close_rc = std::fclose(f_);
  const int close_errno = errno;
  f_ = nullptr;
  if (!written || close_rc != 0) {
    return "writing '" + path_ + "' failed: " +
           std::strerror(!flushed  ? flush_errno
                         : written ? close_errno
                                   : EIO);
  }
  if (in_place_) {
    committed_ = true;
    return {};
  }
  // Something other than a regular file appeared at the name meanwhile: leave it alone.
  struct stat st {};
  if (::lstat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    return "not replacing '" + target_ + "': it became " + file_kind(st.st_mode);
  }
  if (std::rename(tmp_.c_str(), target_.c_str()) != 0) {
    return "cannot rename the temporary over '" + target_ + "': " + std::strerror(errno);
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

std::string open_output_in_place(const std::string& path, std::FILE*& f) {
  f = nullptr;
  Plan plan = Plan::kReplace;
  std::string target;
  if (std::string e = plan_output(path, plan, target); !e.empty()) return e;
  if (plan == Plan::kInPlace) return open_in_place(path, f);
  const int fd =
      ::open(target.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) return err_text("cannot write", path, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return "cannot write '" + path + "': it is not a regular file";
  }
  f = ::fdopen(fd, "wb");
  if (f == nullptr) {
    ::close(fd);
    return err_text("cannot write", path, errno);
  }
  return {};
}

}  // namespace harmoni::hal

namespace harmoni::hal {
namespace {

// `p` with its directory resolved (realpath) and its last name kept; `p` itself when the
// directory does not resolve.
std::string normalised(const std::string& p) {
  char buf[PATH_MAX];
  if (::realpath(p.c_str(), buf) != nullptr) return buf;
  std::string dir = dir_of(p), base = base_of(p);
  if (::realpath(dir.c_str(), buf) != nullptr) dir = buf;
  return dir + "/" + base;
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  struct stat sa {
  }, sb{};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  return normalised(a) == normalised(b);
}

int check_stdout_at_exit(const char* program, int rc) {
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0;
  const int flush_errno = errno;
  const bool earlier = std::ferror(stdout) != 0;  // a write before this one failed
  errno = 0;
  const bool close_failed = std::fclose(stdout) != 0;
  const int close_errno = errno;
  if (!flush_failed && !earlier && !close_failed) return rc;
  const int e = flush_failed ? flush_errno : close_failed ? close_errno : 0;
  std::fprintf(stderr, "%s: writing to standard output failed: %s\n", program,
               e != 0 ? std::strerror(e) : "a write did not complete");
  return rc == 0 ? 1 : rc;
}

}  // namespace harmoni::hal
