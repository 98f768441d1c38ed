#include "hal/sim/mujoco/scene_mjcf.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace harmoni::sim {
namespace {

// The numbers of host/codegen/panda.urdf (panda.md §1.2, §2.1, §5.1).
constexpr double kHalfPi = 1.5707963267948966;
constexpr double kQuarterPi = 0.7853981633974483;

struct Inertial {
  double mass_kg;
  std::array<double, 3> com_m;
  std::array<double, 6> I;  // ixx iyy izz ixy ixz iyz (MJCF fullinertia order), about the CoM
};

struct ArmJoint {
  std::array<double, 3> xyz_m;
  std::array<double, 3> rpy_rad;
  double lower_rad, upper_rad;
  double effort_Nm;
  double damping_Nmsprad;  // Gaz et al. f_v (panda.md §5.3, Table III); J6's -0.0132 -> 0
  double frictionloss_Nm;  // Gaz et al. f_c (same table)
};

constexpr std::array<ArmJoint, 7> kJoints = {{
    {{0, 0, 0.333}, {0, 0, 0}, -2.8973, 2.8973, 87, 0.0665, 0.2450},
    {{0, 0, 0}, {-kHalfPi, 0, 0}, -1.7628, 1.7628, 87, 0.1987, 0.1523},
    {{0, -0.316, 0}, {kHalfPi, 0, 0}, -2.8973, 2.8973, 87, 0.0399, 0.1827},
    {{0.0825, 0, 0}, {kHalfPi, 0, 0}, -3.0718, -0.0698, 87, 0.2257, 0.3591},
    {{-0.0825, 0.384, 0}, {-kHalfPi, 0, 0}, -2.8973, 2.8973, 12, 0.1023, 0.2669},
    {{0, 0, 0}, {kHalfPi, 0, 0}, -0.0175, 3.7525, 12, 0.0, 0.1658},
    {{0.088, 0, 0}, {kHalfPi, 0, 0}, -2.8973, 2.8973, 12, 0.0638, 0.2109},
}};

// Reflected rotor inertia is not published for the Panda (panda.md §5.1 "no rotor inertia");
// 0.1 kg m² per joint is MuJoCo Menagerie's tuning value (panda.md §5.4). It also keeps the light
// wrist joints stable under stiff joint PD at 1 ms.
constexpr double kArmature_kgm2 = 0.1;

constexpr std::array<Inertial, 8> kLinks = {{
    {0.629769,
     {-0.041018, -0.00014, 0.049974},
     {0.00315, 0.00388, 0.004285, 8.2904e-07, 0.00015, 8.2299e-06}},
    {4.970684,
     {0.003875, 0.002081, -0.04762},
     {0.70337, 0.70661, 0.009117, -0.000139, 0.006772, 0.019169}},
    {0.646926,
     {-0.003141, -0.02872, 0.003495},
     {0.007962, 0.02811, 0.025995, -0.003925, 0.010254, 0.000704}},
    {3.228604,
     {0.027518, 0.039252, -0.066502},
     {0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805}},
    {3.587895,
     {-0.05317, 0.104419, 0.027454},
     {0.025853, 0.019552, 0.028323, 0.007796, -0.001332, 0.008641}},
    {1.225946,
     {-0.011953, 0.041065, -0.038437},
     {0.035549, 0.029474, 0.008627, -0.002117, -0.004037, 0.000229}},
    {1.666555,
     {0.060149, -0.014117, -0.010517},
     {0.001964, 0.004354, 0.005433, 0.000109, -0.001158, 0.000341}},
    {0.735522,
     {0.010517, -0.004252, 0.061597},
     {0.012516, 0.010027, 0.004815, -0.000428, -0.001196, -0.000741}},
}};
constexpr Inertial kHand = {0.73, {-0.01, 0, 0.03}, {0.001, 0.0025, 0.0017, 0, 0, 0}};
constexpr Inertial kFinger = {0.015, {0, 0, 0}, {2.375e-06, 2.375e-06, 7.5e-07, 0, 0, 0}};

// Collision capsules per link, in the link frame: from, to, radius. Hand-made around the joint
// origins above; not franka_description's meshes.
struct Capsule {
  std::array<double, 3> a, b;
  double r;
};
struct LinkShape {
  std::array<Capsule, 2> c;
  int n;
};
const std::array<LinkShape, 8> kShapes = {{
    {{{{{-0.04, 0, 0.05}, {0, 0, 0.14}, 0.07}, {}}}, 1},
    {{{{{0, 0, -0.19}, {0, 0, -0.03}, 0.065}, {}}}, 1},
    {{{{{0, 0, -0.06}, {0, 0, 0.06}, 0.06}, {{0, -0.04, 0}, {0, -0.16, 0}, 0.06}}}, 2},
    {{{{{0, 0, -0.14}, {0, 0, -0.03}, 0.06}, {{0.0825, 0, -0.05}, {0.0825, 0, 0.03}, 0.055}}}, 2},
    {{{{{0, 0, -0.04}, {0, 0, 0.04}, 0.055}, {{-0.0825, 0.06, 0}, {-0.0825, 0.12, 0}, 0.055}}}, 2},
    {{{{{0, 0, -0.30}, {0, 0, -0.10}, 0.05}, {{0, 0.08, -0.02}, {0, 0.01, 0}, 0.045}}}, 2},
    {{{{{0, 0, -0.04}, {0, 0, 0.02}, 0.055}, {{0.02, 0, 0.0}, {0.088, 0, 0}, 0.05}}}, 2},
    {{{{{0, 0, -0.03}, {0, 0, 0.08}, 0.045}, {}}}, 1},
}};

// Contact groups: a pair collides when (contype1 & conaffinity2) || (contype2 & conaffinity1).
// The environment never collides with itself, an arm never with itself (self-collision is not
// counted, and the crude capsules would overlap at ordinary poses).
constexpr int kEnvBit = 1, kLraBit = 2, kFraBit = 4, kObjectBit = 8;

// Shortest decimal that reads back as the same double.
std::string num(double v) {
  if (v == 0.0) return "0";
  char buf[40];
  for (int prec = 15; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}
std::string vec(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? " " : "") + num(v[i]);
  return s;
}
template <std::size_t N>
std::string vec(const std::array<double, N>& v) {
  return vec(v.data(), static_cast<int>(N));
}

// URDF rpy (fixed-axis X, then Y, then Z) as a MuJoCo quaternion (w x y z).
std::array<double, 4> rpy_quat(const std::array<double, 3>& rpy) {
  const double cr = std::cos(rpy[0] / 2), sr = std::sin(rpy[0] / 2);
  const double cp = std::cos(rpy[1] / 2), sp = std::sin(rpy[1] / 2);
  const double cy = std::cos(rpy[2] / 2), sy = std::sin(rpy[2] / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}
std::string yaw_quat(double yaw) { return vec(rpy_quat({0, 0, yaw})); }

std::string inertial(const Inertial& in) {
  return "<inertial pos=\"" + vec(in.com_m) + "\" mass=\"" + num(in.mass_kg) + "\" fullinertia=\"" +
         vec(in.I) + "\"/>";
}

std::string contact_attrs(int bit) {
  const int all = kEnvBit | kLraBit | kFraBit | kObjectBit;
  return "contype=\"" + std::to_string(bit) + "\" conaffinity=\"" + std::to_string(all & ~bit) +
         "\"";
}

struct Writer {
  std::string out;
  int depth = 0;
  void line(const std::string& s) {
    out.append(static_cast<std::size_t>(2 * depth), ' ');
    out += s;
    out += '\n';
  }
  void open(const std::string& s) {
    line(s);
    ++depth;
  }
  void close(const std::string& tag) {
    --depth;
    line("</" + tag + ">");
  }
};

// One Panda with the hand; link0 is a child of whatever body is open.
void write_arm(Writer& w, const SceneConfig& cfg, const std::string& p, int bit,
               const std::string& link0_pos, const std::string& link0_quat) {
  const std::string geom_attrs = contact_attrs(bit) + " rgba=\"0.9 0.9 0.9 1\"";
  auto link_geoms = [&](int link) {
    const LinkShape& s = kShapes[static_cast<std::size_t>(link)];
    for (int i = 0; i < s.n; ++i) {
      const Capsule& c = s.c[static_cast<std::size_t>(i)];
      w.line("<geom name=\"" + p + "panda_link" + std::to_string(link) + "_c" + std::to_string(i) +
             "\" type=\"capsule\" fromto=\"" + vec(c.a) + " " + vec(c.b) + "\" size=\"" + num(c.r) +
             "\" " + geom_attrs + "/>");
    }
  };
  w.open("<body name=\"" + p + "panda_link0\" pos=\"" + link0_pos + "\" quat=\"" + link0_quat +
         "\">");
  w.line(inertial(kLinks[0]));
  link_geoms(0);
  for (int j = 0; j < 7; ++j) {
    const ArmJoint& jt = kJoints[static_cast<std::size_t>(j)];
    const std::string n = std::to_string(j + 1);
    w.open("<body name=\"" + p + "panda_link" + n + "\" pos=\"" + vec(jt.xyz_m) + "\" quat=\"" +
           vec(rpy_quat(jt.rpy_rad)) + "\">");
    w.line(inertial(kLinks[static_cast<std::size_t>(j + 1)]));
    w.line("<joint name=\"" + p + "panda_joint" + n +
           "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"" + num(jt.lower_rad) + " " +
           num(jt.upper_rad) + "\" damping=\"" + num(jt.damping_Nmsprad) + "\" frictionloss=\"" +
           num(jt.frictionloss_Nm) + "\" armature=\"" + num(kArmature_kgm2) + "\"/>");
    link_geoms(j + 1);
  }
  // Flange (panda_link8), massless; the eye-in-hand camera where the robot description puts it
  // (SceneConfig camera_*), axes the flange's, optical z along flange z (OpenCV-style; the
  // <camera> looks along -z, hence its half turn about x).
  const std::string cam_pos =
      num(cfg.camera_x_m) + " " + num(cfg.camera_y_m) + " " + num(cfg.camera_z_m);
  w.open("<body name=\"" + p + "panda_link8\" pos=\"0 0 0.107\">");
  w.line("<site name=\"" + p + "flange\" size=\"0.005\"/>");
  w.line("<site name=\"" + p + "camera\" pos=\"" + cam_pos + "\" size=\"0.005\"/>");
  w.line("<camera name=\"" + p + "eye\" pos=\"" + cam_pos + "\" quat=\"0 1 0 0\" fovy=\"" +
         num(cfg.camera_fovy_deg) + "\"/>");
  w.open("<body name=\"" + p + "panda_hand\" quat=\"" + vec(rpy_quat({0, 0, -kQuarterPi})) + "\">");
  w.line(inertial(kHand));
  w.line("<geom name=\"" + p + "hand_c0\" type=\"capsule\" fromto=\"0 -0.075 0.03 0 0.075 0.03\"" +
         " size=\"0.03\" " + geom_attrs + "/>");
  w.open("<body name=\"" + p + "panda_hand_tcp\" pos=\"0 0 0.1034\">");
  w.line("<site name=\"" + p + "tcp\" size=\"0.005\"/>");
  w.close("body");
  // Fingers: one box each from the finger root to the tip, inner face on the finger origin's
  // plane, so width = q1 + q2. Each has its own force-limited position servo (not coupled).
  const std::string finger_joint_attrs =
      "type=\"slide\" limited=\"true\" range=\"0 " + num(kFingerOpen_m) + "\" damping=\"" +
      num(kFingerForce_N / kFingerSpeed_mps) + "\" armature=\"0.01\"";
  // Stiffer than MuJoCo's default contact (solref 0.02): the light fingers would otherwise sink
  // millimetres into the object under the grasp force.
  const std::string pad_attrs =
      " type=\"box\" size=\"0.01 0.006 0.0275\" friction=\"1 0.005 0.0001\" condim=\"4\"" +
      std::string(" solref=\"0.004 1\" solimp=\"0.95 0.99 0.001\" ") + geom_attrs;
  for (int f = 0; f < 2; ++f) {
    const std::string side = f == 0 ? "left" : "right";
    const std::string sign = f == 0 ? "" : "-";
    w.open("<body name=\"" + p + "panda_" + side + "finger\" pos=\"0 0 0.0584\">");
    w.line(inertial(kFinger));
    w.line("<joint name=\"" + p + "panda_finger_joint" + std::to_string(f + 1) + "\" axis=\"0 " +
           sign + "1 0\" " + finger_joint_attrs + "/>");
    w.line("<geom name=\"" + p + "finger_" + side + "\" pos=\"0 " + sign + "0.006 0.0275\"" +
           pad_attrs + "/>");
    w.close("body");
  }
  w.close("body");  // hand
  w.close("body");  // link8
  for (int j = 0; j < 8; ++j) w.close("body");
}

}  // namespace

std::string scene_mjcf(const SceneConfig& c) {
  Writer w;
  w.line("<!-- Generated by hal/sim/mujoco/scene_mjcf.cpp (harmoni-sim-mjcf). Do not edit:");
  w.line("     change the generator and regenerate. Numbers from host/codegen/panda.urdf. -->");
  w.open("<mujoco model=\"harmoni\">");
  w.line("<compiler angle=\"radian\" inertiafromgeom=\"auto\"/>");
  w.line("<option timestep=\"0.001\" integrator=\"Euler\" gravity=\"0 0 -9.81\"/>");
  w.line("<size nconmax=\"200\" njmax=\"600\"/>");
  w.open("<worldbody>");
  w.line("<light pos=\"3 2.5 6\" dir=\"0 0 -1\" directional=\"true\"/>");
  w.line("<geom name=\"floor\" type=\"plane\" pos=\"4 2.5 0\" size=\"20 20 0.05\" " +
         contact_attrs(kEnvBit) + " rgba=\"0.5 0.55 0.6 1\"/>");

  // The leader on its bench.
  const double bench_half = 0.3;
  w.open("<body name=\"lra_bench\" pos=\"" + num(c.lra_bench_x_m) + " " + num(c.lra_bench_y_m) +
         " 0\" quat=\"" + yaw_quat(c.lra_bench_yaw_rad) + "\">");
  w.line("<geom name=\"lra_bench\" type=\"box\" pos=\"0 0 " + num(c.lra_bench_height_m / 2) +
         "\" size=\"" + num(bench_half) + " " + num(bench_half) + " " +
         num(c.lra_bench_height_m / 2) + "\" " + contact_attrs(kEnvBit) +
         " rgba=\"0.6 0.45 0.3 1\"/>");
  write_arm(w, c, "lra_", kLraBit, "0 0 " + num(c.lra_bench_height_m), "1 0 0 0");
  w.close("body");

  // The Hunter, moved kinematically: mocap_pos/mocap_quat every step.
  w.open("<body name=\"base\" mocap=\"true\" pos=\"" + num(c.base_x_m) + " " + num(c.base_y_m) +
         " 0\" quat=\"" + yaw_quat(c.base_yaw_rad) + "\">");
  const double box_h = c.base_deck_height_m - c.base_clearance_m;
  w.line("<geom name=\"base_chassis\" type=\"box\" pos=\"" + num(c.base_center_offset_m) + " 0 " +
         num(c.base_clearance_m + box_h / 2) + "\" size=\"" + num(c.base_length_m / 2) + " " +
         num(c.base_width_m / 2) + " " + num(box_h / 2) + "\" " + contact_attrs(kEnvBit) +
         " rgba=\"0.2 0.2 0.25 1\"/>");
  // Bin: floor and four walls, 1 cm thick; the site marks the inside volume.
  const double t = 0.01, hi = c.bin_inner_m / 2, hw = c.bin_wall_height_m / 2;
  const double z0 = c.base_deck_height_m;
  const std::string bin_attrs = contact_attrs(kEnvBit) + " rgba=\"0.2 0.5 0.8 1\"";
  w.line("<geom name=\"bin_floor\" type=\"box\" pos=\"" + num(c.bin_x_m) + " " + num(c.bin_y_m) +
         " " + num(z0 + t / 2) + "\" size=\"" + num(hi + t) + " " + num(hi + t) + " " + num(t / 2) +
         "\" " + bin_attrs + "/>");
  for (int k = 0; k < 4; ++k) {
    const double sx = k < 2 ? (k == 0 ? 1 : -1) : 0, sy = k >= 2 ? (k == 2 ? 1 : -1) : 0;
    const double px = c.bin_x_m + sx * (hi + t / 2), py = c.bin_y_m + sy * (hi + t / 2);
    const std::string size = k < 2 ? num(t / 2) + " " + num(hi + t) + " " + num(hw)
                                   : num(hi) + " " + num(t / 2) + " " + num(hw);
    w.line("<geom name=\"bin_wall" + std::to_string(k) + "\" type=\"box\" pos=\"" + num(px) + " " +
           num(py) + " " + num(z0 + hw) + "\" size=\"" + size + "\" " + bin_attrs + "/>");
  }
  w.line("<site name=\"bin_volume\" type=\"box\" pos=\"" + num(c.bin_x_m) + " " + num(c.bin_y_m) +
         " " + num(z0 + t + (c.bin_wall_height_m - t) / 2) + "\" size=\"" + num(hi) + " " +
         num(hi) + " " + num((c.bin_wall_height_m - t) / 2) + "\" rgba=\"0 0 1 0.1\"/>");
  write_arm(w, c, "fra_", kFraBit,
            num(c.fra_mount_x_m) + " " + num(c.fra_mount_y_m) + " " + num(c.base_deck_height_m),
            "1 0 0 0");
  w.close("body");

  // The stand (movable between runs) and the object on it.
  w.open("<body name=\"stand\" mocap=\"true\" pos=\"" + num(c.stand_x_m) + " " + num(c.stand_y_m) +
         " 0\">");
  w.line("<geom name=\"stand\" type=\"box\" pos=\"0 0 " + num(c.stand_height_m / 2) +
         "\" size=\"0.05 0.05 " + num(c.stand_height_m / 2) + "\" " + contact_attrs(kEnvBit) +
         " rgba=\"0.4 0.4 0.4 1\"/>");
  w.line("<site name=\"stand_top\" pos=\"0 0 " + num(c.stand_height_m) + "\" size=\"0.005\"/>");
  w.close("body");
  const double a = c.object_size_m, m = c.object_mass_kg, I = m * a * a / 6;
  w.open("<body name=\"object\" pos=\"" + num(c.stand_x_m) + " " + num(c.stand_y_m) + " " +
         num(c.stand_height_m + a / 2) + "\">");
  w.line("<freejoint name=\"object\"/>");
  w.line("<inertial pos=\"0 0 0\" mass=\"" + num(m) + "\" diaginertia=\"" + num(I) + " " + num(I) +
         " " + num(I) + "\"/>");
  w.line("<geom name=\"object\" type=\"box\" size=\"" + num(a / 2) + " " + num(a / 2) + " " +
         num(a / 2) + "\" friction=\"1 0.005 0.0001\" condim=\"4\" " + contact_attrs(kObjectBit) +
         " rgba=\"0.9 0.6 0.1 1\"/>");
  w.close("body");
  w.close("worldbody");

  // Mounting plates: link0 sits on the bench / the deck; link1's capsule reaches down to them.
  w.open("<contact>");
  for (const char* arm : {"lra", "fra"}) {
    const std::string holder = std::string(arm) == "lra" ? "lra_bench" : "base";
    for (const char* link : {"panda_link0", "panda_link1"})
      w.line("<exclude body1=\"" + holder + "\" body2=\"" + arm + "_" + link + "\"/>");
  }
  w.close("contact");

  // Finger servos: closed = 0, open = kFingerOpen_m; force-limited, so a closed gripper squeezes
  // with kFingerForce_N per finger (kp saturates within 1 cm of the target).
  w.open("<actuator>");
  for (const char* arm : {"lra", "fra"})
    for (int f = 1; f <= 2; ++f)
      w.line("<position name=\"" + std::string(arm) + "_finger" + std::to_string(f) +
             "\" joint=\"" + arm + "_panda_finger_joint" + std::to_string(f) +
             "\" kp=\"2000\" ctrllimited=\"true\" ctrlrange=\"0 " + num(kFingerOpen_m) +
             "\" forcelimited=\"true\" forcerange=\"" + num(-kFingerForce_N) + " " +
             num(kFingerForce_N) + "\"/>");
  w.close("actuator");
  w.close("mujoco");
  return w.out;
}

}  // namespace harmoni::sim
