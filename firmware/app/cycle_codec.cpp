#include "firmware/app/cycle_codec.hpp"

namespace harmoni::app {
namespace {

void put_joints(core::ByteWriter& w, const Joints& j) {
  for (double v : j) w.f64(v);
}
void get_joints(core::ByteReader& r, Joints& j) {
  for (double& v : j) v = r.f64();
}
void put_arm(core::ByteWriter& w, const ArmState& a) {
  put_joints(w, a.q_rad);
  put_joints(w, a.dq_radps);
  put_joints(w, a.tau_measured_Nm);
  w.u8(a.fresh ? 1 : 0);
}
void get_arm(core::ByteReader& r, ArmState& a) {
  get_joints(r, a.q_rad);
  get_joints(r, a.dq_radps);
  get_joints(r, a.tau_measured_Nm);
  a.fresh = r.u8() != 0;
}
void put_can(core::ByteWriter& w, const core::CanFrame& f) {
  w.u32(f.id);
  w.u8(f.dlc);
  w.u8(f.flags);
  w.bytes(f.data, 8);
}
void get_can(core::ByteReader& r, core::CanFrame& f) {
  f.id = r.u32();
  f.dlc = r.u8();
  f.flags = r.u8();
  r.bytes(f.data, 8);
}

}  // namespace

void encode_input(const CycleInput& in, core::ByteWriter& w) {
  put_arm(w, in.lra);
  put_arm(w, in.fra);
  w.f64(in.gripper.width_m);
  w.u8(in.gripper.grasped ? 1 : 0);
  w.u8(in.gripper.fresh ? 1 : 0);
  w.u8(static_cast<std::uint8_t>(in.can_rx.size()));
  for (const auto& f : in.can_rx) put_can(w, f);
  w.u8(in.has_scan ? 1 : 0);
  if (in.has_scan) {
    for (float v : in.scan.range_m) w.f32(v);
  }
  w.u8(in.has_marker ? 1 : 0);
  if (in.has_marker) {
    w.u32(in.marker.marker_id);
    w.f64(in.marker.x_m);
    w.f64(in.marker.y_m);
    w.f64(in.marker.z_m);
    w.f64(in.marker.reproj_err_px);
    w.u32(in.marker.age_frames);
  }
  w.u8(in.has_base_pose ? 1 : 0);
  if (in.has_base_pose) {
    w.f64(in.base_pose.x_m);
    w.f64(in.base_pose.y_m);
    w.f64(in.base_pose.yaw_rad);
  }
  w.u8(in.keys);
  w.u8(in.force_mode);
  w.u32(in.params.commit_id);
  w.u8(static_cast<std::uint8_t>(in.params.items.size()));
  for (const auto& a : in.params.items) {
    w.u16(a.id);
    w.u8(static_cast<std::uint8_t>(a.value.type));
    w.f64(a.value.value);
  }
}

bool decode_input(core::ByteReader& r, CycleInput& in) {
  in = CycleInput{};
  get_arm(r, in.lra);
  get_arm(r, in.fra);
  in.gripper.width_m = r.f64();
  in.gripper.grasped = r.u8() != 0;
  in.gripper.fresh = r.u8() != 0;
  const std::size_t n_can = r.u8();
  if (!r.ok() || n_can > kMaxCanRx) return false;
  for (std::size_t i = 0; i < n_can; ++i) {
    core::CanFrame f;
    get_can(r, f);
    in.can_rx.push_back(f);
  }
  in.has_scan = r.u8() != 0;
  if (in.has_scan) {
    for (float& v : in.scan.range_m) v = r.f32();
  }
  in.has_marker = r.u8() != 0;
  if (in.has_marker) {
    in.marker.marker_id = r.u32();
    in.marker.x_m = r.f64();
    in.marker.y_m = r.f64();
    in.marker.z_m = r.f64();
    in.marker.reproj_err_px = r.f64();
    in.marker.age_frames = r.u32();
  }
  in.has_base_pose = r.u8() != 0;
  if (in.has_base_pose) {
    in.base_pose.x_m = r.f64();
    in.base_pose.y_m = r.f64();
    in.base_pose.yaw_rad = r.f64();
  }
  in.keys = r.u8();
  in.force_mode = r.u8();
  in.params.commit_id = r.u32();
  const std::size_t n_params = r.u8();
  if (!r.ok() || n_params > core::kMaxParamBatch) return false;
  for (std::size_t i = 0; i < n_params; ++i) {
    core::ParamAssignment a;
    a.id = r.u16();
    const std::uint8_t t = r.u8();
    if (t > static_cast<std::uint8_t>(core::ParamType::Bool)) return false;
    a.value.type = static_cast<core::ParamType>(t);
    a.value.value = r.f64();
    in.params.items.push_back(a);
  }
  return r.ok();
}

void encode_output(const CycleOutput& out, core::ByteWriter& w) {
  w.u64(out.frame);
  put_joints(w, out.tau_lra_Nm);
  put_joints(w, out.tau_fra_Nm);
  w.u8(out.gripper.close ? 1 : 0);
  w.f64(out.gripper.width_m);
  w.u8(static_cast<std::uint8_t>(out.can_tx.size()));
  for (const auto& f : out.can_tx) put_can(w, f);
  w.u8(static_cast<std::uint8_t>(out.notifications.size()));
  for (const auto n : out.notifications) w.u8(static_cast<std::uint8_t>(n));
  w.u32(out.param_ack.commit_id);
  w.u8(static_cast<std::uint8_t>(out.param_ack.result.status));
  w.u16(out.param_ack.result.id);
  w.u8(out.param_ack.result.index);
  w.u16(static_cast<std::uint16_t>(out.log.size()));
  w.bytes(out.log.data(), out.log.size());
  const Telemetry& t = out.telemetry;
  w.u8(t.mode);
  w.f64(t.phi);
  for (const BasePose* p : {&t.base, &t.ref}) {
    w.f64(p->x_m);
    w.f64(p->y_m);
    w.f64(p->yaw_rad);
  }
  w.u8(t.ref_valid ? 1 : 0);
  for (double v : {t.v_x_cmd_mps, t.v_gamma_cmd_radps, t.steer_inner_cmd_rad, t.x_lra_m,
                   t.gamma_lra_rad, t.F_fmr_x_N, t.M_fmr_z_Nm}) {
    w.f64(v);
  }
  w.u8(t.obstacle_near ? 1 : 0);
  w.u8(t.marker_visible ? 1 : 0);
  w.u32(out.telemetry.fault_flags);
  w.u32(out.telemetry.log_records_dropped);
  w.u32(out.telemetry.param_changes);
  w.u32(out.telemetry.markers_rejected);
}

std::uint64_t hash_output(const CycleOutput& out, std::uint64_t h) {
  std::uint8_t buf[kMaxEncodedOutput];
  core::ByteWriter w(buf, sizeof buf);
  encode_output(out, w);
  for (std::size_t i = 0; i < w.size(); ++i) {
    h ^= buf[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace harmoni::app
