// harmoni-fw --check, the CAN part: the interface's state and bit rate over rtnetlink
// (RTM_GETLINK by name: IFLA_LINKINFO's kind, IFLA_CAN_BITTIMING, IFLA_CAN_STATE), and the
// Hunter answering on it (any base-to-host frame on a SocketCanBus within the timeout).
#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/base/hunter_frames.hpp"
#include "hal/socketcan/socketcan_bus.hpp"
#include "hal/target/bringup_check.hpp"

namespace harmoni::hal {
namespace {

using L = CheckLevel;

// One rtattr at `p` inside [p, end): its type, payload and the next one; copies the header, so
// a misaligned buffer is fine.
struct Attr {
  unsigned short type = 0;
  const char* data = nullptr;
  std::size_t len = 0;
};
bool next_attr(const char*& p, const char* end, Attr& a) {
  if (static_cast<std::size_t>(end - p) < sizeof(rtattr)) return false;
  rtattr h{};
  std::memcpy(&h, p, sizeof h);
  if (h.rta_len < sizeof(rtattr) || h.rta_len > static_cast<std::size_t>(end - p)) return false;
  a.type = static_cast<unsigned short>(h.rta_type & NLA_TYPE_MASK);
  a.data = p + RTA_LENGTH(0);
  a.len = h.rta_len - RTA_LENGTH(0);
  p += RTA_ALIGN(h.rta_len);
  if (p > end) p = end;
  return true;
}

void read_can_data(const char* p, const char* end, CanLinkInfo& info) {
  Attr a;
  while (next_attr(p, end, a)) {
    if (a.type == IFLA_CAN_BITTIMING && a.len >= sizeof(can_bittiming)) {
      can_bittiming bt{};
      std::memcpy(&bt, a.data, sizeof bt);
      info.bitrate = bt.bitrate;
    } else if (a.type == IFLA_CAN_STATE && a.len >= sizeof(std::uint32_t)) {
      std::uint32_t s = 0;
      std::memcpy(&s, a.data, sizeof s);
      info.state = static_cast<int>(s);
    }
  }
}

void read_link_info(const char* p, const char* end, CanLinkInfo& info) {
  Attr a;
  while (next_attr(p, end, a)) {
    if (a.type == IFLA_INFO_KIND) {
      info.kind.assign(a.data, strnlen(a.data, a.len));
    } else if (a.type == IFLA_INFO_DATA) {
      read_can_data(a.data, a.data + a.len, info);
    }
  }
}

const char* can_state_name(int s) {
  switch (s) {
    case CAN_STATE_ERROR_ACTIVE:
      return "error-active";
    case CAN_STATE_ERROR_WARNING:
      return "error-warning";
    case CAN_STATE_ERROR_PASSIVE:
      return "error-passive";
    case CAN_STATE_BUS_OFF:
      return "bus-off";
    case CAN_STATE_STOPPED:
      return "stopped";
    case CAN_STATE_SLEEPING:
      return "sleeping";
    default:
      return "unknown state";
  }
}

std::int64_t now_ms() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000 + t.tv_nsec / 1000000;
}

std::string up_command(const std::string& iface, std::uint32_t bitrate) {
  return "sudo ip link set " + iface + " up type can bitrate " + std::to_string(bitrate);
}

}  // namespace

CanLinkInfo query_can_link(const std::string& iface) {
  CanLinkInfo info;
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    info.error = "'" + iface + "' is not an interface name";
    return info;
  }
  const int fd = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) {
    info.error = std::string("rtnetlink socket: ") + std::strerror(errno);
    return info;
  }
  timeval tv{1, 0};  // the kernel answers at once; never hang the check on it
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  // RTM_GETLINK with IFLA_IFNAME: the kernel looks the interface up by name.
  struct {
    nlmsghdr nh;
    ifinfomsg ifi;
    char attrs[RTA_SPACE(IFNAMSIZ)];
  } req{};
  req.nh.nlmsg_type = RTM_GETLINK;
  req.nh.nlmsg_flags = NLM_F_REQUEST;
  req.nh.nlmsg_seq = 1;
  req.ifi.ifi_family = AF_UNSPEC;
  rtattr name{};
  name.rta_type = IFLA_IFNAME;
  name.rta_len = static_cast<unsigned short>(RTA_LENGTH(iface.size() + 1));
  std::memcpy(req.attrs, &name, sizeof name);
  std::memcpy(req.attrs + RTA_LENGTH(0), iface.c_str(), iface.size() + 1);
  req.nh.nlmsg_len =
      static_cast<std::uint32_t>(NLMSG_LENGTH(sizeof(ifinfomsg)) + RTA_ALIGN(name.rta_len));
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  if (sendto(fd, &req, req.nh.nlmsg_len, 0, reinterpret_cast<const sockaddr*>(&kernel),
             sizeof kernel) < 0) {
    info.error = std::string("rtnetlink request: ") + std::strerror(errno);
    close(fd);
    return info;
  }
  std::vector<char> buf(32768);
  const ssize_t n = recv(fd, buf.data(), buf.size(), 0);
  close(fd);
  if (n < 0) {
    info.error = std::string("rtnetlink answer: ") + std::strerror(errno);
    return info;
  }
  const char* p = buf.data();
  const char* end = p + n;
  while (static_cast<std::size_t>(end - p) >= sizeof(nlmsghdr)) {
    nlmsghdr h{};
    std::memcpy(&h, p, sizeof h);
    if (h.nlmsg_len < sizeof h || h.nlmsg_len > static_cast<std::size_t>(end - p)) break;
    if (h.nlmsg_type == NLMSG_ERROR && h.nlmsg_len >= NLMSG_LENGTH(sizeof(nlmsgerr))) {
      nlmsgerr e{};
      std::memcpy(&e, p + NLMSG_HDRLEN, sizeof e);
      if (e.error == -ENODEV) return info;  // exists stays false
      if (e.error != 0) info.error = std::string("rtnetlink: ") + std::strerror(-e.error);
      return info;
    }
    if (h.nlmsg_type == RTM_NEWLINK && h.nlmsg_len >= NLMSG_LENGTH(sizeof(ifinfomsg))) {
      ifinfomsg ifi{};
      std::memcpy(&ifi, p + NLMSG_HDRLEN, sizeof ifi);
      info.exists = true;
      info.up = (ifi.ifi_flags & IFF_UP) != 0;
      const char* a = p + NLMSG_LENGTH(NLMSG_ALIGN(sizeof(ifinfomsg)));
      const char* a_end = p + h.nlmsg_len;
      Attr at;
      while (next_attr(a, a_end, at)) {
        if (at.type == IFLA_LINKINFO) read_link_info(at.data, at.data + at.len, info);
      }
      return info;
    }
    p += NLMSG_ALIGN(h.nlmsg_len);
  }
  info.error = "rtnetlink: no answer for " + iface;
  return info;
}

