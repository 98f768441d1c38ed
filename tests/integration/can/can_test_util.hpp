#pragma once
// Helpers for the SocketCAN integration tests, which run inside the UML guest as root with
// vcan0 up (see run_in_uml.sh): shell commands, a background candump, bounded waits.
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/base/hunter_frames.hpp"
#include "firmware/core/can_frame.hpp"
#include "hal/socketcan/socketcan_bus.hpp"

namespace harmoni::test {

inline std::string can_iface() {
  const char* e = std::getenv("HARMONI_CAN_IFACE");
  return (e != nullptr && *e != '\0') ? e : "vcan0";
}

inline std::string scratch_dir() {
  const char* e = std::getenv("TMPDIR");
  return (e != nullptr && *e != '\0') ? e : "/tmp";
}

// Runs a shell command; returns its exit status (-1 if it did not exit normally).
inline int sh(const std::string& cmd) {
  const int s = std::system(cmd.c_str());
  if (s == -1 || !WIFEXITED(s)) return -1;
  return WEXITSTATUS(s);
}

inline std::vector<std::uint32_t> hunter_ids() {
  return std::vector<std::uint32_t>(base::kBaseToHostIds.begin(), base::kBaseToHostIds.end());
}

inline core::CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> bytes,
                            std::uint8_t flags = 0) {
  core::CanFrame f;
  f.id = id;
  f.flags = flags;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size() && i < 8; ++i) f.data[i] = bytes[i];
  return f;
}

// "111#0096000000000000", the candump -L / cansend notation (upper-case hex).
inline std::string to_cansend(const core::CanFrame& f) {
  char buf[40];
  int n = std::snprintf(buf, sizeof(buf), (f.flags & core::kCanExtended) ? "%08X#" : "%03X#",
                        static_cast<unsigned>(f.id));
  for (std::uint8_t i = 0; i < f.dlc; ++i) {
    n += std::snprintf(buf + n, sizeof(buf) - static_cast<std::size_t>(n), "%02X", f.data[i]);
  }
  return buf;
}

inline void sleep_ms(int ms) { usleep(static_cast<useconds_t>(ms) * 1000u); }

// Polls `done` every millisecond for up to `ms`; true once it holds.
inline bool wait_until(const std::function<bool()>& done, int ms) {
  for (int i = 0; i < ms; ++i) {
    if (done()) return true;
    sleep_ms(1);
  }
  return done();
}

// Receives from `bus` until `want` frames arrived or `ms` passed.
inline std::vector<core::CanFrame> receive_n(hal::SocketCanBus& bus, std::size_t want, int ms) {
  std::vector<core::CanFrame> got;
  wait_until(
      [&] {
        core::CanFrame buf[16];
        const std::size_t n = bus.receive(buf, 16);
        got.insert(got.end(), buf, buf + n);
        return got.size() >= want;
      },
      ms);
  return got;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The path of the executable `name` in this test binary's own folder ("" if there is none).
inline std::string sibling_bin(const char* name) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) return "";
  std::string p(self, static_cast<std::size_t>(n));
  p = p.substr(0, p.rfind('/') + 1) + name;
  return access(p.c_str(), X_OK) == 0 ? p : "";
}

// The shipped robot file with the Hunter on the test's CAN interface, written to the scratch
// folder as `file_name`; returns its path ("" if the shipped file has no `can = "can0"`).
inline std::string robot_on_test_can(const std::string& file_name) {
  std::string text = read_file(std::string(HARMONI_SOURCE_DIR) + "/hal/robot/hunter-panda.toml");
  const std::string from = "can = \"can0\"";
  const auto at = text.find(from);
  if (at == std::string::npos) return "";
  text.replace(at, from.size(), "can = \"" + can_iface() + "\"");
  const std::string path = scratch_dir() + "/" + file_name;
  std::ofstream(path) << text;
  return path;
}

// A child process with stdout to a file (candump), killed on destruction.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& out_path) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
      std::vector<char*> a;
      for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
      a.push_back(nullptr);
      execvp(a[0], a.data());
      _exit(127);
    }
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  bool started() const { return pid_ > 0; }
  // Exit status if it exited within `ms` of wall time, else -1. Wall time, not a count of 1 ms
  // sleeps: in a starved guest each sleep takes far longer than asked.
  int wait_exit(int ms) {
    if (pid_ <= 0) return -1;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    int status = 0;
    for (;;) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      if (std::chrono::steady_clock::now() >= end) return -1;
      sleep_ms(1);
    }
  }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    if (wait_exit(2000) < 0 && pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

// Starts `candump -L IFACE[,filters]` into `path` and waits until it demonstrably listens: a
// probe frame (id `probe_id`) sent through `sender` shows up in its output.
inline bool start_candump(std::unique_ptr<Child>& child, const std::string& path,
                          hal::SocketCanBus& sender, const std::string& filters,
                          std::uint32_t probe_id) {
  std::string arg = can_iface();
  if (!filters.empty()) arg += "," + filters;
  child = std::make_unique<Child>(std::vector<std::string>{"candump", "-L", arg}, path);
  if (!child->started()) return false;
  char probe[8];
  std::snprintf(probe, sizeof(probe), "%03X#", static_cast<unsigned>(probe_id));
  for (int i = 0; i < 200; ++i) {
    sender.send(frame(probe_id, {0xAA}));
    sleep_ms(10);
    if (read_file(path).find(probe) != std::string::npos) return true;
  }
  return false;
}

// The "ID#DATA" tokens of a candump -L log, in order.
inline std::vector<std::string> candump_frames(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream in(log);
  std::string ts, ifc, fr;
  while (in >> ts >> ifc >> fr) out.push_back(fr);
  return out;
}

}  // namespace harmoni::test
