// One Panda over FCI (franka_arm.hpp): franka::Robot::control with a torque callback on a
// SCHED_FIFO thread of its own, state and torque through wait-free mailboxes (mailbox.hpp).
#include "hal/franka/franka_arm.hpp"

#include <franka/control_types.h>
#include <franka/duration.h>
#include <franka/exception.h>
#include <franka/robot.h>
#include <franka/robot_state.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "hal/common/monotonic_clock.hpp"
#include "hal/franka/mailbox.hpp"

namespace harmoni::hal {

namespace {

template <typename A>
bool all_finite(const A& a) {
  for (double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

struct TorqueCommand {
  app::Joints tau_Nm{};
  std::uint64_t stamp_ns = 0;
};

// "" or what is wrong with the configuration, in one sentence.
std::string check_config(const FrankaArmConfig& c) {
  const std::string who = c.name.empty() ? std::string("arm") : c.name;
  if (c.address.empty()) return who + ": no FCI address given";
  if (!(c.cutoff_hz > 0.0) || c.cutoff_hz > 1000.0) {
    return who + ": cutoff_hz must lie in (0, 1000] Hz (1000 turns the filter off), got " +
           std::to_string(c.cutoff_hz);
  }
  auto check = [&who](const char* what, const double* lower, const double* upper,
                      std::size_t n) -> std::string {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] < 0.0 ||
          upper[i] <= 0.0 || lower[i] > upper[i]) {
        return who + ": collision thresholds " + what + "[" + std::to_string(i) +
               "] must satisfy 0 <= lower <= upper and upper > 0, got lower " +
               std::to_string(lower[i]) + ", upper " + std::to_string(upper[i]);
      }
    }
    return "";
  };
  std::string e = check("torque_Nm", c.lower_torque_Nm.data(), c.upper_torque_Nm.data(), 7);
  if (e.empty()) e = check("force_N", c.lower_force_N.data(), c.upper_force_N.data(), 6);
  if (e.empty() && c.command_timeout_ms == 0) return who + ": command_timeout_ms must be > 0";
  if (e.empty() && c.stop_after_ms < c.command_timeout_ms) {
    return who + ": stop_after_ms must be >= command_timeout_ms";
  }
  return e;
}

}  // namespace

const char* arm_loop_state_name(ArmLoopState s) {
  switch (s) {
    case ArmLoopState::kIdle:
      return "idle";
    case ArmLoopState::kConnecting:
      return "connecting";
    case ArmLoopState::kRunning:
      return "running";
    case ArmLoopState::kStopped:
      return "stopped";
  }
  return "?";
}

struct FrankaArm::Impl {
  explicit Impl(FrankaArmConfig c) : cfg(std::move(c)), who(cfg.name.empty() ? "arm" : cfg.name) {}

  void connect();
  void launch();
  void run();
  franka::Torques on_cycle(const franka::RobotState& s);
  void finish(const std::string& error, const std::string& current_errors);

  const FrankaArmConfig cfg;
  const std::string who;
  std::unique_ptr<franka::Robot> robot;
  std::thread thread;
  std::mutex control_mutex;  // start/stop/recover

  Mailbox<ArmSample> states;        // written by the FCI loop, read by the executive
  Mailbox<TorqueCommand> commands;  // written by the executive, read by the FCI loop
  std::atomic<ArmLoopState> loop_state{ArmLoopState::kIdle};
  std::atomic<bool> stop_requested{false};
  std::atomic<std::uint64_t> cycles{0}, stale{0}, nonfinite{0}, restarts{0};

  mutable std::mutex status_mutex;  // guards the two texts
  std::string error, current_errors;

  // The FCI loop thread's own (no sharing while the loop runs).
  std::uint64_t seq = 0;
  std::uint64_t last_fresh_ns = 0;
  bool commanded = false;  // a fresh command arrived since this loop started
  bool finished_stale = false;
  franka::Errors last_errors;
};

void FrankaArm::Impl::connect() {
  const franka::RealtimeConfig rt =
      cfg.enforce_rt ? franka::RealtimeConfig::kEnforce : franka::RealtimeConfig::kIgnore;
  robot.reset();
  robot = std::make_unique<franka::Robot>(cfg.address, rt);
  robot->setCollisionBehavior(cfg.lower_torque_Nm, cfg.upper_torque_Nm, cfg.lower_force_N,
                              cfg.upper_force_N);
}