CheckLine can_link_line(const std::string& iface, std::uint32_t want, const CanLinkInfo& info,
                        bool* usable) {
  *usable = false;
  CheckLine l{L::kFail, "CAN interface", "", ""};
  const std::string up = up_command(iface, want);
  if (!info.error.empty()) {
    l.found = info.error;
    return l;
  }
  if (!info.exists) {
    l.found = "no interface " + iface;
    l.fix =
        "plug in the Hunter's USB-CAN adapter (sudo modprobe gs_usb) or set devices.can in "
        "the robot file, then " +
        up;
    return l;
  }
  if (info.kind != "can" && info.kind != "vcan") {
    l.found = iface + " is not a CAN interface (kind '" +
              (info.kind.empty() ? std::string("none") : info.kind) + "')";
    l.fix = "set devices.can to the Hunter's CAN interface ('ip -details link' lists them)";
    return l;
  }
  if (!info.up) {
    l.found = iface + " is down";
    l.fix = info.kind == "vcan" ? "sudo ip link set " + iface + " up" : up;
    return l;
  }
  *usable = true;
  if (info.kind == "vcan") {
    l.level = L::kWarn;
    l.found = iface +
              " is up but virtual (vcan): it has no bit rate; fine for harmoni hunter-emu, "
              "not for the Hunter";
    l.fix = "on the robot set devices.can to the USB-CAN adapter's interface";
    return l;
  }
  l.found = iface + " is up at " + std::to_string(info.bitrate) + " bit/s";
  if (info.state >= 0) l.found += std::string(" (") + can_state_name(info.state) + ")";
  if (info.bitrate != want) {
    l.found += ", the Hunter talks at " + std::to_string(want);
    l.fix = "sudo ip link set " + iface + " down, then " + up;
    return l;
  }
  if (info.state == CAN_STATE_BUS_OFF || info.state == CAN_STATE_STOPPED) {
    l.fix =
        "check CAN_H/CAN_L and the 120 ohm termination, then restart the controller: sudo ip "
        "link set " +
        iface + " type can restart-ms 100";
    return l;
  }
  if (info.state == CAN_STATE_ERROR_WARNING || info.state == CAN_STATE_ERROR_PASSIVE) {
    l.level = L::kWarn;
    l.fix =
        "errors on the bus: nobody acknowledges (the Hunter is off?) or the wiring or "
        "termination is wrong";
    return l;
  }
  l.level = L::kOk;
  return l;
}

CheckLine hunter_not_tried(const std::string& iface) {
  return CheckLine{L::kFail, "Hunter", "not tried: " + iface + " is not usable (the line above)",
                   ""};
}

CheckLine check_hunter(const std::string& iface, int timeout_ms) {
  CheckLine l{L::kFail, "Hunter", "", ""};
  SocketCanBus bus(
      iface, std::vector<std::uint32_t>(base::kBaseToHostIds.begin(), base::kBaseToHostIds.end()));
  if (bus.open() != CanOpenError::kNone) {
    l.found = std::string("cannot listen on ") + iface + ": " + bus.last_error();
    return l;
  }
  const std::int64_t start = now_ms();
  for (;;) {
    core::CanFrame f[16];
    if (bus.receive(f, 16) > 0) {
      char id[16];
      std::snprintf(id, sizeof id, "0x%03X", static_cast<unsigned>(f[0].id));
      l.level = L::kOk;
      l.found = std::string("the base answers on ") + iface + ": " + id + " after " +
                std::to_string(now_ms() - start) + " ms";
      return l;
    }
    const std::int64_t left = timeout_ms - (now_ms() - start);
    if (left <= 0) break;
    pollfd pfd{bus.fd(), POLLIN, 0};
    if (pfd.fd < 0) {
      bus.service();
      usleep(1000);
    } else {
      poll(&pfd, 1, static_cast<int>(left));
    }
  }
  l.found = "no frame from the base on " + iface + " within " + std::to_string(timeout_ms) +
            " ms (it sends 0x221 every 20 ms)";
  l.fix =
      "switch the Hunter on, check the CAN cable (CAN_H, CAN_L, GND) and the 120 ohm "
      "termination; 'candump " +
      iface + "' shows what arrives";
  return l;
}

}  // namespace harmoni::hal
