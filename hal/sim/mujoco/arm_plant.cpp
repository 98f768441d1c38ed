#include "hal/sim/mujoco/arm_plant.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "generated/panda_kinematics.hpp"

namespace harmoni::sim {
namespace {

constexpr double kStep_s = 0.001;
// Franka's ready pose (panda.md §1.3).
constexpr Joints7 kReady_rad = {
    0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483};
constexpr const char* kPrefix[2] = {"lra_", "fra_"};
constexpr std::uint8_t kOwnerEnv = 0, kOwnerLra = 1, kOwnerFra = 2, kOwnerObject = 3;

void warning_to_stderr(const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); }

FramePose pose_from(const mjtNum* xpos, const mjtNum* xmat) {
  FramePose f;
  for (int r = 0; r < 3; ++r) {
    f.p(r) = xpos[r];
    for (int c = 0; c < 3; ++c) f.R(r, c) = xmat[3 * r + c];
  }
  return f;
}

bool starts_with(const char* s, const char* prefix) {
  return s != nullptr && std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

}  // namespace

ArmPlant::ArmPlant() = default;

ArmPlant::~ArmPlant() {
  if (d_ != nullptr) mj_deleteData(d_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

std::string ArmPlant::load(const std::string& path, const SceneConfig& config) {
  // MuJoCo's default warning handler writes MUJOCO_LOG.TXT into the working directory.
  if (mju_user_warning == nullptr) mju_user_warning = warning_to_stderr;
  char error[1000] = "";
  mjModel* m = nullptr;
  std::string what;
  if (path.empty()) {
    const std::string text = scene_mjcf(config);
    auto vfs = std::make_unique<mjVFS>();  // 2 MB of fixed arrays: not on the stack
    mj_defaultVFS(vfs.get());
    const char* name = "harmoni_builtin_scene.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(text.size())) != 0) {
      return "internal error: could not stage the built-in MJCF in MuJoCo's virtual file system.";
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], text.data(), text.size());
    m = mj_loadXML(name, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    what = "the built-in scene";
  } else {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
      return "cannot read the MJCF file '" + path + "': " + std::strerror(errno) +
             ". Give the path of an MJCF scene, or an empty path for the built-in scene.";
    }
    std::fclose(f);
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    what = "'" + path + "'";
  }
  if (m == nullptr) return "MuJoCo could not load " + what + ": " + error;

  mjModel* old_m = m_;
  mjData* old_d = d_;
  m_ = m;
  d_ = mj_makeData(m_);
  const std::string bind_error = bind();
  if (!bind_error.empty()) {
    mj_deleteData(d_);
    mj_deleteModel(m_);
    m_ = old_m;
    d_ = old_d;
    return "the model " + what + " is not a HARMONI scene: " + bind_error;
  }
  if (old_d != nullptr) mj_deleteData(old_d);
  if (old_m != nullptr) mj_deleteModel(old_m);

  gripper_close_ = false;
  object_held_ = false;
  collision_count_ = 0;
  collisions_now_ = 0;
  steps_ = 0;
  for (ArmIds& a : arms_) {
    for (int k = 0; k < 7; ++k) d_->qpos[a.qpos[k]] = kReady_rad[static_cast<std::size_t>(k)];
    for (int f = 0; f < 2; ++f) {
      d_->qpos[a.finger_qpos[f]] = kFingerOpenTarget_m;
      d_->ctrl[a.finger_act[f]] = kFingerOpenTarget_m;
    }
    a.tau_cmd_Nm.fill(0.0);
  }
  mj_forward(m_, d_);
  kinematics_stale_ = false;
  for (ArmIds& a : arms_) gravity_into(a);
  return "";
}

std::string ArmPlant::bind() {
  auto body = [&](const std::string& n, int& out) {
    out = mj_name2id(m_, mjOBJ_BODY, n.c_str());
    return out < 0 ? "no body named '" + n + "'" : std::string();
  };
  auto joint = [&](const std::string& n, int& qpos, int& dof, int type) -> std::string {
    const int j = mj_name2id(m_, mjOBJ_JOINT, n.c_str());
    if (j < 0) return "no joint named '" + n + "'";
    if (m_->jnt_type[j] != type) return "joint '" + n + "' has the wrong type";
    qpos = m_->jnt_qposadr[j];
    dof = m_->jnt_dofadr[j];
    return "";
  };
  std::string e;
  for (int i = 0; i < 2; ++i) {
    ArmIds& a = arms_[static_cast<std::size_t>(i)];
    const std::string p = kPrefix[i];
    if (!(e = body(p + "panda_link0", a.body_link0)).empty()) return e;
    if (!(e = body(p + "panda_link1", a.body_link1)).empty()) return e;
    if (!(e = body(p + "panda_link8", a.body_flange)).empty()) return e;
    if (!(e = body(p + "panda_hand_tcp", a.body_tcp)).empty()) return e;
    if (!(e = body(p + "panda_leftfinger", a.body_finger[0])).empty()) return e;
    if (!(e = body(p + "panda_rightfinger", a.body_finger[1])).empty()) return e;
    for (int k = 0; k < 7; ++k) {
      const std::string jn = p + "panda_joint" + std::to_string(k + 1);
      e = joint(jn, a.qpos[static_cast<std::size_t>(k)], a.dof[static_cast<std::size_t>(k)],
                mjJNT_HINGE);
      if (!e.empty()) return e;
      a.joint[static_cast<std::size_t>(k)] = mj_name2id(m_, mjOBJ_JOINT, jn.c_str());
      // MJCF joints carry no effort limit; these are the URDF's, as generated.
      a.effort_Nm[static_cast<std::size_t>(k)] =
          gen::panda::kJointEffort_Nm[static_cast<std::size_t>(k)];
    }
    for (int f = 0; f < 2; ++f) {
      int dof = 0;
      e = joint(p + "panda_finger_joint" + std::to_string(f + 1), a.finger_qpos[f], dof,
                mjJNT_SLIDE);
      if (!e.empty()) return e;
      const std::string an = p + "finger" + std::to_string(f + 1);
      a.finger_act[f] = mj_name2id(m_, mjOBJ_ACTUATOR, an.c_str());
      if (a.finger_act[f] < 0) return "no actuator named '" + an + "'";
    }
  }
  if (!(e = body("base", body_base_)).empty()) return e;
  if (m_->body_mocapid[body_base_] < 0) return "body 'base' is not a mocap body";
  if (!(e = body("stand", body_stand_)).empty()) return e;
  if (m_->body_mocapid[body_stand_] < 0) return "body 'stand' is not a mocap body";
  if (!(e = body("object", body_object_)).empty()) return e;
  if (!(e = joint("object", object_qpos_, object_dof_, mjJNT_FREE)).empty()) return e;
  site_bin_ = mj_name2id(m_, mjOBJ_SITE, "bin_volume");
  if (site_bin_ < 0) return "no site named 'bin_volume'";
  site_camera_ = mj_name2id(m_, mjOBJ_SITE, "fra_camera");
  if (site_camera_ < 0) return "no site named 'fra_camera'";

  if (std::fabs(m_->opt.timestep - kStep_s) > 1e-12) {
    char ts[32];
    std::snprintf(ts, sizeof ts, "%g", m_->opt.timestep);
    return std::string("the timestep is ") + ts +
           " s, the plant steps 1 ms: set <option timestep=\"0.001\"/>.";
  }

  owner_.assign(static_cast<std::size_t>(m_->nbody), kOwnerEnv);
  for (int b = 0; b < m_->nbody; ++b) {
    const char* n = mj_id2name(m_, mjOBJ_BODY, b);
    std::uint8_t o = kOwnerEnv;
    if (starts_with(n, "lra_panda_")) o = kOwnerLra;
    if (starts_with(n, "fra_panda_")) o = kOwnerFra;
    if (b == body_object_) o = kOwnerObject;
    owner_[static_cast<std::size_t>(b)] = o;
  }
  const std::size_t pairs = static_cast<std::size_t>(m_->nbody) * m_->nbody;
  pair_prev_.assign(pairs, 0);
  pair_now_.assign(pairs, 0);
  return "";
}

void ArmPlant::gravity_into(ArmIds& a) {
  // FCI tau_g = dV/dq of the arm's own chain (panda.md §3.3). For hinge j with axis z_j through
  // p_j, the subtree below it (mass M_j, centre c_j) gives dV/dq_j = -M_j g . (z_j x (c_j - p_j)).
  // Needs subtree_com, xaxis, xanchor of this state (mj_fwdPosition: mj_step1 or mj_forward).
  const mjtNum* g = m_->opt.gravity;
  for (std::size_t k = 0; k < 7; ++k) {
    const int j = a.joint[k];
    const int b = m_->jnt_bodyid[j];
    const mjtNum* z = d_->xaxis + 3 * j;
    const mjtNum* p = d_->xanchor + 3 * j;
    const mjtNum* c = d_->subtree_com + 3 * b;
    const mjtNum r[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]};
    const mjtNum zxr[3] = {z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2],
                           z[0] * r[1] - z[1] * r[0]};
    a.tau_gravity_Nm[k] =
        -m_->body_subtreemass[b] * (g[0] * zxr[0] + g[1] * zxr[1] + g[2] * zxr[2]);
  }
}

