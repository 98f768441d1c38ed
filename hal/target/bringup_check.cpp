// harmoni-fw --check: the host checks (kernel, scheduling, memory locking, governors, FCI
// reachability, devices) and the order of all of them. The CAN checks are in bringup_can.cpp.
#include "hal/target/bringup_check.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <pwd.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

namespace harmoni::hal {
namespace {

using L = CheckLevel;

CheckLine line(L level, std::string name, std::string found, std::string fix = "") {
  return CheckLine{level, std::move(name), std::move(found), std::move(fix)};
}

// The file's first line without trailing white space; false when it cannot be read.
bool read_first_line(const std::string& path, std::string& out) {
  std::ifstream f(path);
  if (!f) return false;
  std::getline(f, out);
  while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
  return true;
}

std::string user_name() {
  const passwd* pw = getpwuid(geteuid());
  return pw != nullptr ? pw->pw_name : "$USER";
}

std::string limit_text(rlim_t v) {
  return v == RLIM_INFINITY ? std::string("unlimited") : std::to_string(v);
}

std::string limits_conf_fix() {
  return "add '@realtime - rtprio 99' and '@realtime - memlock unlimited' to "
         "/etc/security/limits.conf, put the user in that group ('sudo groupadd -f realtime && "
         "sudo usermod -aG realtime " +
         user_name() + "') and log in again";
}

}  // namespace

const char* check_level_name(CheckLevel level) {
  switch (level) {
    case L::kOk:
      return "ok";
    case L::kWarn:
      return "warn";
    case L::kFail:
      return "FAIL";
  }
  return "?";
}

std::string format_check_line(const CheckLine& l) {
  char lvl[8];
  std::snprintf(lvl, sizeof lvl, "%-4s", check_level_name(l.level));
  std::string s = std::string(lvl) + "  " + l.name + ": " + l.found;
  if (!l.fix.empty()) s += ". Fix: " + l.fix;
  return s;
}

int check_exit_status(const std::vector<CheckLine>& lines) {
  for (const CheckLine& l : lines) {
    if (l.level == L::kFail) return 1;
  }
  return 0;
}

CheckLine check_rt_kernel(const std::string& root) {
  const std::string path = root + "/sys/kernel/realtime";
  std::string release, v;
  if (!read_first_line(root + "/proc/sys/kernel/osrelease", release)) release = "(unknown)";
  const std::string fix =
      "boot a PREEMPT_RT kernel (Debian: sudo apt install linux-image-rt-amd64, or "
      "linux-image-rt-arm64 on arm64; reboot into it), libfranka refuses to run the arms "
      "without one";
  if (!read_first_line(path, v)) {
    return line(L::kFail, "PREEMPT_RT kernel",
                "no " + path + ": kernel " + release + " is not PREEMPT_RT", fix);
  }
  if (v != "1") {
    return line(L::kFail, "PREEMPT_RT kernel",
                path + " reads '" + v + "', not 1 (kernel " + release + ")", fix);
  }
  return line(L::kOk, "PREEMPT_RT kernel", path + " reads 1 (kernel " + release + ")");
}

RtPermissions probe_rt_permissions(const std::string& root, int priority) {
  RtPermissions p;
  rlimit rl{};
  if (getrlimit(RLIMIT_RTPRIO, &rl) == 0) p.rtprio = rl.rlim_cur;
  if (getrlimit(RLIMIT_MEMLOCK, &rl) == 0) p.memlock = rl.rlim_cur;
  std::ifstream status(root + "/proc/self/status");
  std::string l;
  while (std::getline(status, l)) {
    if (l.rfind("CapEff:", 0) != 0) continue;
    const unsigned long long caps = std::strtoull(l.c_str() + 7, nullptr, 16);
    p.cap_sys_nice = ((caps >> 23) & 1u) != 0;  // CAP_SYS_NICE
    p.cap_ipc_lock = ((caps >> 14) & 1u) != 0;  // CAP_IPC_LOCK
  }
  // The authority: a thread of our own asks for it and ends (its policy ends with it).
  std::thread t([&p, priority] {
    sched_param sp{};
    sp.sched_priority = priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    p.fifo_ok = rc == 0;
    p.fifo_errno = rc;
  });
  t.join();
  return p;
}

CheckLine sched_fifo_line(const RtPermissions& p, int priority) {
  const std::string prio = "SCHED_FIFO at priority " + std::to_string(priority);
  const std::string why = "RLIMIT_RTPRIO " + limit_text(p.rtprio) +
                          (p.cap_sys_nice ? ", CAP_SYS_NICE" : ", no CAP_SYS_NICE");
  if (p.fifo_ok) return line(L::kOk, "SCHED_FIFO", prio + " permitted (" + why + ")");
  return line(L::kFail, "SCHED_FIFO",
              prio + " refused (" + std::strerror(p.fifo_errno) + "; " + why +
                  "): libfranka's control loops and the 1 kHz executive need it",
              limits_conf_fix());
}

CheckLine memlock_line(const RtPermissions& p, std::uint64_t min_bytes) {
  if (p.memlock == RLIM_INFINITY) return line(L::kOk, "memlock", "RLIMIT_MEMLOCK unlimited");
  const std::string mib = std::to_string(p.memlock >> 20) + " MiB";
  if (p.cap_ipc_lock) {
    return line(L::kOk, "memlock", "RLIMIT_MEMLOCK " + mib + ", but CAP_IPC_LOCK lifts it");
  }
  if (p.memlock >= min_bytes) {
    return line(
        L::kOk, "memlock",
        "RLIMIT_MEMLOCK " + mib + " (at least " + std::to_string(min_bytes >> 20) + " MiB)");
  }
  return line(L::kFail, "memlock",
              "RLIMIT_MEMLOCK " + mib + " (" + std::to_string(p.memlock) +
                  " bytes): harmoni-fw could not lock its memory (mlockall), and a page fault "
                  "in a 1 ms cycle is a missed deadline",
              limits_conf_fix());
}

CheckLine check_governors(const std::string& root) {
  const std::string dir = root + "/sys/devices/system/cpu";
  std::map<std::string, std::vector<int>> by_governor;
  int cpus = 0;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() < 4 || n.compare(0, 3, "cpu") != 0 ||
          n.find_first_not_of("0123456789", 3) != std::string::npos) {
        continue;
      }
      std::string g;
      if (!read_first_line(dir + "/" + n + "/cpufreq/scaling_governor", g)) continue;
      by_governor[g].push_back(std::atoi(n.c_str() + 3));
      ++cpus;
    }
    closedir(d);
  }
  if (cpus == 0) {
    return line(L::kWarn, "CPU governor",
                "no cpufreq governor under " + dir +
                    " (no cpufreq driver: a VM, or the firmware sets the clock)",
                "nothing to set here; if the jitter test (harmoni-fw --jitter-test 60) shows "
                "late wake-ups, turn off power saving in the BIOS");
  }
  const auto perf = by_governor.find("performance");
  if (perf != by_governor.end() && static_cast<int>(perf->second.size()) == cpus) {
    return line(L::kOk, "CPU governor", "performance on all " + std::to_string(cpus) + " CPUs");
  }
  std::string found;
  for (auto& [g, list] : by_governor) {
    std::sort(list.begin(), list.end());
    if (!found.empty()) found += "; ";
    found += g + " on cpu";
    for (std::size_t i = 0; i < list.size(); ++i) {
      found += (i == 0 ? "" : ",") + std::to_string(list[i]);
    }
  }
  return line(L::kWarn, "CPU governor", found,
              "echo performance | sudo tee " +
                  std::string("/sys/devices/system/cpu/cpu*/cpufreq/") +
                  "scaling_governor (again after each boot)");
}

