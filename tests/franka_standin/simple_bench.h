#pragma once
// A bench for unit tests of the FCI adapter (franka_standin/bench.h): each arm a per-joint damped
// integrator driven by the commanded torque, each Hand a pair of fingers whose grasp and move
// block for a configurable time. Hooks put NaN into a state field or raise an Errors flag, and
// every torque the stand-in hands over is recorded.
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "franka_standin/bench.h"

namespace franka_standin {

struct SimpleArmConfig {
  double inertia_kgm2 = 1.0;  // per joint
  double damping_Nms = 5.0;   // per joint, N m s / rad
  std::array<double, 7> q0_rad{{0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785}};
};

enum class StateField : std::uint8_t { kNone, kQ, kDq, kTauJ };

class SimpleArm : public ArmPhysics {
 public:
  explicit SimpleArm(SimpleArmConfig cfg);
  void read(franka::RobotState& s) override;
  void command(const std::array<double, 7>& tau_J_d) override;
  void set_moving(bool moving) override;
  void set_collision_behavior(const std::array<double, 7>& lower_torque_Nm,
                              const std::array<double, 7>& upper_torque_Nm,
                              const std::array<double, 6>& lower_force_N,
                              const std::array<double, 6>& upper_force_N) override;
  void recover() override;

  // --- test hooks (any thread) ---
  void put_nan(StateField field);  // every later read() has NaN in joint 0 of that field
  void raise_flag(const std::string& error_flag);  // set in read() until recover()

  std::uint64_t reads() const { return reads_.load(); }
  std::uint64_t commands() const { return commands_.load(); }
  bool moving() const { return moving_.load(); }
  std::uint64_t nonfinite_commands() const { return nonfinite_.load(); }
  std::vector<std::array<double, 7>> command_history() const;  // the first kHistory commands
  std::array<double, 7> last_command() const;
  std::array<double, 7> upper_torque_Nm() const;
  std::uint64_t recoveries() const { return recoveries_.load(); }

  static constexpr std::size_t kHistory = 4096;

 private:
  const SimpleArmConfig cfg_;
  mutable std::mutex mutex_;
  std::array<double, 7> q_{}, dq_{}, tau_{};
  std::array<double, 7> upper_torque_{};
  std::vector<std::array<double, 7>> history_;
  StateField nan_field_ = StateField::kNone;
  std::array<bool, 41> flags_{};
  std::atomic<std::uint64_t> reads_{0}, commands_{0}, nonfinite_{0}, recoveries_{0};
  std::atomic<bool> moving_{false};
};

struct SimpleHandConfig {
  std::uint32_t grasp_block_ms = 0;  // how long grasp() blocks
  std::uint32_t move_block_ms = 0;   // how long move() blocks
  double object_width_m = 0.04;      // what lies between the fingers; 0: nothing
  double max_width_m = 0.08;
};

class SimpleHand : public HandPhysics {
 public:
  explicit SimpleHand(SimpleHandConfig cfg);
  bool move(double width_m, double speed_mps) override;
  bool grasp(double width_m, double speed_mps, double force_N, double eps_inner_m,
             double eps_outer_m) override;
  franka::GripperState state() override;
  bool stop() override;

  void set_object_width(double width_m);
  std::uint64_t grasps() const { return grasps_.load(); }
  std::uint64_t moves() const { return moves_.load(); }
  bool in_call() const { return in_call_.load(); }

 private:
  void block(std::uint32_t ms);  // returns early on stop()

  const SimpleHandConfig cfg_;
  std::mutex mutex_;
  std::condition_variable stop_cv_;
  bool stop_requested_ = false;
  double width_m_;
  double object_width_m_;
  bool grasped_ = false;
  std::atomic<std::uint64_t> grasps_{0}, moves_{0}, states_{0};
  std::atomic<bool> in_call_{false};
};

class SimpleBench : public Bench {
 public:
  SimpleArm& add_arm(const std::string& address, SimpleArmConfig cfg = {});
  SimpleHand& add_hand(const std::string& address, SimpleHandConfig cfg = {});
  ArmPhysics* arm(const std::string& address) override;
  HandPhysics* hand(const std::string& address) override;

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<SimpleArm>> arms_;
  std::map<std::string, std::unique_ptr<SimpleHand>> hands_;
};

}  // namespace franka_standin
