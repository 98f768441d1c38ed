// The Franka Hand (franka_hand.hpp): franka::Gripper on a worker thread, because grasp and move
// block for seconds. The executive's side (command, latest, take_result) is wait-free.
#include "hal/franka/franka_hand.hpp"

#include <franka/exception.h>
#include <franka/gripper.h>
#include <franka/gripper_state.h>
#include <time.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "hal/common/monotonic_clock.hpp"
#include "hal/franka/mailbox.hpp"

namespace harmoni::hal {

namespace {

struct ResultText {
  std::array<char, 192> text{};
};

}  // namespace

struct FrankaHand::Impl {
  explicit Impl(FrankaHandConfig c) : cfg(std::move(c)) {}

  void run();
  bool sleep_or_stop(std::uint32_t ms);  // false: stop requested
  bool publish_state(HandSample& s);     // false: the state could not be read
  void push_result(const std::string& text);
  void act(const app::GripperCommand& c);

  const FrankaHandConfig cfg;
  std::unique_ptr<franka::Gripper> gripper;
  std::thread worker;

  Mailbox<app::GripperCommand> commands;  // executive -> worker
  Mailbox<HandSample> samples;            // worker -> executive

  // Results: a single-producer single-consumer ring of fixed texts (worker -> executive).
  static constexpr std::uint32_t kResults = 8;
  std::array<ResultText, kResults> results{};
  std::atomic<std::uint32_t> head{0}, tail{0};
  ResultText taken{};  // the executive's copy, valid until its next take_result()

  std::mutex wake_mutex;
  std::condition_variable wake;
  bool stopping = false;

  mutable std::mutex status_mutex;
  HandStatus status;
  std::uint64_t seq = 0;  // worker only
};

bool FrankaHand::Impl::sleep_or_stop(std::uint32_t ms) {
  std::unique_lock<std::mutex> lock(wake_mutex);
  wake.wait_for(lock, std::chrono::milliseconds(ms), [this] { return stopping; });
  return !stopping;
}

bool FrankaHand::Impl::publish_state(HandSample& s) {
  try {
    const franka::GripperState g = gripper->readOnce();
    s.state.width_m = g.width;
    s.state.grasped = g.is_grasped;
    s.seq = ++seq;
    s.stamp_ns = monotonic_ns();
    samples.write(s);
    return true;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(status_mutex);
    status.last_result = std::string("reading the Hand's state failed: ") + e.what();
    return false;
  }
}

void FrankaHand::Impl::push_result(const std::string& text) {
  {
    std::lock_guard<std::mutex> lock(status_mutex);
    status.last_result = text;
  }
  const std::uint32_t h = head.load(std::memory_order_relaxed);
  if (h - tail.load(std::memory_order_acquire) >= kResults) return;  // unread ones stay; see status
  ResultText& r = results[h % kResults];
  std::snprintf(r.text.data(), r.text.size(), "%s", text.c_str());
  head.store(h + 1, std::memory_order_release);
}

void FrankaHand::Impl::act(const app::GripperCommand& c) {
  {
    std::lock_guard<std::mutex> lock(status_mutex);
    status.busy = true;
  }
  bool ok = false;
  std::string failure;
  try {
    ok = c.close ? gripper->grasp(c.width_m, cfg.speed_mps, cfg.force_N, cfg.epsilon_inner_m,
                                  cfg.epsilon_outer_m)
                 : gripper->move(c.width_m, cfg.speed_mps);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  HandSample now;
  const bool have = publish_state(now);
  char width[32] = "?";
  if (have) std::snprintf(width, sizeof width, "%.3f m", now.state.width_m);
  char target[32];
  std::snprintf(target, sizeof target, "%.3f m", c.width_m);

  std::string text;
  if (c.close) {
    if (ok) {
      text = std::string("grasp held at ") + width;
    } else if (!failure.empty()) {
      text = "grasp failed: " + failure;
    } else {
      text = std::string("grasp failed: no object of ") + target + " between the fingers (at " +
             width + ")";
    }
  } else {
    if (ok) {
      text = std::string("opened to ") + width;
    } else {
      text = std::string("open failed: ") +
             (failure.empty() ? std::string("the fingers did not reach ") + target : failure);
    }
  }
  {
    std::lock_guard<std::mutex> lock(status_mutex);
    status.busy = false;
    (c.close ? status.grasps : status.moves) += 1;
    if (!ok) status.failures += 1;
  }
  push_result(text);
}

void FrankaHand::Impl::run() {
  bool acted = false;
  bool last_close = false;
  do {
    app::GripperCommand c;
    if (commands.read(c) && (!acted || c.close != last_close)) {
      acted = true;
      last_close = c.close;
      act(c);
    } else {
      HandSample s;
      publish_state(s);
    }
  } while (sleep_or_stop(cfg.state_period_ms));
}

FrankaHand::FrankaHand(FrankaHandConfig cfg) : impl_(std::make_unique<Impl>(std::move(cfg))) {}

FrankaHand::~FrankaHand() { stop(); }

std::string FrankaHand::start() {
  if (impl_->worker.joinable()) return "hand: already started";
  if (impl_->cfg.address.empty()) return "hand: no FCI address given";
  try {
    impl_->gripper = std::make_unique<franka::Gripper>(impl_->cfg.address);
  } catch (const std::exception& e) {
    std::string text =
        "hand: cannot connect to the Franka Hand at " + impl_->cfg.address + ": " + e.what();
    std::lock_guard<std::mutex> lock(impl_->status_mutex);
    impl_->status.last_result = text;
    return text;
  }
  {
    std::lock_guard<std::mutex> lock(impl_->status_mutex);
    impl_->status.connected = true;
  }
  {
    std::lock_guard<std::mutex> lock(impl_->wake_mutex);
    impl_->stopping = false;
  }
  impl_->worker = std::thread([this] { impl_->run(); });
  return "";
}

void FrankaHand::stop() {
  if (!impl_->worker.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(impl_->wake_mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  if (status().busy) {
    try {
      impl_->gripper->stop();          // ends a running grasp or move early
    } catch (const std::exception&) {  // the worker's call then ends by itself
    }
  }
  impl_->worker.join();
  std::lock_guard<std::mutex> lock(impl_->status_mutex);
  impl_->status.connected = false;
}

void FrankaHand::command(const app::GripperCommand& cmd) { impl_->commands.write(cmd); }

bool FrankaHand::latest(HandSample& s) const { return impl_->samples.read(s); }

const char* FrankaHand::take_result() {
  const std::uint32_t t = impl_->tail.load(std::memory_order_relaxed);
  if (t == impl_->head.load(std::memory_order_acquire)) return nullptr;
  impl_->taken = impl_->results[t % Impl::kResults];
  impl_->tail.store(t + 1, std::memory_order_release);
  return impl_->taken.text.data();
}

HandStatus FrankaHand::status() const {
  std::lock_guard<std::mutex> lock(impl_->status_mutex);
  return impl_->status;
}

}  // namespace harmoni::hal
