#pragma once
// Shared between the stand-in's translation units: the fault slot each address has, and the
// Errors flag names. Not installed, not part of the libfranka API.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

namespace standin_detail {

// The index of an Errors flag by name ("joint_reflex"), or -1.
int error_index(const std::string& name);

enum class FaultKind : std::uint8_t { kNone, kControl, kNetwork };

// One address's pending fault (set by inject_*, taken by that address's next control cycle).
struct FaultSlot {
  std::atomic<bool> pending{false};
  std::mutex mutex;  // guards the fields below
  FaultKind kind = FaultKind::kNone;
  std::string text;
  int error_flag = -1;
};

std::shared_ptr<FaultSlot> fault_slot(const std::string& address);

// Takes the slot's pending fault (kNone if there is none). Cheap when nothing is pending.
inline FaultKind take_fault(FaultSlot& slot, std::string& text, int& error_flag) {
  if (!slot.pending.load(std::memory_order_acquire)) return FaultKind::kNone;
  std::lock_guard<std::mutex> lock(slot.mutex);
  slot.pending.store(false, std::memory_order_relaxed);
  const FaultKind kind = slot.kind;
  text = slot.text;
  error_flag = slot.error_flag;
  slot.kind = FaultKind::kNone;
  return kind;
}

}  // namespace standin_detail
