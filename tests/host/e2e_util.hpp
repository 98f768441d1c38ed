#pragma once
// Helpers for the end-to-end tests: run the harmoni CLI, run a target with the host link on a
// free loopback port (`harmoni sim --link`, the simulator paced at real time, or harmoni-fw
// --synthetic), and stop it again. Every child is bounded in time.
#include <sys/types.h>

#include <ostream>
#include <string>
#include <vector>

namespace harmoni::e2e {

struct RunResult {
  int rc = -1;
  std::string out;  // stdout and stderr together
};

// Runs `harmoni ARGS` (a shell word list; paths in tests have no spaces).
RunResult run_cli(const std::string& args);
// Runs a shell command line; `out` is what it wrote to stdout.
RunResult run_shell(const std::string& cmd);

// A fresh directory for this test process.
std::string temp_dir();
std::string read_text(const std::string& path);
std::vector<unsigned char> read_bytes(const std::string& path);
void write_text(const std::string& path, const std::string& text);

enum class TargetKind { kSim, kFirmware };
const char* target_name(TargetKind k);
// For GoogleTest's parameter printing.
inline void PrintTo(TargetKind k, std::ostream* os) { *os << target_name(k); }

class Target {
 public:
  explicit Target(TargetKind kind = TargetKind::kSim) : kind_(kind) {}
  ~Target() { stop(); }
  Target(const Target&) = delete;
  Target& operator=(const Target&) = delete;
  // Starts `harmoni sim --link 127.0.0.1:0 --linger SECONDS EXTRA` or `harmoni-fw --synthetic
  // SECONDS --link 127.0.0.1:0 EXTRA`; waits for its port and for its loop to run 300 frames.
  bool start(double seconds, const std::string& extra);
  TargetKind kind() const { return kind_; }
  // SIGTERM, then waits (SIGKILL after 5 s). Returns the exit status.
  int stop();
  bool running() const { return pid_ > 0; }
  std::string link() const { return "--link 127.0.0.1:" + std::to_string(port_); }
  std::string endpoint() const { return "127.0.0.1:" + std::to_string(port_); }
  std::string output() const { return read_text(out_path_); }
  // Waits for the process to exit by itself (up to timeout_s).
  int wait(double timeout_s);

 private:
  TargetKind kind_;
  pid_t pid_ = -1;
  int port_ = 0;
  int status_ = -1;
  std::string out_path_;
};

}  // namespace harmoni::e2e
