// franka::Gripper of the stand-in: every call goes to the installed bench's HandPhysics and blocks
// as long as it does. Members are thread-safe (stop() may be called while grasp() runs).
#include "franka/gripper.h"

#include <mutex>
#include <utility>

#include "franka/exception.h"
#include "franka_standin/bench.h"

namespace franka {

namespace {
constexpr uint16_t kGripperServerVersion = 3;  // research_interface::gripper::kVersion of 0.9.2
}  // namespace

struct Gripper::Impl {
  std::shared_ptr<franka_standin::Bench> bench;  // keeps the hand alive
  franka_standin::HandPhysics* hand = nullptr;
  std::mutex read_mutex;  // readOnce: one at a time
};

Gripper::Gripper(const std::string& franka_address) : impl_(std::make_unique<Impl>()) {
  impl_->bench = franka_standin::installed_bench();
  impl_->hand = impl_->bench ? impl_->bench->hand(franka_address) : nullptr;
  if (impl_->hand == nullptr) {
    throw NetworkException("libfranka gripper: Connection to '" + franka_address +
                           "' failed: no Franka Hand answers there (the stand-in's bench has "
                           "no hand at this address).");
  }
}

Gripper::Gripper(Gripper&& gripper) noexcept : impl_(std::move(gripper.impl_)) {}
Gripper& Gripper::operator=(Gripper&& gripper) noexcept {
  impl_ = std::move(gripper.impl_);
  return *this;
}
Gripper::~Gripper() noexcept = default;

bool Gripper::homing() const { return impl_->hand->homing(); }

bool Gripper::grasp(double width, double speed, double force, double epsilon_inner,
                    double epsilon_outer) const {
  return impl_->hand->grasp(width, speed, force, epsilon_inner, epsilon_outer);
}

bool Gripper::move(double width, double speed) const { return impl_->hand->move(width, speed); }

bool Gripper::stop() const { return impl_->hand->stop(); }

GripperState Gripper::readOnce() const {
  std::unique_lock<std::mutex> lock(impl_->read_mutex, std::try_to_lock);
  if (!lock.owns_lock()) {
    throw InvalidOperationException(
        "libfranka gripper: Cannot perform this operation while another readOnce is running.");
  }
  return impl_->hand->state();
}

Gripper::ServerVersion Gripper::serverVersion() const noexcept { return kGripperServerVersion; }

}  // namespace franka
