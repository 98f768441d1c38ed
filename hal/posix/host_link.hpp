#pragma once
// The target side of the host link (DESIGN §4, §5): a UDP server polled from a non-real-time
// thread. The real-time loop touches it only through frame_input/frame_output, which move
// fixed-size records through lock-free rings and never block, allocate or make system calls.
//
//   host --UDP--> server thread --commands ring--> frame_input  (CycleInput.params, force_mode,
//                                                                keys)
//   host <--UDP-- server thread <--acks, snapshots, events-- frame_output (param_ack, stats,
//                                                            mode/notification/fault/base changes)
//
// The server thread keeps the last kEventHistory events with their sequence numbers for
// `harmoni ctl watch`; `harmoni ctl recover` calls the world's Devices on the server thread.
//
// A `param set` becomes one ParamCommit placed into CycleInput.params at the next free frame
// boundary; the firmware checks and applies it all or none and answers in CycleOutput.param_ack,
// which the server forwards with format_param_result's reason. Accepted changes are saved to the
// parameter file from the server thread.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "firmware/app/controller.hpp"
#include "firmware/core/spsc_ring.hpp"
#include "hal/posix/host_link_key.hpp"
#include "hal/posix/host_link_protocol.hpp"
#include "hal/posix/param_file.hpp"
#include "hal/socketcan/socketcan_bus.hpp"

namespace harmoni::hal {

class Devices;

struct HostLinkConfig {
  std::string addr = "127.0.0.1";
  std::uint16_t port = link::kDefaultPort;  // 0: any free port (tests)
  const LinkKey* key = nullptr;             // null: commands are refused
  std::string log_path;                     // served by log download; empty: none
  std::string param_path;                   // saved after accepted changes; empty: not saved
  ParamFileWriter param_writer;             // continues the loaded file's sequence
  std::uint32_t build_id = 0;
};

// What the real-time side reports, every kSnapshotDivider frames and with every answer.
struct LinkSnapshot {
  std::uint64_t frame = 0;
  std::uint32_t fault_flags = 0;
  std::uint8_t mode = 0;
  std::uint64_t notifications = 0;
  std::uint32_t param_changes = 0;
  std::uint32_t markers_rejected = 0;
  std::uint32_t log_records_dropped = 0;
  std::uint64_t log_dropped_frames = 0;
  std::uint64_t late_wakeups = 0;
  std::size_t task_count = 0;
  core::TaskStats tasks[core::kMaxTasks]{};
  std::uint64_t total_overruns = 0;
  // The base: the supervisor's state and the firmware's CAN counters.
  std::uint8_t base_state = 0;
  std::uint32_t base_stop_reasons = 0;
  std::uint32_t base_commands_sent = 0;
  std::uint32_t base_frames_since_feedback = 0;
  std::uint32_t base_standby_recoveries = 0;
  std::uint32_t can_tx_dropped = 0;
  std::uint64_t can_rx_accepted = 0;
  std::uint32_t can_rx_unknown_id = 0;
  std::uint32_t can_rx_wrong_dlc = 0;
  double base_v_x_mps = 0.0;  // the twist the base's 0x221 feedback reports
  double base_v_yaw_radps = 0.0;
  double lra_dq_max_radps = 0.0;  // the largest |dq| of each arm's joints in the frame's input
  double fra_dq_max_radps = 0.0;
  bool has_bus = false;  // the HAL drives a SocketCAN interface
  CanStats bus;
  double values[core::kParamCount]{};
};

// What only the HAL's loop knows, handed over with every frame's output.
struct LoopStats {
  std::uint64_t log_dropped_frames = 0;
  std::uint64_t late_wakeups = 0;  // wake-ups more than two periods after the previous one
  const CanStats* bus = nullptr;   // the SocketCAN driver's counters, if there is one
};

struct LinkCounters {
  std::uint64_t requests = 0;
  std::uint64_t bad_frames = 0;
  std::uint64_t auth_refused = 0;
  std::uint64_t replays_refused = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t unanswered_small = 0;  // requests too short for even an error answer
};

// One change the real-time side saw, as `harmoni ctl watch` gets it.
struct LinkEvent {
  std::uint64_t seq = 0;  // 1, 2, ... in the order the real-time side saw them
  std::uint64_t frame = 0;
  std::uint8_t kind = 0;  // link::EventKind
  std::uint64_t value = 0;
};

class HostLinkServer {
 public:
  static constexpr std::uint64_t kSnapshotDivider = 10;
  static constexpr std::size_t kSessions = 16;  // authenticated sessions
  static constexpr std::size_t kEventHistory = 256;
  // `recover` needs every arm's |dq| below this (or its state lost) and the base at standstill.
  static constexpr double kStillArm_radps = 0.05;
  static constexpr double kStillBase_mps = 0.01;
  static constexpr double kStillBase_radps = 0.01;

  HostLinkServer();
  ~HostLinkServer();
  HostLinkServer(const HostLinkServer&) = delete;
  HostLinkServer& operator=(const HostLinkServer&) = delete;

  // Binds the socket; reads the task names and the parameter values before the loop starts.
  std::string open(HostLinkConfig cfg, const app::Controller& ctl);
  std::uint16_t port() const { return port_; }
  // Before start_thread only: takes the controller's frame and parameter values again (the init
  // frames after open() may have changed them).
  void sync(const app::Controller& ctl);
  // Before start_thread only: the world's real devices (status lines, recover); null: none.
  void set_devices(Devices* devices);

  // --- real-time side: wait-free ---
  // Places a staged command into the frame's input (a parameter commit only if the frame
  // carries none yet).
  void frame_input(app::CycleInput& in);
  // Forwards the answer to a placed command, the frame's events (mode, notifications, faults,
  // base state changes) and, every kSnapshotDivider frames, the status.
  void frame_output(const app::CycleInput& in, const app::CycleOutput& out,
                    const app::Controller& ctl, const LoopStats& loop);

  // --- non-real-time side ---
  // Waits up to timeout_ms for datagrams, answers them, forwards acknowledgements.
  void poll(int timeout_ms);
  void start_thread();
  void stop_thread();
  // The log file is closed: downloads now report it complete.
  void set_log_complete() { log_complete_.store(true); }
  LinkCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint16_t port_ = 0;
  std::atomic<bool> log_complete_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace harmoni::hal
