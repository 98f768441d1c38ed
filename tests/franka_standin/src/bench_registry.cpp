// The installed bench and the per-address fault slots (franka_standin/bench.h).
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "franka_standin/bench.h"
#include "standin_internal.h"

namespace {

struct Registry {
  std::mutex mutex;
  std::shared_ptr<franka_standin::Bench> bench;
  std::map<std::string, std::shared_ptr<standin_detail::FaultSlot>> faults;
};

Registry& registry() {
  static Registry r;
  return r;
}

void inject(const std::string& address, standin_detail::FaultKind kind, const std::string& text,
            int error_flag) {
  auto slot = standin_detail::fault_slot(address);
  std::lock_guard<std::mutex> lock(slot->mutex);
  slot->kind = kind;
  slot->text = text;
  slot->error_flag = error_flag;
  slot->pending.store(true, std::memory_order_release);
}

}  // namespace

namespace standin_detail {

std::shared_ptr<FaultSlot> fault_slot(const std::string& address) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto& slot = r.faults[address];
  if (!slot) slot = std::make_shared<FaultSlot>();
  return slot;
}

}  // namespace standin_detail

namespace franka_standin {

void install_bench(std::shared_ptr<Bench> bench) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.bench = std::move(bench);
}

std::shared_ptr<Bench> installed_bench() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.bench;
}

void inject_control_exception(const std::string& address, const std::string& text,
                              const std::string& error_flag) {
  int index = -1;
  if (!error_flag.empty()) {
    index = standin_detail::error_index(error_flag);
    if (index < 0) {
      throw std::invalid_argument("inject_control_exception: '" + error_flag +
                                  "' is not a franka::Errors flag (e.g. joint_reflex)");
    }
  }
  inject(address, standin_detail::FaultKind::kControl, text, index);
}

void inject_network_exception(const std::string& address, const std::string& text) {
  inject(address, standin_detail::FaultKind::kNetwork, text, -1);
}

}  // namespace franka_standin
