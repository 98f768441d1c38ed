// harmoni-fw --check (hal/target/bringup_check): each check against a fake /sys and /proc tree,
// a TCP listener on loopback, a pty as the serial device, rtnetlink on lo, the lines' order and
// the exit statuses, also through the binary.
#include "hal/target/bringup_check.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sched.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "hal/robot/robot_description.hpp"

namespace harmoni::hal {
namespace {

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// A fresh directory tree; files written with their parent directories.
class FakeRoot {
 public:
  FakeRoot() {
    const char* t = std::getenv("TMPDIR");
    std::string tmpl = std::string(t != nullptr && *t != '\0' ? t : "/tmp") + "/bringupXXXXXX";
    dir_ = mkdtemp(tmpl.data()) != nullptr ? tmpl : "";
  }
  ~FakeRoot() {
    const std::string cmd = "rm -rf '" + dir_ + "'";
    if (!dir_.empty()) {
      EXPECT_EQ(std::system(cmd.c_str()), 0);
    }
  }
  void write(const std::string& rel, const std::string& text) const {
    std::string path = dir_;
    std::size_t at = 1;
    while ((at = rel.find('/', at)) != std::string::npos) {
      mkdir((dir_ + rel.substr(0, at)).c_str(), 0755);
      ++at;
    }
    std::ofstream(path + rel) << text;
  }
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
};

// A listening TCP socket on 127.0.0.1 at a port the kernel picked.
struct Listener {
  int fd = -1;
  std::uint16_t port = 0;
  Listener() {
    fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && listen(fd, 4) == 0 &&
        getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
      port = ntohs(a.sin_port);
    }
  }
  ~Listener() { close(fd); }
};

// A port nobody listens on: bound once, then closed.
std::uint16_t closed_port() {
  Listener l;
  const std::uint16_t p = l.port;
  return p;
}

// A pty's follower side: a terminal device that opens like a serial port.
struct Pty {
  int leader = -1;
  std::string path;
  Pty() {
    leader = posix_openpt(O_RDWR | O_NOCTTY);
    if (leader >= 0 && grantpt(leader) == 0 && unlockpt(leader) == 0) path = ptsname(leader);
  }
  ~Pty() { close(leader); }
};

TEST(BringupCheck, RtKernelReadsSysKernelRealtime) {
  FakeRoot root;
  root.write("/proc/sys/kernel/osrelease", "6.1.0-28-rt-amd64\n");
  CheckLine l = check_rt_kernel(root.path());
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_EQ(l.found, "no " + root.path() +
                         "/sys/kernel/realtime: kernel 6.1.0-28-rt-amd64 is "
                         "not PREEMPT_RT");
  EXPECT_TRUE(has(l.fix, "linux-image-rt-amd64")) << l.fix;
  EXPECT_TRUE(has(l.fix, "linux-image-rt-arm64")) << l.fix;
  root.write("/sys/kernel/realtime", "0\n");
  l = check_rt_kernel(root.path());
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_TRUE(has(l.found, "realtime reads '0', not 1")) << l.found;
  root.write("/sys/kernel/realtime", "1\n");
  l = check_rt_kernel(root.path());
  EXPECT_EQ(l.level, CheckLevel::kOk);
  EXPECT_EQ(l.found, root.path() + "/sys/kernel/realtime reads 1 (kernel 6.1.0-28-rt-amd64)");
  EXPECT_EQ(l.fix, "");
}

TEST(BringupCheck, GovernorsMustAllBePerformance) {
  FakeRoot root;
  const std::string cpu = "/sys/devices/system/cpu/";
  root.write(cpu + "cpuidle/current_driver", "none\n");  // not a CPU
  CheckLine l = check_governors(root.path());
  EXPECT_EQ(l.level, CheckLevel::kWarn);
  EXPECT_TRUE(has(l.found, "no cpufreq governor")) << l.found;
  root.write(cpu + "cpu0/cpufreq/scaling_governor", "performance\n");
  root.write(cpu + "cpu1/cpufreq/scaling_governor", "performance\n");
  l = check_governors(root.path());
  EXPECT_EQ(l.level, CheckLevel::kOk);
  EXPECT_EQ(l.found, "performance on all 2 CPUs");
  root.write(cpu + "cpu10/cpufreq/scaling_governor", "powersave\n");
  root.write(cpu + "cpu2/cpufreq/scaling_governor", "powersave\n");
  l = check_governors(root.path());
  EXPECT_EQ(l.level, CheckLevel::kWarn);
  EXPECT_EQ(l.found, "performance on cpu0,1; powersave on cpu2,10");
  EXPECT_TRUE(has(l.fix,
                  "echo performance | sudo tee /sys/devices/system/cpu/cpu*/cpufreq/"
                  "scaling_governor"))
      << l.fix;
}

TEST(BringupCheck, SchedFifoRefusedPrintsTheLimitsConfLines) {
  RtPermissions p;
  p.fifo_ok = true;
  p.rtprio = 99;
  CheckLine l = sched_fifo_line(p, 99);
  EXPECT_EQ(l.level, CheckLevel::kOk);
  EXPECT_EQ(l.found, "SCHED_FIFO at priority 99 permitted (RLIMIT_RTPRIO 99, no CAP_SYS_NICE)");
  p.fifo_ok = false;
  p.fifo_errno = EPERM;
  p.rtprio = 0;
  l = sched_fifo_line(p, 99);
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_TRUE(has(l.found, "refused (Operation not permitted; RLIMIT_RTPRIO 0")) << l.found;
  for (const char* want :
       {"'@realtime - rtprio 99'", "'@realtime - memlock unlimited'", "/etc/security/limits.conf",
        "groupadd -f realtime", "usermod -aG realtime "}) {
    EXPECT_TRUE(has(l.fix, want)) << want << " in " << l.fix;
  }
}

TEST(BringupCheck, MemlockUnlimitedOrLargeEnoughOrCapIpcLock) {
  RtPermissions p;
  p.memlock = RLIM_INFINITY;
  EXPECT_EQ(memlock_line(p, 256u << 20).level, CheckLevel::kOk);
  p.memlock = 8u << 20;
  CheckLine l = memlock_line(p, 256u << 20);
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_TRUE(has(l.found, "RLIMIT_MEMLOCK 8 MiB")) << l.found;
  EXPECT_TRUE(has(l.fix, "'@realtime - memlock unlimited'")) << l.fix;
  p.cap_ipc_lock = true;
  EXPECT_EQ(memlock_line(p, 256u << 20).level, CheckLevel::kOk);
  p.cap_ipc_lock = false;
  p.memlock = 512u << 20;
  l = memlock_line(p, 256u << 20);
  EXPECT_EQ(l.level, CheckLevel::kOk);
  EXPECT_EQ(l.found, "RLIMIT_MEMLOCK 512 MiB (at least 256 MiB)");
}

TEST(BringupCheck, ProbeReadsCapabilitiesFromProcAndTriesFifoOnAThread) {
#ifdef HARMONI_UNDER_QEMU_USER
  GTEST_SKIP() << "threads, netlink and CAN sockets hang or are untranslated under qemu-user";
#endif
  FakeRoot root;
  root.write("/proc/self/status", "Name:\tx\nCapEff:\t0000000000804000\n");
  RtPermissions p = probe_rt_permissions(root.path(), 1);
  EXPECT_TRUE(p.cap_sys_nice);
  EXPECT_TRUE(p.cap_ipc_lock);
  EXPECT_EQ(p.fifo_ok, p.fifo_errno == 0);
  root.write("/proc/self/status", "Name:\tx\nCapEff:\t0000000000000000\n");
  p = probe_rt_permissions(root.path(), 1);
  EXPECT_FALSE(p.cap_sys_nice);
  EXPECT_FALSE(p.cap_ipc_lock);
  // The trial thread is gone with its policy: this thread still runs SCHED_OTHER.
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

TEST(BringupCheck, FciReachableOnlyWhereSomethingListens) {
#ifdef HARMONI_UNDER_QEMU_USER
  GTEST_SKIP() << "threads, netlink and CAN sockets hang or are untranslated under qemu-user";
#endif
  Listener listener;
  ASSERT_NE(listener.port, 0);
  CheckLine l = check_fci("leader", "127.0.0.1", listener.port, 1000);
  EXPECT_EQ(l.level, CheckLevel::kOk) << l.found;
  EXPECT_EQ(l.found, "127.0.0.1:" + std::to_string(listener.port) + " accepts a TCP connection");
  const std::uint16_t closed = closed_port();
  l = check_fci("follower", "127.0.0.1", closed, 1000);
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_EQ(l.found, "127.0.0.1:" + std::to_string(closed) + " refused the connection");
  EXPECT_TRUE(has(l.fix, "activate FCI")) << l.fix;
}

TEST(BringupCheck, DevicesMustOpen) {
  Pty pty;
  ASSERT_FALSE(pty.path.empty());
  CheckLine l = check_device("lidar serial", pty.path, "dialout", "plug it in");
  EXPECT_EQ(l.level, CheckLevel::kOk) << l.found;
  l = check_device("camera 1", "/dev/harmoni-no-such-camera", "video", "plug it in");
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_EQ(l.found, "/dev/harmoni-no-such-camera: No such file or directory");
  EXPECT_EQ(l.fix, "plug it in");
}

TEST(BringupCheck, CanInterfaceOverRtnetlink) {
#ifdef HARMONI_UNDER_QEMU_USER
  GTEST_SKIP() << "threads, netlink and CAN sockets hang or are untranslated under qemu-user";
#endif
  CanLinkInfo lo = query_can_link("lo");
  EXPECT_EQ(lo.error, "");
  EXPECT_TRUE(lo.exists);
  EXPECT_TRUE(lo.up);
  bool usable = true;
  CheckLine l = can_link_line("lo", 500000, lo, &usable);
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_FALSE(usable);
  EXPECT_EQ(l.found, "lo is not a CAN interface (kind 'none')");
  const CanLinkInfo none = query_can_link("nocan7");
  EXPECT_EQ(none.error, "");
  EXPECT_FALSE(none.exists);
  l = can_link_line("nocan7", 500000, none, &usable);
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_EQ(l.found, "no interface nocan7");
  EXPECT_TRUE(has(l.fix, "sudo ip link set nocan7 up type can bitrate 500000")) << l.fix;
  EXPECT_EQ(hunter_not_tried("nocan7").level, CheckLevel::kFail);
}

TEST(BringupCheck, CanLineFromWhatTheKernelReports) {
  CanLinkInfo i;
  i.exists = true;
  i.kind = "can";
  bool usable = true;
  CheckLine l = can_link_line("can0", 500000, i, &usable);  // down
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_FALSE(usable);
  EXPECT_EQ(l.fix, "sudo ip link set can0 up type can bitrate 500000");
  i.up = true;
  i.bitrate = 500000;
  i.state = 0;  // CAN_STATE_ERROR_ACTIVE
  l = can_link_line("can0", 500000, i, &usable);
  EXPECT_EQ(l.level, CheckLevel::kOk);
  EXPECT_TRUE(usable);
  EXPECT_EQ(l.found, "can0 is up at 500000 bit/s (error-active)");
  i.state = 2;  // CAN_STATE_ERROR_PASSIVE
  EXPECT_EQ(can_link_line("can0", 500000, i, &usable).level, CheckLevel::kWarn);
  i.state = 3;  // CAN_STATE_BUS_OFF
  EXPECT_EQ(can_link_line("can0", 500000, i, &usable).level, CheckLevel::kFail);
  i.state = 0;
  i.bitrate = 250000;
  l = can_link_line("can0", 500000, i, &usable);
  EXPECT_EQ(l.level, CheckLevel::kFail);
  EXPECT_TRUE(has(l.found, "up at 250000 bit/s (error-active), the Hunter talks at 500000"));
  i.kind = "vcan";
  i.bitrate = 0;
  i.state = -1;
  l = can_link_line("vcan0", 500000, i, &usable);
  EXPECT_EQ(l.level, CheckLevel::kWarn);
  EXPECT_TRUE(usable);
  EXPECT_TRUE(has(l.found, "virtual (vcan): it has no bit rate")) << l.found;
}

RobotDescription loopback_robot(const std::string& serial) {
  RobotDescription r = builtin_robot();
  r.devices.leader_fci = "127.0.0.1";
  r.devices.follower_fci = "127.0.0.1";
  r.devices.can = "lo";
  r.devices.lidar_serial = serial;
  r.devices.cameras = {serial, "/dev/harmoni-no-such-camera"};
  return r;
}

TEST(BringupCheck, EveryCheckInOrderAndTheExitStatus) {
#ifdef HARMONI_UNDER_QEMU_USER
  GTEST_SKIP() << "the whole check (netlink, CAN, a listener thread) hangs under qemu-user";
#endif
  FakeRoot root;
  root.write("/sys/kernel/realtime", "1\n");
  root.write("/sys/devices/system/cpu/cpu0/cpufreq/scaling_governor", "performance\n");
  Listener listener;
  Pty pty;
  BringupOptions opt;
  opt.root = root.path();
  opt.fci_port = listener.port;
  const std::vector<CheckLine> lines = run_bringup_check(loopback_robot(pty.path), opt);
  const std::vector<std::string> names = {"PREEMPT_RT kernel", "SCHED_FIFO",    "memlock",
                                          "CPU governor",      "CAN interface", "Hunter",
                                          "FCI leader",        "FCI follower",  "lidar serial",
                                          "camera 1",          "camera 2"};
  ASSERT_EQ(lines.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(lines[i].name, names[i]);
  EXPECT_EQ(lines[0].level, CheckLevel::kOk);
  EXPECT_EQ(lines[3].level, CheckLevel::kOk);
  EXPECT_EQ(lines[4].level, CheckLevel::kFail);  // lo is not CAN
  EXPECT_EQ(lines[5].level, CheckLevel::kFail);
  EXPECT_EQ(lines[6].level, CheckLevel::kOk) << lines[6].found;
  EXPECT_EQ(lines[7].level, CheckLevel::kOk) << lines[7].found;
  EXPECT_EQ(lines[8].level, CheckLevel::kOk) << lines[8].found;
  EXPECT_EQ(lines[9].level, CheckLevel::kOk) << lines[9].found;
  EXPECT_EQ(lines[10].level, CheckLevel::kFail);
  EXPECT_EQ(check_exit_status(lines), 1);
}

TEST(BringupCheck, WarningsDoNotFailTheCheck) {
#ifdef HARMONI_UNDER_QEMU_USER
  GTEST_SKIP() << "the whole check (netlink, CAN, a listener thread) hangs under qemu-user";
#endif
  std::vector<CheckLine> lines = {{CheckLevel::kOk, "a", "fine", ""},
                                  {CheckLevel::kWarn, "b", "so so", "tune it"}};
  EXPECT_EQ(check_exit_status(lines), 0);
  lines.push_back({CheckLevel::kFail, "c", "broken", "mend it"});
  EXPECT_EQ(check_exit_status(lines), 1);
  EXPECT_EQ(format_check_line(lines[0]), "ok    a: fine");
  EXPECT_EQ(format_check_line(lines[1]), "warn  b: so so. Fix: tune it");
  EXPECT_EQ(format_check_line(lines[2]), "FAIL  c: broken. Fix: mend it");
}

#ifndef HARMONI_UNDER_QEMU_USER
struct FwRun {
  int rc = -1;
  std::string out;
};
FwRun run_fw(const std::string& args) {
  FwRun r;
  const std::string cmd = std::string(HARMONI_FW_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int s = pclose(p);
  r.rc = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

TEST(BringupCheckBinary, ExitStatusesAndOneLinePerCheck) {
  FakeRoot dir;
  const std::string shipped = std::string(HARMONI_SOURCE_DIR) + "/hal/robot/hunter-panda.toml";
  std::ifstream in(shipped);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A robot whose CAN interface is lo: the CAN line fails on any machine.
  std::string robot = text;
  robot.replace(robot.find("can = \"can0\""), 12, "can = \"lo\"");
  dir.write("/lo.toml", robot);
  FwRun r = run_fw("--check " + dir.path() + "/lo.toml");
  EXPECT_EQ(r.rc, 1) << r.out;
  const char* order[] = {"PREEMPT_RT kernel: ",
                         "SCHED_FIFO: ",
                         "memlock: ",
                         "CPU governor: ",
                         "CAN interface: lo is not a CAN interface",
                         "Hunter: not tried",
                         "FCI leader: ",
                         "FCI follower: ",
                         "lidar serial: ",
                         "camera 1: "};
  std::size_t at = 0;
  for (const char* want : order) {
    const std::size_t p = r.out.find(want, at);
    ASSERT_NE(p, std::string::npos) << want << " after offset " << at << " in\n" << r.out;
    const std::string start = r.out.substr(r.out.rfind('\n', p) + 1, 6);
    EXPECT_TRUE(start == "ok    " || start == "warn  " || start == "FAIL  ") << start;
    at = p;
  }
  // A bad robot file: the loader's sentence and status 2, no check run.
  robot.replace(robot.find("cutoff_hz = 100.0"), 17, "cutoff_hz = 5.0");
  dir.write("/bad.toml", robot);
  r = run_fw("--check " + dir.path() + "/bad.toml");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_TRUE(has(r.out, "harmoni-fw: " + dir.path() + "/bad.toml:")) << r.out;
  EXPECT_TRUE(has(r.out, ": franka.cutoff_hz: expected a number in [10.0, 1000.0] Hz, got 5"))
      << r.out;
  EXPECT_FALSE(has(r.out, "PREEMPT_RT")) << r.out;
  r = run_fw("--check " + dir.path() + "/missing.toml");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.out, "cannot open robot file")) << r.out;
  r = run_fw("--check " + dir.path() + "/lo.toml --synthetic 1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.out, "give only one of")) << r.out;
  r = run_fw("--check " + dir.path() + "/lo.toml --seed 3");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.out, "--check FILE takes no other flag")) << r.out;
}
#endif

}  // namespace
}  // namespace harmoni::hal
