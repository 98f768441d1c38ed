#pragma once
// What harmoni-fw and `harmoni sim` share around the host link: the key file, the persisted
// parameter file applied through the firmware's own commit path, and the server itself. Both
// binaries run the same Controller; only the world behind it differs (DESIGN §4).
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "firmware/app/controller.hpp"
#include "hal/posix/host_link.hpp"
#include "hal/posix/host_link_key.hpp"
#include "hal/posix/param_file.hpp"

namespace harmoni::hal {

struct LinkOptions {
  std::string link;          // "ADDR:PORT"; empty: no host link
  std::string key_path;      // empty: the link is read-only
  std::string params_path;   // empty: parameters are not persisted
  std::string log_path;      // served by `harmoni log download`; empty: none
  bool link_public = false;  // --link-public: a non-loopback --link address is meant
};

// A line for the operator: kind "warning" or "info".
using LinkSay = std::function<void(const char* kind, const std::string& line)>;
// Warnings to stderr as "PROGRAM: warning: LINE", info lines to `info` (flushed: tests and
// scripts wait for "host link on ADDR:PORT").
LinkSay print_say(const char* program, std::FILE* info);

// A command-line duration such as --linger: seconds, 0 < s <= 86400.
bool parse_duration_s(const char* text, double& seconds);
// A run length such as --synthetic or --max-time: a duration of at least one 1 ms frame, so that
// a run never rounds to zero frames (which the frame loop reads as "no limit").
bool parse_run_length_s(const char* text, double& seconds);

class TargetLink {
 public:
  // Checks the options and reads the key and the parameter file; changes nothing yet.
  // Returns "" or what is wrong (a bad argument or an unreadable key: exit status 2).
  std::string load(const LinkOptions& opt, const LinkSay& say);

  // Applies the loaded parameter file before the loop, through the firmware's own commit path:
  // every value is checked first, then the values that differ from the defaults go in as
  // commits of init frames (non-live ones first, when nothing can have moved yet). `each` sees
  // every init frame's input and output (the simulator records and logs them so that a replay
  // of its trace reproduces them). Returns "" or the firmware's reason for refusing the file.
  std::string apply_params(
      app::Controller& ctl, app::CycleInput& in, app::CycleOutput& out,
      const std::function<void(const app::CycleInput&, const app::CycleOutput&)>& each,
      const LinkSay& say);

  // The firmware's check of every loaded parameter value; "" or the reason. Nothing applied.
  std::string check_params() const;

  // Binds the socket (no-op without --link), so that a port already taken refuses the run
  // before any output is opened. Returns "" or why not.
  std::string bind(const app::Controller& ctl);
  // After the init frames: takes the controller's values, starts the server thread and prints
  // "host link on ADDR:PORT" (tests wait for that line). No-op without --link.
  void start(const app::Controller& ctl, const LinkSay& say);

  HostLinkServer* server() { return server_.get(); }
  bool has_key() const { return key_.valid(); }
  // The log is closed: downloads report it complete. Then, unless stop() returns true, keeps
  // answering for linger_s seconds; then stops the server thread.
  void finish(double linger_s, const std::function<bool()>& stop);
  std::string counters_line() const;

 private:
  LinkOptions opt_;
  std::string addr_;  // --link, parsed by load()
  std::uint16_t port_ = 0;
  LinkKey key_;
  ParamFileLoad params_;
  std::unique_ptr<HostLinkServer> server_;
};

}  // namespace harmoni::hal