Joints7 ArmPlant::compute_gravity_torque(Arm arm) {
  mj_forward(m_, d_);
  kinematics_stale_ = false;
  ArmIds& a = arms_[idx(arm)];
  gravity_into(a);
  return a.tau_gravity_Nm;
}

void ArmPlant::set_base_pose(double x_m, double y_m, double yaw_rad) {
  const int id = m_->body_mocapid[body_base_];
  mjtNum* pos = d_->mocap_pos + 3 * id;
  mjtNum* quat = d_->mocap_quat + 4 * id;
  pos[0] = x_m;
  pos[1] = y_m;
  pos[2] = 0.0;
  quat[0] = std::cos(yaw_rad / 2);
  quat[1] = 0.0;
  quat[2] = 0.0;
  quat[3] = std::sin(yaw_rad / 2);
  kinematics_stale_ = true;
}

void ArmPlant::set_stand_position(double x_m, double y_m) {
  mjtNum* pos = d_->mocap_pos + 3 * m_->body_mocapid[body_stand_];
  pos[0] = x_m;
  pos[1] = y_m;
  kinematics_stale_ = true;
}

void ArmPlant::set_object_position(double x_m, double y_m, double z_m) {
  mjtNum* q = d_->qpos + object_qpos_;
  q[0] = x_m;
  q[1] = y_m;
  q[2] = z_m;
  q[3] = 1.0;
  q[4] = q[5] = q[6] = 0.0;
  for (int k = 0; k < 6; ++k) d_->qvel[object_dof_ + k] = 0.0;
  kinematics_stale_ = true;
}

