// The unit tests' bench (simple_bench.h).
#include "tests/franka_standin/simple_bench.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "src/standin_internal.h"

namespace franka_standin {

namespace {
constexpr double kDt_s = 1e-3;  // one read per 1 ms cycle
}  // namespace

SimpleArm::SimpleArm(SimpleArmConfig cfg) : cfg_(cfg), q_(cfg.q0_rad) {
  history_.reserve(kHistory);
}

void SimpleArm::read(franka::RobotState& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < 7; ++i) {
    const double ddq = (tau_[i] - cfg_.damping_Nms * dq_[i]) / cfg_.inertia_kgm2;
    dq_[i] += ddq * kDt_s;
    q_[i] += dq_[i] * kDt_s;
  }
  s.q = q_;
  s.dq = dq_;
  s.tau_J = tau_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (nan_field_ == StateField::kQ) s.q[0] = nan;
  if (nan_field_ == StateField::kDq) s.dq[0] = nan;
  if (nan_field_ == StateField::kTauJ) s.tau_J[0] = nan;
  s.current_errors = franka::Errors(flags_);
  reads_.fetch_add(1);
}

void SimpleArm::command(const std::array<double, 7>& tau_J_d) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (double t : tau_J_d) {
    if (!std::isfinite(t)) nonfinite_.fetch_add(1);
  }
  tau_ = tau_J_d;
  if (history_.size() < kHistory) history_.push_back(tau_J_d);
  commands_.fetch_add(1);
}

void SimpleArm::set_moving(bool moving) {
  moving_.store(moving);
  if (!moving) {
    std::lock_guard<std::mutex> lock(mutex_);
    tau_ = {};  // the robot holds with gravity compensation only
  }
}

void SimpleArm::set_collision_behavior(const std::array<double, 7>& /*lower_torque_Nm*/,
                                       const std::array<double, 7>& upper_torque_Nm,
                                       const std::array<double, 6>& /*lower_force_N*/,
                                       const std::array<double, 6>& /*upper_force_N*/) {
  std::lock_guard<std::mutex> lock(mutex_);
  upper_torque_ = upper_torque_Nm;
}

void SimpleArm::recover() {
  std::lock_guard<std::mutex> lock(mutex_);
  flags_ = {};
  recoveries_.fetch_add(1);
}

void SimpleArm::put_nan(StateField field) {
  std::lock_guard<std::mutex> lock(mutex_);
  nan_field_ = field;
}

void SimpleArm::raise_flag(const std::string& error_flag) {
  const int index = standin_detail::error_index(error_flag);
  if (index < 0) {
    throw std::invalid_argument("SimpleArm::raise_flag: '" + error_flag +
                                "' is not a franka::Errors flag");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  flags_[static_cast<std::size_t>(index)] = true;
}

std::vector<std::array<double, 7>> SimpleArm::command_history() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return history_;
}

std::array<double, 7> SimpleArm::last_command() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tau_;
}

std::array<double, 7> SimpleArm::upper_torque_Nm() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return upper_torque_;
}

SimpleHand::SimpleHand(SimpleHandConfig cfg)
    : cfg_(cfg), width_m_(cfg.max_width_m), object_width_m_(cfg.object_width_m) {}

void SimpleHand::block(std::uint32_t ms) {
  std::unique_lock<std::mutex> lock(mutex_);
  stop_requested_ = false;
  stop_cv_.wait_for(lock, std::chrono::milliseconds(ms), [this] { return stop_requested_; });
}

bool SimpleHand::move(double width_m, double /*speed_mps*/) {
  in_call_.store(true);
  block(cfg_.move_block_ms);
  std::lock_guard<std::mutex> lock(mutex_);
  const bool ok = width_m >= 0.0 && width_m <= cfg_.max_width_m;
  if (ok) {
    width_m_ = width_m;
    grasped_ = false;
  }
  moves_.fetch_add(1);
  in_call_.store(false);
  return ok;
}

bool SimpleHand::grasp(double width_m, double /*speed_mps*/, double /*force_N*/, double eps_inner_m,
                       double eps_outer_m) {
  in_call_.store(true);
  block(cfg_.grasp_block_ms);
  std::lock_guard<std::mutex> lock(mutex_);
  // The fingers close until they meet the object (or each other).
  width_m_ = object_width_m_ > 0.0 ? object_width_m_ : 0.0;
  grasped_ = width_m - eps_inner_m < width_m_ && width_m_ < width_m + eps_outer_m;
  grasps_.fetch_add(1);
  in_call_.store(false);
  return grasped_;
}

franka::GripperState SimpleHand::state() {
  std::lock_guard<std::mutex> lock(mutex_);
  franka::GripperState s;
  s.width = width_m_;
  s.max_width = cfg_.max_width_m;
  s.is_grasped = grasped_;
  s.temperature = 30;
  s.time = franka::Duration(states_.fetch_add(1) + 1);
  return s;
}

bool SimpleHand::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stop_requested_ = true;
  stop_cv_.notify_all();
  return true;
}

void SimpleHand::set_object_width(double width_m) {
  std::lock_guard<std::mutex> lock(mutex_);
  object_width_m_ = width_m;
}

SimpleArm& SimpleBench::add_arm(const std::string& address, SimpleArmConfig cfg) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = arms_[address];
  slot = std::make_unique<SimpleArm>(cfg);
  return *slot;
}

SimpleHand& SimpleBench::add_hand(const std::string& address, SimpleHandConfig cfg) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = hands_[address];
  slot = std::make_unique<SimpleHand>(cfg);
  return *slot;
}

ArmPhysics* SimpleBench::arm(const std::string& address) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = arms_.find(address);
  return it == arms_.end() ? nullptr : it->second.get();
}

HandPhysics* SimpleBench::hand(const std::string& address) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = hands_.find(address);
  return it == hands_.end() ? nullptr : it->second.get();
}

}  // namespace franka_standin
