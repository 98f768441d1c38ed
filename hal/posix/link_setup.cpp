#include "hal/posix/link_setup.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "hal/common/init_frames.hpp"
#include "hal/common/read_file.hpp"
#include "hal/posix/host_link_protocol.hpp"
#include "hal/posix/log_writer.hpp"

namespace harmoni::hal {
namespace {

// Commit ids of the parameter file's init frames (the robot description's start at 0xE0000000).
constexpr std::uint32_t kParamFileCommitBase = 0xF0000000u;

}  // namespace

LinkSay print_say(const char* program, std::FILE* info) {
  return [program, info](const char* kind, const std::string& line) {
    if (std::strcmp(kind, "warning") == 0) {
      std::fprintf(stderr, "%s: warning: %s\n", program, line.c_str());
    } else {
      std::fprintf(info, "%s\n", line.c_str());
      std::fflush(info);
    }
  };
}

bool parse_duration_s(const char* text, double& seconds) {
  char* end = nullptr;
  errno = 0;
  seconds = std::strtod(text, &end);
  return errno == 0 && end != text && *end == '\0' && seconds > 0.0 && seconds <= 86400.0;
}

bool parse_run_length_s(const char* text, double& seconds) {
  return parse_duration_s(text, seconds) && seconds >= 0.001;
}

std::string TargetLink::load(const LinkOptions& opt, const LinkSay& say) {
  opt_ = opt;
  if (!opt.key_path.empty() && opt.link.empty()) {
    return "--key is the host link's key: give --link ADDR:PORT too";
  }
  if (!opt.link.empty()) {
    std::string err;
    if (!link::parse_endpoint(opt.link, addr_, port_, err)) return "--link: " + err;
    // Beyond loopback anyone who can reach the port can read the status and watch: say so.
    if (addr_.rfind("127.", 0) != 0 && !opt.link_public) {
      return "--link " + addr_ +
             " serves the host link beyond this machine (anyone who reaches the port can read "
             "the status and watch); give --link-public as well to confirm, or use 127.0.0.1";
    }
  }
  if (!opt.key_path.empty()) {
    const std::string err = key_.load(opt.key_path);
    if (!err.empty()) return err;
    if (!key_.warning().empty()) say("warning", key_.warning());
  }
  if (opt.params_path.empty()) return {};
  if (struct stat st{}; ::stat(opt.params_path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    return "--params: '" + opt.params_path + "' is " + file_kind(st.st_mode) +
           ", not a regular file";
  }
  params_ = load_param_file(opt.params_path);
  for (const auto& n : params_.notes) say("warning", n);
  if (!params_.error.empty()) say("warning", params_.error);
  if (!params_.found) {
    say("info", "no parameter file '" + opt.params_path + "' yet; starting from the defaults");
  }
  return {};
}

std::string TargetLink::apply_params(
    app::Controller& ctl, app::CycleInput& in, app::CycleOutput& out,
    const std::function<void(const app::CycleInput&, const app::CycleOutput&)>& each,
    const LinkSay& say) {
  if (!params_.loaded) return {};
  std::size_t changed = 0;
  const std::string why =
      commit_init_params(ctl, in, out, params_.values, kParamFileCommitBase, each, &changed);
  if (!why.empty()) {
    return "the firmware refused parameter file '" + opt_.params_path + "': " + why;
  }
  char line[512];
  char dropped[64] = "";
  if (params_.dropped > 0) std::snprintf(dropped, sizeof dropped, ", %zu dropped", params_.dropped);
  std::snprintf(line, sizeof line, "parameters loaded from %s (copy %c, seq %u, %zu changed%s)",
                opt_.params_path.c_str(), params_.copy, params_.seq, changed, dropped);
  say("info", line);
  return {};
}

std::string TargetLink::check_params() const {
  if (!params_.loaded) return {};
  const std::string why = check_init_params(params_.values);
  return why.empty() ? why
                     : "the firmware refused parameter file '" + opt_.params_path + "': " + why;
}

std::string TargetLink::bind(const app::Controller& ctl) {
  if (opt_.link.empty()) return {};
  HostLinkConfig lc;
  lc.addr = addr_;
  lc.port = port_;
  lc.key = key_.valid() ? &key_ : nullptr;
  lc.log_path = opt_.log_path;
  lc.param_path = opt_.params_path;
  lc.param_writer.resume(params_);
  lc.build_id = build_id();
  server_ = std::make_unique<HostLinkServer>();
  const std::string err = server_->open(std::move(lc), ctl);
  if (!err.empty()) server_.reset();
  return err;
}

void TargetLink::start(const app::Controller& ctl, const LinkSay& say) {
  if (!server_) return;
  server_->sync(ctl);
  say("info", "host link on " + addr_ + ":" + std::to_string(server_->port()) +
                  (key_.valid() ? "" : " (no --key: read-only)"));
  server_->start_thread();
}

void TargetLink::finish(double linger_s, const std::function<bool()>& stop) {
  if (!server_) return;
  server_->set_log_complete();
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<std::int64_t>(linger_s * 1e3));
  while (!(stop && stop()) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  server_->stop_thread();
}

std::string TargetLink::counters_line() const {
  if (!server_) return {};
  const auto c = server_->counters();
  char b[256];
  std::snprintf(b, sizeof b,
                "host link: requests %" PRIu64 "  bad frames %" PRIu64 "  auth refused %" PRIu64
                "  replays refused %" PRIu64 "  commands %" PRIu64,
                c.requests, c.bad_frames, c.auth_refused, c.replays_refused, c.commands_accepted);
  return b;
}

}  // namespace harmoni::hal
