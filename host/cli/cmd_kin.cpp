// harmoni kin fk|jac: the generated Panda kinematics (generated/panda_kinematics.*) from the
// command line, for checking poses and Jacobians by hand.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "generated/panda_kinematics.hpp"
#include "hal/posix/cli_args.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/json_out.hpp"

namespace harmoni::cli {
namespace {

namespace pk = gen::panda;

constexpr const char* kDescription =
    "harmoni kin: the generated Panda kinematics.\n"
    "  harmoni kin fk  --q q1,...,q7 [--frame flange|tcp|hand|link1..link8] [--json]\n"
    "  harmoni kin jac --q q1,...,q7 [--frame flange|tcp] [--json]\n"
    "Joint angles in rad. fk prints the frame's position (m) and rotation matrix in the base\n"
    "frame (panda_link0); jac prints the 6x7 geometric Jacobian in the base frame (rows vx vy\n"
    "vz wx wy wz). The default frame is the flange (panda_link8).\n";

// Parses "a,b,c,..." into exactly kDof numbers; prints what was wrong otherwise.
bool parse_q(const char* text, pk::JointVector& q) {
  int n = 0;
  const char* s = text;
  while (true) {
    const char* comma = std::strchr(s, ',');
    const std::size_t len = comma ? static_cast<std::size_t>(comma - s) : std::strlen(s);
    char item[64];
    if (len >= sizeof item) {
      std::fprintf(stderr, "harmoni kin: --q value %d is too long to be a number\n", n + 1);
      return false;
    }
    std::memcpy(item, s, len);
    item[len] = '\0';
    double v = 0.0;
    if (!hal::cli::parse_real(item, v)) {
      std::fprintf(stderr, "harmoni kin: --q value %d '%s' is not a number (rad)\n", n + 1, item);
      return false;
    }
    if (n < pk::kDof) q(n) = v;
    ++n;
    if (!comma) break;
    s = comma + 1;
  }
  if (n != pk::kDof) {
    std::fprintf(stderr,
                 "harmoni kin: --q needs %d joint values (rad) separated by commas, got %d\n",
                 pk::kDof, n);
    return false;
  }
  return true;
}

// -1 when the name is not a frame the command offers.
int frame_index(const char* name, bool jacobian) {
  if (std::strcmp(name, "flange") == 0) return static_cast<int>(pk::Frame::kPandaLink8);
  if (std::strcmp(name, "tcp") == 0) return static_cast<int>(pk::Frame::kPandaHandTcp);
  if (jacobian) return -1;
  if (std::strcmp(name, "hand") == 0) return static_cast<int>(pk::Frame::kPandaHand);
  if (std::strncmp(name, "link", 4) == 0 && name[4] >= '1' && name[4] <= '8' && name[5] == '\0') {
    return name[4] - '1';  // Frame::kPandaLink1 is 0
  }
  return -1;
}

void warn_limits(const pk::JointVector& q) {
  for (int i = 0; i < pk::kDof; ++i) {
    if (q(i) < pk::kJointLower_rad[i] || q(i) > pk::kJointUpper_rad[i]) {
      std::fprintf(stderr,
                   "harmoni kin: warning: %s = %g rad is outside its limits [%g, %g]; computing "
                   "anyway\n",
                   pk::kJointNames[i], q(i), pk::kJointLower_rad[i], pk::kJointUpper_rad[i]);
    }
  }
}

// Text output: values that print as zero print as +0, not -0.
double tidy(double x) { return std::fabs(x) < 5e-7 ? 0.0 : x; }

void print_fk(const pk::Pose& p, const char* frame, bool json) {
  if (json) {
    Json rot = Json::array();
    for (int r = 0; r < 3; ++r) rot.push_back({p.R(r, 0), p.R(r, 1), p.R(r, 2)});
    Json j;
    j["frame"] = frame;
    j["position_m"] = {p.p(0), p.p(1), p.p(2)};
    j["rotation"] = rot;
    print_json(j);
    return;
  }
  std::printf("frame: %s (in panda_link0)\n", frame);
  std::printf("position_m: %10.6f %10.6f %10.6f\n", tidy(p.p(0)), tidy(p.p(1)), tidy(p.p(2)));
  std::printf("rotation:\n");
  for (int r = 0; r < 3; ++r) {
    std::printf("  %10.6f %10.6f %10.6f\n", tidy(p.R(r, 0)), tidy(p.R(r, 1)), tidy(p.R(r, 2)));
  }
}

void print_jac(const pk::Jacobian& J, const char* frame, bool json) {
  static const char* const kRows[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  if (json) {
    Json jac = Json::array();
    for (int r = 0; r < 6; ++r) {
      Json row = Json::array();
      for (int c = 0; c < pk::kDof; ++c) row.push_back(J(r, c));
      jac.push_back(row);
    }
    Json j;
    j["frame"] = frame;
    j["rows"] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    j["jacobian"] = jac;
    print_json(j);
    return;
  }
  std::printf("geometric Jacobian at %s, base frame panda_link0, columns q1..q7\n", frame);
  for (int r = 0; r < 6; ++r) {
    std::printf("%s", kRows[r]);
    for (int c = 0; c < pk::kDof; ++c) std::printf(" %10.6f", tidy(J(r, c)));
    std::printf("\n");
  }
}

}  // namespace

int cmd_kin(int argc, char** argv) {
  bool jac = false;
  std::string q_arg;
  std::string frame_arg = "flange";
  bool json = false;
  CLI::App app{kDescription, "harmoni kin"};
  hal::cli::set_defaults(app);
  CLI::Option* what =
      app.add_option_function<std::string>(
             "what",
             [&jac](const std::string& w) {
               if (w != "fk" && w != "jac") {
                 throw hal::cli::BadValue("unknown subcommand '" + w + "' (fk or jac)");
               }
               jac = w == "jac";
             },
             "fk: the pose of a frame; jac: the geometric Jacobian")
          ->type_name("fk|jac");
  CLI::Option* q_opt =
      app.add_option("--q", q_arg, "the seven joint angles (rad)")->type_name("q1,...,q7");
  app.add_option("--frame", frame_arg, "the frame (default flange)")
      ->type_name("flange|tcp|hand|link1..link8");
  app.add_flag("--json", json, "print one JSON object");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (what->count() == 0) {
    std::fprintf(stderr, "harmoni kin: give fk or jac ('harmoni kin --help' describes them)\n");
    return 2;
  }
  const char* q_text = q_opt->count() > 0 ? q_arg.c_str() : nullptr;
  const char* frame = frame_arg.c_str();
  if (!q_text) {
    std::fprintf(stderr, "harmoni kin: give the joint angles with --q q1,...,q7 (rad)\n");
    return 2;
  }
  pk::JointVector q;
  if (!parse_q(q_text, q)) return 2;
  const int f = frame_index(frame, jac);
  if (f < 0) {
    std::fprintf(stderr, "harmoni kin: unknown frame '%s'; %s\n", frame,
                 jac ? "jac takes flange or tcp" : "fk takes flange, tcp, hand or link1..link8");
    return 2;
  }
  warn_limits(q);
  pk::Kinematics k;
  pk::compute(q, k);
  if (jac) {
    const pk::Tip tip =
        f == static_cast<int>(pk::Frame::kPandaHandTcp) ? pk::Tip::kTcp : pk::Tip::kFlange;
    print_jac(k.jacobian(tip), pk::kFrameNames[f], json);
  } else {
    print_fk(k.frames[f], pk::kFrameNames[f], json);
  }
  return 0;
}

HARMONI_CLI_COMMAND("kin", cmd_kin, "Panda forward kinematics and Jacobian (generated code)");

}  // namespace harmoni::cli
