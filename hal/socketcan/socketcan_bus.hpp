#pragma once
// Non-blocking raw SocketCAN driver (DESIGN §4). One CAN_RAW socket bound to one interface:
//  - CAN_RAW_FILTER on the ids the caller lists (standard data frames only, exact match);
//  - error frames on (CAN_RAW_ERR_FILTER = CAN_ERR_MASK), decoded into a bus state
//    (error-active / warning / passive / bus-off) and counters, never handed to the caller;
//  - ENOBUFS and EAGAIN on send are back-pressure: the frame is dropped, counted, not fatal;
//  - the interface going down (ENETDOWN), vanishing (ENODEV / ENXIO) or reappearing with a new
//    index is survived: the socket is closed and reopened with a backoff counted in calls of
//    send()/receive()/service(), never in wall-clock time;
//  - rx drops inside the kernel (socket queue overflow) are read through SO_RXQ_OVFL.
// The driver is single-threaded: call it from the thread that owns the bus. Only Linux and libc
// headers are used, so it builds for the aarch64 target too. No heap use after open().
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/core/can_frame.hpp"

namespace harmoni::hal {

enum class CanBusState : std::uint8_t {
  kClosed,        // never opened, or open() failed
  kErrorActive,   // normal operation
  kErrorWarning,  // an error counter reached the warning level (96)
  kErrorPassive,  // an error counter reached 128: the node may no longer flag errors actively
  kBusOff,        // the controller left the bus (TEC > 255) until it is restarted
  kLinkDown,      // the interface is down or gone; reopening with backoff
};
const char* to_string(CanBusState s);

enum class CanOpenError : std::uint8_t {
  kNone,
  kBadName,       // empty or longer than IFNAMSIZ-1
  kNoCanSupport,  // socket(AF_CAN) failed: this kernel has no CAN (or no can-raw module)
  kPermission,    // EPERM / EACCES
  kNoSuchDevice,  // no interface of that name
  kNotCan,        // the interface exists but is not a CAN device
  kSystem,        // any other failure of socket(), setsockopt() or bind()
};
const char* to_string(CanOpenError e);

// Every counter is cumulative over the driver's life (across reopens); telemetry reads them
// through kCanStatFields so names never drift.
struct CanStats {
  std::uint64_t rx = 0;                   // data/remote frames handed to the caller
  std::uint64_t tx = 0;                   // frames accepted by the kernel
  std::uint64_t rx_dropped = 0;           // frames the kernel dropped on our receive queue (learned
                                          // from the next frame that arrives after the loss)
  std::uint64_t tx_backpressure = 0;      // sends refused with ENOBUFS or EAGAIN (frame dropped)
  std::uint64_t tx_enobufs = 0;           //   of which ENOBUFS (device/qdisc queue full, no ACK)
  std::uint64_t tx_eagain = 0;            //   of which EAGAIN (socket send buffer full)
  std::uint64_t tx_link_down = 0;         // sends refused because the link is down / reopening
  std::uint64_t tx_invalid = 0;           // frames refused before the kernel (dlc > 8, bad id)
  std::uint64_t tx_errors = 0;            // other send errors
  std::uint64_t rx_errors = 0;            // other receive errors
  std::uint64_t error_frames = 0;         // error frames received from the controller
  std::uint64_t bus_off = 0;              // transitions into bus-off
  std::uint64_t error_passive = 0;        // transitions into error-passive
  std::uint64_t error_warning = 0;        // transitions into error-warning
  std::uint64_t restarts = 0;             // controller restarted after bus-off (CAN_ERR_RESTARTED)
  std::uint64_t no_ack = 0;               // CAN_ERR_ACK: nobody acknowledged our frame
  std::uint64_t bus_errors = 0;           // protocol violations / bus errors reported
  std::uint64_t controller_overflow = 0;  // controller rx/tx buffer overflow reports
  std::uint64_t link_down = 0;            // times the link was lost (ENETDOWN / ENODEV / ENXIO)
  std::uint64_t reopen_attempts = 0;      // reopen tries while the link was down
  std::uint64_t reopens = 0;              // successful reopens after a loss
  std::uint64_t tx_error_counter = 0;     // last TEC reported by the controller (CAN_ERR_CNT)
  std::uint64_t rx_error_counter = 0;     // last REC reported by the controller
};

struct CanStatField {
  const char* name;
  std::uint64_t CanStats::*member;
};
extern const CanStatField kCanStatFields[];
extern const std::size_t kCanStatFieldCount;

struct SocketCanOptions {
  // Reopen backoff while the link is down, in driver calls (send/receive/service): the first
  // retry after `reopen_backoff_min` calls, doubling up to `reopen_backoff_max`.
  std::uint32_t reopen_backoff_min = 16;
  std::uint32_t reopen_backoff_max = 2048;
  int rcvbuf_bytes = 0;  // SO_RCVBUF; 0 keeps the kernel default
  int sndbuf_bytes = 0;  // SO_SNDBUF; 0 keeps the kernel default
  bool loopback = true;  // CAN_RAW_LOOPBACK: other sockets on this host see our frames
};

class SocketCanBus {
 public:
  // `filter_ids`: standard (11-bit) ids to receive; empty receives every data frame.
  SocketCanBus(std::string interface, std::vector<std::uint32_t> filter_ids,
               SocketCanOptions options = {});
  ~SocketCanBus();
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Opens and binds the socket. Fails with a reason (and a message naming the interface and
  // the errno) if the name is bad, the kernel has no CAN, permission is denied, the interface
  // does not exist or is not CAN. An existing interface that is down is not a failure: the
  // driver starts in kLinkDown and comes up by itself when the interface does.
  CanOpenError open();
  const char* last_error() const { return last_error_; }  // "" when there is none
  void close();

  // Queues one frame; false if it was not queued (back-pressure, link down, invalid frame).
  bool send(const core::CanFrame& frame);
  // Moves up to `max` received frames into `out`; never blocks. Error frames are consumed
  // here (state and counters), not returned.
  std::size_t receive(core::CanFrame* out, std::size_t max);
  // Advances the reopen backoff without sending or receiving (for an idle bus owner).
  void service();

  const CanStats& stats() const { return stats_; }
  CanBusState state() const { return state_; }
  const std::string& interface() const { return interface_; }
  int fd() const { return fd_; }  // for poll(); -1 while closed or down

 private:
  CanOpenError open_socket(bool* down);
  void set_error(const char* what, int err);
  void link_lost(int err);
  void tick_reopen();
  void handle_error_frame(std::uint32_t can_id, const std::uint8_t* data, std::uint8_t len);

  std::string interface_;
  std::vector<std::uint32_t> filter_ids_;
  SocketCanOptions options_;
  int fd_ = -1;
  CanBusState state_ = CanBusState::kClosed;
  CanStats stats_;
  char last_error_[192];
  std::uint32_t backoff_ = 0;       // current backoff length in calls
  std::uint32_t backoff_left_ = 0;  // calls until the next reopen attempt
  std::uint64_t rx_ovfl_base_ = 0;  // drops counted by sockets closed earlier
  std::uint32_t rx_ovfl_last_ = 0;  // the current socket's SO_RXQ_OVFL counter
};

}  // namespace harmoni::hal