void FrankaArm::Impl::launch() {
  stop_requested.store(false);
  loop_state.store(ArmLoopState::kRunning);
  thread = std::thread([this] { run(); });
}

franka::Torques FrankaArm::Impl::on_cycle(const franka::RobotState& s) {
  // No allocation, no lock, no system call but the vDSO clock: this runs inside libfranka's 1 ms.
  const std::uint64_t now = monotonic_ns();
  cycles.fetch_add(1, std::memory_order_relaxed);
  ArmSample sample;
  sample.state.q_rad = s.q;
  sample.state.dq_radps = s.dq;
  sample.state.tau_measured_Nm = s.tau_J;
  sample.seq = ++seq;
  sample.stamp_ns = now;
  sample.finite = all_finite(s.q) && all_finite(s.dq) && all_finite(s.tau_J);
  states.write(sample);
  last_errors = s.current_errors;

  const app::Joints zero{};
  if (stop_requested.load(std::memory_order_relaxed)) {
    return franka::MotionFinished(franka::Torques(zero));
  }
  TorqueCommand c;
  const std::uint64_t timeout_ns = std::uint64_t{cfg.command_timeout_ms} * 1000000ull;
  const bool fresh = commands.read(c) && (c.stamp_ns >= now || now - c.stamp_ns <= timeout_ns) &&
                     all_finite(c.tau_Nm);
  if (fresh) {
    last_fresh_ns = now;
    commanded = true;
    return franka::Torques(c.tau_Nm);
  }
  stale.fetch_add(1, std::memory_order_relaxed);
  // Until the executive's first command the loop waits longer: the executive starts its frames
  // after the arms (and after the loop's own start-up).
  const std::uint32_t limit_ms = commanded ? cfg.stop_after_ms : cfg.first_command_timeout_ms;
  if (now - last_fresh_ns > std::uint64_t{limit_ms} * 1000000ull) {
    finished_stale = true;
    return franka::MotionFinished(franka::Torques(zero));
  }
  return franka::Torques(zero);  // the robot still compensates gravity
}

void FrankaArm::Impl::finish(const std::string& text, const std::string& errors) {
  {
    std::lock_guard<std::mutex> lock(status_mutex);
    error = text;
    current_errors = errors;
  }
  loop_state.store(ArmLoopState::kStopped);
}

void FrankaArm::Impl::run() {
  sched_param param{};
  param.sched_priority = cfg.rt_priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc != 0) {
    const std::string why = who + ": SCHED_FIFO priority " + std::to_string(cfg.rt_priority) +
                            " is not permitted (" + std::strerror(rc) + ")";
    if (cfg.enforce_rt) {
      finish(why + "; the FCI loop did not start (allow rtprio in limits.conf or run as root)", "");
      return;
    }
    static std::atomic<bool> warned{false};
    if (!warned.exchange(true)) {
      std::fprintf(stderr, "harmoni: %s; the FCI loop runs at normal priority\n", why.c_str());
    }
  }

  last_fresh_ns = monotonic_ns();
  commanded = false;
  finished_stale = false;
  last_errors = franka::Errors();
  std::string text;
  const franka::Errors* log_errors = nullptr;
  franka::Errors from_log;
  bool network = false;
  try {
    robot->control([this](const franka::RobotState& s, franka::Duration) { return on_cycle(s); },
                   /*limit_rate=*/true, cfg.cutoff_hz);
    if (finished_stale && !stop_requested.load()) {
      text = who + ": no torque command for " +
             std::to_string(commanded ? cfg.stop_after_ms : cfg.first_command_timeout_ms) + " ms" +
             (commanded ? "" : " after the loop started") +
             ": the motion was finished (recover to restart)";
    }
  } catch (const franka::ControlException& e) {
    text = std::string("ControlException: ") + e.what();
    if (!e.log.empty()) {
      from_log = e.log.back().state.current_errors;
      log_errors = &from_log;
    }
  } catch (const franka::NetworkException& e) {
    text = std::string("NetworkException: ") + e.what();
    network = true;
  } catch (const franka::RealtimeException& e) {
    text = std::string("RealtimeException: ") + e.what();
  } catch (const franka::InvalidOperationException& e) {
    text = std::string("InvalidOperationException: ") + e.what();
  } catch (const franka::Exception& e) {
    text = std::string("franka::Exception: ") + e.what();
  } catch (const std::invalid_argument& e) {
    text = std::string("std::invalid_argument: ") + e.what();
  } catch (const std::exception& e) {
    text = std::string("std::exception: ") + e.what();
  } catch (...) {
    text = "unknown exception in the FCI loop";
  }

  // The arm's errors: the newest state that has any (the exception's log, the last state the
  // callback saw, or the robot's state now), else none.
  std::string errors;
  if (log_errors != nullptr && static_cast<bool>(*log_errors)) {
    errors = static_cast<std::string>(*log_errors);
  } else if (static_cast<bool>(last_errors)) {
    errors = static_cast<std::string>(last_errors);
  } else if (!text.empty() && !network) {
    try {
      const franka::RobotState now = robot->readOnce();
      if (static_cast<bool>(now.current_errors)) {
        errors = static_cast<std::string>(now.current_errors);
      }
    } catch (...) {  // the connection may be gone as well; the text says what ended the loop
    }
  }
  finish(text, errors);
}

