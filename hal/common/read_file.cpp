#include "hal/common/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace harmoni::hal {
namespace {

template <typename Buf>
std::string read_into(const std::string& path, std::size_t max_bytes, Buf& out,
                      const std::string& noun) {
  out.clear();
  const std::string name = (noun.empty() ? "" : noun + " ") + "'" + path + "'";
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return "cannot open " + name + ": " + std::strerror(errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return "cannot read " + name + ": " + std::strerror(e);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return name + " is " + file_kind(st.st_mode) + ", not a regular file";
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    return name + " has " + std::to_string(st.st_size) + " bytes, more than the " +
           std::to_string(max_bytes) + " this command reads";
  }
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t have = 0;
  while (have < out.size()) {
    const ssize_t n = ::read(fd, &out[have], out.size() - have);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      out.clear();
      return "cannot read " + name + ": " + std::strerror(e);
    }
    if (n == 0) break;  // shrank while we read: take what is there
    have += static_cast<std::size_t>(n);
  }
  out.resize(have);
  ::close(fd);
  return {};
}

}  // namespace

std::string file_kind(unsigned mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISREG(mode)) return "a regular file";
  return "a special file";
}

std::string read_regular_file(const std::string& path, std::size_t max_bytes,
                              std::vector<std::uint8_t>& out, const std::string& noun) {
  return read_into(path, max_bytes, out, noun);
}

std::string read_regular_file(const std::string& path, std::size_t max_bytes, std::string& out,
                              const std::string& noun) {
  return read_into(path, max_bytes, out, noun);
}

}  // namespace harmoni::hal
