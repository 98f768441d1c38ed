#pragma once
// The arm plant of the simulator (DESIGN §4, issue 7): both Pandas, the Franka Hand on each, the
// Hunter as a kinematically moved mount, the bin, the stand and the object, in one MuJoCo 2.2.2
// model (scene_mjcf.hpp). One step = 1 ms.
//
// FCI semantics (panda.md §3.3): the commanded torque tau_d is applied on top of the gravity
// torque of the arm's own chain (hand and fingers included, the grasped object not, as an FCI
// without a configured load), computed by the plant from the MuJoCo model every step. Coriolis
// is not compensated. Joint friction (Gaz et al.'s f_v as damping, f_c as frictionloss) is in the
// model and is not compensated either, i.e. the simulated arm is somewhat stickier than the real
// one, whose FCI removes motor friction. tau_measured is the torque the joint drive applied,
// tau_d + gravity (what the real tau_J reads without external load and friction).
//
// Not real-time safe in load(); step() and the getters do not allocate.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "hal/sim/mujoco/scene_mjcf.hpp"

struct mjModel_;
struct mjData_;

namespace harmoni::sim {

using Joints7 = std::array<double, 7>;

enum class Arm : int { kLra = 0, kFra = 1 };

// A frame: origin p and axes as the columns of R, in the world unless said otherwise.
struct FramePose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

class ArmPlant {
 public:
  ArmPlant();
  ~ArmPlant();
  ArmPlant(const ArmPlant&) = delete;
  ArmPlant& operator=(const ArmPlant&) = delete;

  // Loads an MJCF file, or the built-in scene (scene_mjcf(config)) when the path is empty, and
  // puts both arms at Franka's ready pose with open grippers. Returns "" on success, else a
  // sentence saying what was wrong; on failure the previous model (if any) is kept.
  std::string load(const std::string& path_or_empty_for_builtin,
                   const SceneConfig& config = SceneConfig{});
  bool loaded() const { return m_ != nullptr; }

  // The Hunter's pose in the world (rear-axle midpoint, x forward, yaw counter-clockwise), used
  // from the next step on. The FRA does not feel the base's accelerations (the mount teleports).
  void set_base_pose(double x_m, double y_m, double yaw_rad);
  // Places the object (its centre) at a world position, at rest, upright.
  void set_object_position(double x_m, double y_m, double z_m);
  // Moves the stand (its foot centre) on the floor; the object is not moved.
  void set_stand_position(double x_m, double y_m);
  // Sets an arm's joints (zero velocity) and recomputes the kinematics; for scenario starts and
  // tests, not for control.
  void set_arm_configuration(Arm arm, const Joints7& q_rad);

  // Advances 1 ms. tau_*: FCI desired torques (no gravity), clamped to the effort limits, a
  // non-finite entry counts as 0. gripper_close: the FRA hand closes (force-limited) or opens.
  // hand_force_on_lra_flange_N: the operator's hand force at the LRA flange origin, in the LRA
  // base frame.
  void step(const Joints7& tau_lra_Nm, const Joints7& tau_fra_Nm, bool gripper_close,
            const std::array<double, 3>& hand_force_on_lra_flange_N);
  // The same with the hand's whole wrench (force N, then moment Nm) at the flange origin, in the
  // LRA base frame: the operator also twists the flange (eq. 8's rotation γ).
  void step_wrench(const Joints7& tau_lra_Nm, const Joints7& tau_fra_Nm, bool gripper_close,
                   const std::array<double, 6>& hand_wrench_on_lra_flange);

  app::ArmState lra_state() const { return arm_state(Arm::kLra); }
  app::ArmState fra_state() const { return arm_state(Arm::kFra); }
  app::ArmState arm_state(Arm arm) const;
  // The gravity torque the plant added in the last step (the FCI's tau_g).
  const Joints7& gravity_torque(Arm arm) const { return arms_[idx(arm)].tau_gravity_Nm; }
  // Computes the gravity torque for the current configuration now.
  Joints7 compute_gravity_torque(Arm arm);

  app::GripperState gripper_state() const;  // the FRA's hand
  double gripper_width_m() const;
  // Closed command, and both fingers touch the object.
  bool object_held() const { return object_held_; }
  Eigen::Vector3d object_position() const;
  FramePose object_pose() const;  // its centre and axes (the rendered camera's marker)
  // The object's centre inside the bin's inner volume.
  bool object_in_bin() const;

  // Collision events: a pair of bodies, at least one of them an arm link (hand and fingers
  // included), that starts touching. Not counted: finger-object contact; contacts within one
  // arm (self-collision is not modelled); link0/link1 with their bench or deck.
  std::uint64_t collision_count() const { return collision_count_; }
  int collisions_now() const { return collisions_now_; }

  FramePose fra_flange_pose() const { return body_pose(arms_[1].body_flange); }
  FramePose fra_tcp_pose() const { return body_pose(arms_[1].body_tcp); }
  // Eye-in-hand camera: origin 5 cm along flange x, optical z along flange z (x, y as the
  // flange's; firmware/modes/poses.hpp).
  FramePose fra_camera_pose() const;
  FramePose flange_pose(Arm arm) const { return body_pose(arms_[idx(arm)].body_flange); }
  FramePose tcp_pose(Arm arm) const { return body_pose(arms_[idx(arm)].body_tcp); }
  FramePose arm_base_pose(Arm arm) const { return body_pose(arms_[idx(arm)].body_link0); }

  std::uint64_t steps() const { return steps_; }
  double time_s() const;
  // MuJoCo raised an instability warning (bad qacc, solver) since load.
  bool unstable() const;

  // The raw model for other sim parts (lidar ray casting with mj_ray, rendering, tests).
  const mjModel_* model() const { return m_; }
  // For tests and tuning (e.g. switching joint friction off); changes apply from the next step.
  mjModel_* mutable_model() { return m_; }
  mjData_* data() {
    refresh_kinematics();
    return d_;
  }
  const mjData_* data() const {
    refresh_kinematics();
    return d_;
  }

 private:
  struct ArmIds {
    int body_link0 = -1, body_link1 = -1, body_flange = -1, body_tcp = -1;
    int body_finger[2] = {-1, -1};
    std::array<int, 7> joint{}, qpos{}, dof{};
    int finger_qpos[2] = {-1, -1};
    int finger_act[2] = {-1, -1};
    Joints7 effort_Nm{};
    Joints7 tau_cmd_Nm{};
    Joints7 tau_gravity_Nm{};
  };
  static std::size_t idx(Arm a) { return static_cast<std::size_t>(a); }
  std::string bind();
  void gravity_into(ArmIds& arm);
  void update_contacts();
  FramePose body_pose(int body) const;
  // Positions change in step() and the setters; the pose getters run mj_kinematics once after.
  void refresh_kinematics() const;

  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::array<ArmIds, 2> arms_{};
  int body_base_ = -1, body_stand_ = -1, body_object_ = -1, site_bin_ = -1, site_camera_ = -1;
  int object_qpos_ = -1, object_dof_ = -1;
  int lra_base_yaw_body_ = -1;
  std::vector<std::uint8_t> owner_;      // per body: 0 env, 1 LRA, 2 FRA, 3 object
  std::vector<std::uint8_t> pair_prev_;  // nbody x nbody, touching in the previous step
  std::vector<std::uint8_t> pair_now_;
  mutable bool kinematics_stale_ = false;
  bool gripper_close_ = false;
  bool object_held_ = false;
  std::uint64_t collision_count_ = 0;
  int collisions_now_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace harmoni::sim