FrankaArm::FrankaArm(FrankaArmConfig cfg) : impl_(std::make_unique<Impl>(std::move(cfg))) {}

FrankaArm::~FrankaArm() { stop(); }

std::string FrankaArm::start() {
  std::lock_guard<std::mutex> lock(impl_->control_mutex);
  if (impl_->loop_state.load() != ArmLoopState::kIdle) {
    return impl_->who + ": already started (recover() restarts a stopped loop)";
  }
  std::string bad = check_config(impl_->cfg);
  if (!bad.empty()) return bad;
  impl_->loop_state.store(ArmLoopState::kConnecting);
  try {
    impl_->connect();
  } catch (const std::exception& e) {
    std::string text =
        impl_->who + ": cannot connect to FCI at " + impl_->cfg.address + ": " + e.what();
    impl_->robot.reset();
    impl_->finish(text, "");
    return text;
  }
  impl_->launch();
  return "";
}

void FrankaArm::stop() {
  std::lock_guard<std::mutex> lock(impl_->control_mutex);
  impl_->stop_requested.store(true);
  if (impl_->thread.joinable()) impl_->thread.join();
}

bool FrankaArm::latest(ArmSample& s) const { return impl_->states.read(s); }

void FrankaArm::command(const app::Joints& tau_Nm, std::uint64_t stamp_ns) {
  if (!all_finite(tau_Nm)) {
    impl_->nonfinite.fetch_add(1, std::memory_order_relaxed);
    return;  // the previous command ages out; nothing non-finite reaches libfranka
  }
  impl_->commands.write(TorqueCommand{tau_Nm, stamp_ns});
}

ArmStatus FrankaArm::status() const {
  ArmStatus s;
  s.state = impl_->loop_state.load();
  s.cycles = impl_->cycles.load();
  s.stale_commands = impl_->stale.load();
  s.nonfinite_commands = impl_->nonfinite.load();
  s.restarts = impl_->restarts.load();
  std::lock_guard<std::mutex> lock(impl_->status_mutex);
  s.error = impl_->error;
  s.current_errors = impl_->current_errors;
  return s;
}

std::string FrankaArm::recover() {
  std::lock_guard<std::mutex> lock(impl_->control_mutex);
  const ArmLoopState st = impl_->loop_state.load();
  if (st == ArmLoopState::kIdle) return impl_->who + ": not started";
  if (st != ArmLoopState::kStopped) return impl_->who + ": the control loop is still running";
  if (impl_->thread.joinable()) impl_->thread.join();
  try {
    if (!impl_->robot) impl_->connect();
    try {
      impl_->robot->automaticErrorRecovery();
    } catch (const franka::NetworkException&) {
      impl_->connect();  // the connection was lost: a new franka::Robot, then recover
      impl_->robot->automaticErrorRecovery();
    }
  } catch (const std::exception& e) {
    return impl_->who + ": recovery failed: " + e.what();
  }
  impl_->finish("", "");
  impl_->restarts.fetch_add(1);
  impl_->launch();
  return "";
}

}  // namespace harmoni::hal