CheckLine check_fci(const std::string& arm, const std::string& address, std::uint16_t port,
                    int timeout_ms) {
  const std::string name = "FCI " + arm;
  const std::string where = address + ":" + std::to_string(port);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  if (inet_pton(AF_INET, address.c_str(), &sa.sin_addr) != 1) {
    return line(L::kFail, name, "'" + address + "' is not an IPv4 address");
  }
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return line(L::kFail, name, std::string("socket: ") + std::strerror(errno));
  int err = 0;
  if (connect(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
    err = errno;
    if (err == EINPROGRESS) {
      pollfd pfd{fd, POLLOUT, 0};
      int n = 0;
      do {
        n = poll(&pfd, 1, timeout_ms);
      } while (n < 0 && errno == EINTR);
      socklen_t len = sizeof err;
      if (n == 0) {
        err = ETIMEDOUT;
      } else if (getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0) {
        err = errno;
      }
    }
  }
  close(fd);
  if (err == 0) return line(L::kOk, name, where + " accepts a TCP connection");
  // The usual address of this PC on a Franka's own link: the arm's /24 with host .1.
  std::string pc = address.substr(0, address.rfind('.')) + ".1/24";
  const std::string cabling = "check that the " + arm +
                              "'s controller is on and cabled to this PC, and that this PC has "
                              "an address on its network (e.g. " +
                              pc + "); and devices." + arm + "_fci in the robot file";
  if (err == ECONNREFUSED) {
    return line(L::kFail, name, where + " refused the connection",
                "the controller answers but FCI is not active: in Desk unlock the joints and "
                "activate FCI");
  }
  if (err == ETIMEDOUT) {
    return line(L::kFail, name,
                "no answer from " + where + " within " + std::to_string(timeout_ms) + " ms",
                cabling);
  }
  return line(L::kFail, name, where + ": " + std::strerror(err), cabling);
}

CheckLine check_device(const std::string& name, const std::string& path, const char* group,
                       const std::string& missing_fix) {
  const int fd = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd >= 0) {
    close(fd);
    return line(L::kOk, name, path + " opens for reading and writing");
  }
  const int err = errno;
  if (err == ENOENT || err == ENXIO || err == ENODEV) {
    return line(L::kFail, name, path + ": " + std::strerror(err), missing_fix);
  }
  if (err == EACCES || err == EPERM) {
    return line(L::kFail, name, path + ": " + std::strerror(err),
                std::string("join the group that owns it ('sudo usermod -aG ") + group + " " +
                    user_name() + "') and log in again");
  }
  if (err == EBUSY) {
    return line(L::kFail, name, path + " is busy", "stop the program that holds it");
  }
  return line(L::kFail, name, path + ": " + std::strerror(err));
}

