#include "tests/host/e2e_util.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <vector>

#include "hal/posix/host_link_client.hpp"

namespace harmoni::e2e {

RunResult run_cli(const std::string& args) {
  return run_shell(std::string("timeout 30 ") + HARMONI_CLI_BIN + " " + args + " 2>&1");
}

RunResult run_shell(const std::string& cmd) {
  RunResult r;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string temp_dir() {
  static std::string dir = [] {
    char tmpl[] = "/tmp/harmoni_e2e_XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    return std::string(d ? d : "/tmp");
  }();
  return dir;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

const char* target_name(TargetKind k) { return k == TargetKind::kSim ? "sim" : "firmware"; }

namespace {

// Waits until the target's loop has run `frames` frames (status over the link).
bool wait_for_frames(int port, std::uint64_t frames) {
  hal::HostLinkClient c;
  if (!c.open("127.0.0.1:" + std::to_string(port)).empty()) return false;
  c.set_timeout(200, 1);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < until) {
    std::vector<hal::StatusEntry> st;
    if (c.status(st).empty()) {
      for (const auto& s : st) {
        if (s.name == "frame" && s.u >= frames) return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace

bool Target::start(double seconds, const std::string& extra) {
  static int count = 0;
  out_path_ = temp_dir() + "/" + target_name(kind_) + std::to_string(++count) + ".out";
  std::ostringstream cmd;
  if (kind_ == TargetKind::kSim) {
    cmd << "exec " << HARMONI_CLI_BIN << " sim --quiet --link 127.0.0.1:0 --linger " << seconds
        << " " << extra << " > " << out_path_ << " 2>&1";
  } else {
    cmd << "exec " << HARMONI_FW_BIN << " --synthetic " << seconds << " --link 127.0.0.1:0 "
        << extra << " > " << out_path_ << " 2>&1";
  }
  pid_ = ::fork();
  if (pid_ == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.str().c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  if (pid_ < 0) return false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < until) {
    const std::string out = read_text(out_path_);
    const std::size_t at = out.find("host link on 127.0.0.1:");
    if (at != std::string::npos) {
      port_ = std::atoi(out.c_str() + at + 23);
      return port_ > 0 && wait_for_frames(port_, 300);
    }
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      status_ = st;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int Target::wait(double timeout_s) {
  if (pid_ <= 0) return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  while (std::chrono::steady_clock::now() < until) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      status_ = st;
      return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

int Target::stop() {
  if (pid_ <= 0) return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  ::kill(pid_, SIGTERM);
  int rc = wait(5.0);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    rc = wait(5.0);
  }
  return rc;
}

}  // namespace harmoni::e2e
