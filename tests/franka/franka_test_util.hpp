#pragma once
// Shared by the FCI adapter tests: polling with a generous deadline (not a timing assertion: a
// loaded machine only makes the wait longer), the skip for qemu-user, a test arm config.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "hal/franka/franka_arm.hpp"

namespace harmoni::test {

// True as soon as pred() holds; false if it did not within 10 s.
inline bool eventually(const std::function<bool()>& pred) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

inline hal::FrankaArmConfig test_arm_config(const std::string& name, const std::string& address) {
  hal::FrankaArmConfig c;
  c.name = name;
  c.address = address;
  c.lower_torque_Nm.fill(20.0);
  c.upper_torque_Nm.fill(40.0);
  c.lower_force_N.fill(20.0);
  c.upper_force_N.fill(40.0);
  c.enforce_rt = false;          // the test machine has no PREEMPT_RT kernel
  c.command_timeout_ms = 60000;  // one command lasts the test unless a test says otherwise
  c.stop_after_ms = 60000;
  return c;
}

}  // namespace harmoni::test

// qemu-user hangs on threads (the aarch64 run): the threaded tests skip there.
#ifdef HARMONI_UNDER_QEMU_USER
#define HARMONI_SKIP_THREADED_UNDER_QEMU() GTEST_SKIP() << "threads hang under qemu-user"
#else
#define HARMONI_SKIP_THREADED_UNDER_QEMU() (void)0
#endif
