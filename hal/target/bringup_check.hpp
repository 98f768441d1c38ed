#pragma once
// `harmoni-fw --check FILE`: is this PC ready to run the robot in the robot file? One line per
// check, in a fixed order: the PREEMPT_RT kernel, SCHED_FIFO and memory locking permitted, the
// CPU frequency governor, the Hunter's CAN interface (up, its bit rate) and the Hunter answering
// on it, each FCI address reachable, the lidar's serial device and each camera openable. Every
// line says what was found and, when it is not ok, what to do. Everything is read directly
// (sysfs, procfs, rtnetlink, sockets, open()); nothing is shelled out. The paths under /sys and
// /proc take a root prefix and the device paths come from the robot file, so tests point the
// check at a fake tree.
#include <sys/resource.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hal/robot/robot_description.hpp"

namespace harmoni::hal {

enum class CheckLevel : std::uint8_t { kOk, kWarn, kFail };
const char* check_level_name(CheckLevel level);  // "ok", "warn", "FAIL"

struct CheckLine {
  CheckLevel level = CheckLevel::kOk;
  std::string name;   // "PREEMPT_RT kernel", "FCI leader", ...
  std::string found;  // what the check saw
  std::string fix;    // what to do about it; "" when ok
};

// "FAIL  PREEMPT_RT kernel: no /sys/kernel/realtime (...). Fix: boot ..."
std::string format_check_line(const CheckLine& line);
// 1 when any line is FAIL, else 0 (warnings do not fail the check).
int check_exit_status(const std::vector<CheckLine>& lines);

struct BringupOptions {
  std::string root;               // prefix of /sys and /proc ("" reads the real ones)
  std::uint16_t fci_port = 1337;  // libfranka's TCP command port
  int fci_timeout_ms = 1000;      // per address
  int hunter_timeout_ms = 100;    // for the first frame from the base
  std::uint64_t memlock_min_bytes = 256ull << 20;  // "large enough" below unlimited
};

// Runs every check in order.
std::vector<CheckLine> run_bringup_check(const RobotDescription& robot, const BringupOptions& opt);

// --- the single checks, in the order run_bringup_check runs them ---

// ROOT/sys/kernel/realtime reads 1 (ROOT/proc/sys/kernel/osrelease names the kernel otherwise).
CheckLine check_rt_kernel(const std::string& root);

// What the process may do, from getrlimit, the capabilities in ROOT/proc/self/status and a
// short-lived thread that tries SCHED_FIFO at `priority`.
struct RtPermissions {
  bool fifo_ok = false;  // the thread got SCHED_FIFO at `priority`
  int fifo_errno = 0;    // why not
  rlim_t rtprio = 0;     // RLIMIT_RTPRIO (soft)
  rlim_t memlock = 0;    // RLIMIT_MEMLOCK (soft), RLIM_INFINITY when unlimited
  bool cap_sys_nice = false, cap_ipc_lock = false;
};
RtPermissions probe_rt_permissions(const std::string& root, int priority);
CheckLine sched_fifo_line(const RtPermissions& p, int priority);
CheckLine memlock_line(const RtPermissions& p, std::uint64_t min_bytes);

// ROOT/sys/devices/system/cpu/cpuN/cpufreq/scaling_governor for every CPU.
CheckLine check_governors(const std::string& root);

// The interface over rtnetlink (RTM_GETLINK: flags, IFLA_LINKINFO's kind, IFLA_CAN_BITTIMING).
struct CanLinkInfo {
  bool exists = false;
  bool up = false;
  std::string kind;           // "can", "vcan", "" (not a CAN device), ...
  std::uint32_t bitrate = 0;  // 0: none reported (vcan, or not configured)
  int state = -1;             // IFLA_CAN_STATE (enum can_state), -1: not reported
  std::string error;          // the netlink query itself failed
};
CanLinkInfo query_can_link(const std::string& iface);
// The line for `info` (usable: a CAN device that is up; a vcan is a warn, without a bit rate).
CheckLine can_link_line(const std::string& iface, std::uint32_t want_bitrate,
                        const CanLinkInfo& info, bool* usable);
// Any frame of base::kBaseToHostIds on a SocketCanBus within timeout_ms.
CheckLine check_hunter(const std::string& iface, int timeout_ms);
// Hunter line when the interface is not usable: FAIL, not tried.
CheckLine hunter_not_tried(const std::string& iface);

// A non-blocking TCP connect to address:port, given up after timeout_ms.
CheckLine check_fci(const std::string& arm, const std::string& address, std::uint16_t port,
                    int timeout_ms);

// open(path, O_RDWR | O_NOCTTY | O_NONBLOCK), then close. `group` is the Debian group that
// usually owns such devices ("dialout", "video"), for the fix when access is denied;
// `missing_fix` is the fix when the device does not exist.
CheckLine check_device(const std::string& name, const std::string& path, const char* group,
                       const std::string& missing_fix);

}  // namespace harmoni::hal