void ArmPlant::set_arm_configuration(Arm arm, const Joints7& q_rad) {
  const ArmIds& a = arms_[idx(arm)];
  for (std::size_t k = 0; k < 7; ++k) {
    d_->qpos[a.qpos[k]] = q_rad[k];
    d_->qvel[a.dof[k]] = 0.0;
  }
  mj_forward(m_, d_);
  kinematics_stale_ = false;
}

void ArmPlant::refresh_kinematics() const {
  if (!kinematics_stale_) return;
  mj_kinematics(m_, d_);
  kinematics_stale_ = false;
}

void ArmPlant::step(const Joints7& tau_lra_Nm, const Joints7& tau_fra_Nm, bool gripper_close,
                    const std::array<double, 3>& hand_force_on_lra_flange_N) {
  const std::array<double, 6> w = {hand_force_on_lra_flange_N[0],
                                   hand_force_on_lra_flange_N[1],
                                   hand_force_on_lra_flange_N[2],
                                   0.0,
                                   0.0,
                                   0.0};
  step_wrench(tau_lra_Nm, tau_fra_Nm, gripper_close, w);
}

void ArmPlant::step_wrench(const Joints7& tau_lra_Nm, const Joints7& tau_fra_Nm, bool gripper_close,
                           const std::array<double, 6>& hand_wrench_on_lra_flange) {
  const Joints7* cmd[2] = {&tau_lra_Nm, &tau_fra_Nm};
  for (std::size_t i = 0; i < 2; ++i) {
    ArmIds& a = arms_[i];
    for (std::size_t k = 0; k < 7; ++k) {
      const double t = (*cmd[i])[k];
      a.tau_cmd_Nm[k] = std::isfinite(t) ? std::clamp(t, -a.effort_Nm[k], a.effort_Nm[k]) : 0.0;
    }
  }
  gripper_close_ = gripper_close;
  for (int f = 0; f < 2; ++f) {
    d_->ctrl[arms_[0].finger_act[f]] = kFingerOpenTarget_m;  // the leader's hand stays open
    d_->ctrl[arms_[1].finger_act[f]] = gripper_close ? 0.0 : kFingerOpenTarget_m;
  }

  mj_step1(m_, d_);  // positions, velocities, contacts of the current state
  mju_zero(d_->qfrc_applied, m_->nv);
  for (ArmIds& a : arms_) {
    gravity_into(a);
    for (std::size_t k = 0; k < 7; ++k)
      d_->qfrc_applied[a.dof[k]] = a.tau_cmd_Nm[k] + a.tau_gravity_Nm[k];
  }
  // The operator's hand on the LRA flange, given in the LRA base frame.
  const ArmIds& lra = arms_[0];
  const mjtNum* R = d_->xmat + 9 * lra.body_link0;
  mjtNum F[3], M[3];
  const std::array<double, 6>& w = hand_wrench_on_lra_flange;
  for (int r = 0; r < 3; ++r) {
    F[r] = R[3 * r] * w[0] + R[3 * r + 1] * w[1] + R[3 * r + 2] * w[2];
    M[r] = R[3 * r] * w[3] + R[3 * r + 1] * w[4] + R[3 * r + 2] * w[5];
    if (!std::isfinite(F[r])) F[r] = 0.0;
    if (!std::isfinite(M[r])) M[r] = 0.0;
  }
  mj_applyFT(m_, d_, F, M, d_->xpos + 3 * lra.body_flange, lra.body_flange, d_->qfrc_applied);
  update_contacts();
  mj_step2(m_, d_);
  kinematics_stale_ = true;  // the pose getters recompute the kinematics of the new qpos
  ++steps_;
}