std::vector<CheckLine> run_bringup_check(const RobotDescription& robot, const BringupOptions& opt) {
  std::vector<CheckLine> out;
  out.push_back(check_rt_kernel(opt.root));
  // libfranka's loops under RealtimeConfig::kEnforce take the highest SCHED_FIFO priority.
  const int prio = std::max(sched_get_priority_max(SCHED_FIFO), robot.franka.rt_priority);
  const RtPermissions perm = probe_rt_permissions(opt.root, prio);
  out.push_back(sched_fifo_line(perm, prio));
  out.push_back(memlock_line(perm, opt.memlock_min_bytes));
  out.push_back(check_governors(opt.root));
  const std::string& can = robot.devices.can;
  bool usable = false;
  out.push_back(can_link_line(can, static_cast<std::uint32_t>(robot.devices.can_bitrate),
                              query_can_link(can), &usable));
  out.push_back(usable ? check_hunter(can, opt.hunter_timeout_ms) : hunter_not_tried(can));
  out.push_back(check_fci("leader", robot.devices.leader_fci, opt.fci_port, opt.fci_timeout_ms));
  out.push_back(
      check_fci("follower", robot.devices.follower_fci, opt.fci_port, opt.fci_timeout_ms));
  out.push_back(check_device("lidar serial", robot.devices.lidar_serial, "dialout",
                             "plug in the lidar's USB adapter, or set devices.lidar_serial to "
                             "its device (ls /dev/serial/by-id/)"));
  for (std::size_t i = 0; i < robot.devices.cameras.size(); ++i) {
    out.push_back(check_device("camera " + std::to_string(i + 1), robot.devices.cameras[i], "video",
                               "plug in the camera, or set devices.cameras to its device "
                               "(ls /dev/v4l/by-id/)"));
  }
  return out;
}

}  // namespace harmoni::hal