void ArmPlant::update_contacts() {
  const int nb = m_->nbody;
  std::fill(pair_now_.begin(), pair_now_.end(), std::uint8_t{0});
  bool finger_touch[2] = {false, false};
  const ArmIds& fra = arms_[1];
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if (c.exclude != 0 || c.dist > 0) continue;
    int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    if (b1 > b2) std::swap(b1, b2);
    const std::uint8_t o1 = owner_[static_cast<std::size_t>(b1)];
    const std::uint8_t o2 = owner_[static_cast<std::size_t>(b2)];
    const bool arm1 = o1 == kOwnerLra || o1 == kOwnerFra, arm2 = o2 == kOwnerLra || o2 == kOwnerFra;
    if (!arm1 && !arm2) continue;
    if (o1 == o2) continue;  // within one arm
    const int other = o1 == kOwnerObject ? b2 : (o2 == kOwnerObject ? b1 : -1);
    if (other >= 0) {
      bool finger = false;
      for (const ArmIds& a : arms_)
        for (int f = 0; f < 2; ++f)
          if (other == a.body_finger[f]) {
            finger = true;
            if (&a == &fra) finger_touch[f] = true;
          }
      if (finger) continue;
    }
    pair_now_[static_cast<std::size_t>(b1) * nb + b2] = 1;
  }
  int now = 0;
  for (std::size_t k = 0; k < pair_now_.size(); ++k) {
    if (pair_now_[k] == 0) continue;
    ++now;
    if (pair_prev_[k] == 0) ++collision_count_;
  }
  collisions_now_ = now;
  pair_prev_.swap(pair_now_);
  object_held_ = gripper_close_ && finger_touch[0] && finger_touch[1];
}

app::ArmState ArmPlant::arm_state(Arm arm) const {
  const ArmIds& a = arms_[idx(arm)];
  app::ArmState s;
  for (std::size_t k = 0; k < 7; ++k) {
    s.q_rad[k] = d_->qpos[a.qpos[k]];
    s.dq_radps[k] = d_->qvel[a.dof[k]];
    s.tau_measured_Nm[k] = a.tau_cmd_Nm[k] + a.tau_gravity_Nm[k];
  }
  s.fresh = true;
  return s;
}

double ArmPlant::gripper_width_m() const {
  const ArmIds& a = arms_[1];
  return d_->qpos[a.finger_qpos[0]] + d_->qpos[a.finger_qpos[1]];
}

app::GripperState ArmPlant::gripper_state() const {
  app::GripperState g;
  g.width_m = gripper_width_m();
  g.grasped = object_held_;
  g.fresh = true;
  return g;
}

Eigen::Vector3d ArmPlant::object_position() const {
  refresh_kinematics();
  const mjtNum* p = d_->xpos + 3 * body_object_;
  return {p[0], p[1], p[2]};
}

FramePose ArmPlant::object_pose() const { return body_pose(body_object_); }

bool ArmPlant::object_in_bin() const {
  refresh_kinematics();
  const mjtNum* c = d_->site_xpos + 3 * site_bin_;
  const mjtNum* R = d_->site_xmat + 9 * site_bin_;
  const mjtNum* half = m_->site_size + 3 * site_bin_;
  const Eigen::Vector3d p = object_position();
  for (int k = 0; k < 3; ++k) {
    // coordinate along the site's axis k: column k of R
    const double v = (p[0] - c[0]) * R[k] + (p[1] - c[1]) * R[3 + k] + (p[2] - c[2]) * R[6 + k];
    if (std::fabs(v) > half[k]) return false;
  }
  return true;
}

FramePose ArmPlant::fra_camera_pose() const {
  refresh_kinematics();
  return pose_from(d_->site_xpos + 3 * site_camera_, d_->site_xmat + 9 * site_camera_);
}

FramePose ArmPlant::body_pose(int body) const {
  refresh_kinematics();
  return pose_from(d_->xpos + 3 * body, d_->xmat + 9 * body);
}

double ArmPlant::time_s() const { return d_->time; }

bool ArmPlant::unstable() const {
  return d_->warning[mjWARN_BADQACC].number > 0 || d_->warning[mjWARN_BADQPOS].number > 0 ||
         d_->warning[mjWARN_BADQVEL].number > 0;
}

}  // namespace harmoni::sim
