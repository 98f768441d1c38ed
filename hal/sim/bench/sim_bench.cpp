#include "hal/sim/bench/sim_bench.hpp"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>

#include "hal/robot/robot_world.hpp"
#include "hal/sim/mujoco/scene_mjcf.hpp"

namespace harmoni::hal {
namespace {

constexpr std::uint8_t kModeNav = 0;   // modes::Mode::Nav
constexpr std::uint8_t kModeDrop = 3;  // modes::Mode::Drop
constexpr std::int64_t kPeriod_ns = 1000000;
constexpr std::int64_t kLate_ns = 1000000;     // a step this late counts as late
constexpr std::int64_t kResync_ns = 20000000;  // this far behind: the deadlines restart at now
constexpr double kMaxWidth_m = 2.0 * sim::kFingerOpen_m;

// The robot's own joint hold while no control loop runs (Franka's joint impedance example
// gains); the plant adds gravity.
constexpr sim::Joints7 kHoldK_Nmprad = {600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0};
constexpr sim::Joints7 kHoldD_Nmsprad = {50.0, 50.0, 50.0, 50.0, 30.0, 25.0, 15.0};

std::int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  t.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return t;
}

}  // namespace

// One arm behind its FCI address.
class SimBench::ArmSide : public franka_standin::ArmPhysics {
 public:
  ArmSide(SimBench& b, sim::Arm arm) : b_(b), arm_(arm) {}

  void read(franka::RobotState& s) override {
    std::lock_guard<std::mutex> lock(b_.mu_);
    if (b_.driven_) b_.advance_locked();
    const app::ArmState a = b_.plant_.arm_state(arm_);
    s.q = a.q_rad;
    s.dq = a.dq_radps;
    s.tau_J = a.tau_measured_Nm;
    s.tau_J_d = tau_cmd_Nm_;
    s.time = franka::Duration(b_.plant_.steps());
    s.robot_mode = moving_ ? franka::RobotMode::kMove : franka::RobotMode::kIdle;
  }
  void command(const std::array<double, 7>& tau_J_d) override {
    std::lock_guard<std::mutex> lock(b_.mu_);
    tau_cmd_Nm_ = tau_J_d;
  }
  void set_moving(bool moving) override {
    std::lock_guard<std::mutex> lock(b_.mu_);
    moving_ = moving;
    tau_cmd_Nm_.fill(0.0);
    hold_q_rad_ = b_.plant_.arm_state(arm_).q_rad;
  }

  // mu_ held.
  bool moving_locked() const { return moving_; }
  void hold_here_locked() { hold_q_rad_ = b_.plant_.arm_state(arm_).q_rad; }
  sim::Joints7 torque_locked() const {
    if (moving_) return tau_cmd_Nm_;
    const app::ArmState a = b_.plant_.arm_state(arm_);
    sim::Joints7 tau{};
    for (std::size_t k = 0; k < 7; ++k) {
      tau[k] = kHoldK_Nmprad[k] * (hold_q_rad_[k] - a.q_rad[k]) - kHoldD_Nmsprad[k] * a.dq_radps[k];
    }
    return tau;
  }

 private:
  SimBench& b_;
  const sim::Arm arm_;
  bool moving_ = false;
  sim::Joints7 tau_cmd_Nm_{};  // held until the next command, as the robot holds it
  sim::Joints7 hold_q_rad_{};
};

// The Franka Hand on the follower: the plant's fingers close (force-limited) or open; calls
// block for the fingers' travel at the commanded speed and until they have settled.
class SimBench::HandSide : public franka_standin::HandPhysics {
 public:
  explicit HandSide(SimBench& b) : b_(b) {}

  bool move(double width_m, double speed_mps) override {
    if (!valid(width_m, speed_mps)) return false;
    double w0 = 0.0;
    const std::uint64_t seq = command(false, width_m, w0);
    const double w = wait(w0, width_m, speed_mps, seq);
    std::lock_guard<std::mutex> lock(b_.mu_);
    return seq == b_.gripper_cmd_seq_ && std::fabs(w - width_m) < 0.005;
  }
  bool grasp(double width_m, double speed_mps, double force_N, double eps_inner_m,
             double eps_outer_m) override {
    (void)force_N;  // the plant's fingers squeeze with their own force limit
    (void)eps_inner_m;
    (void)eps_outer_m;
    if (!valid(width_m, speed_mps)) return false;
    double w0 = 0.0;
    const std::uint64_t seq = command(true, width_m, w0);
    (void)wait(w0, width_m, speed_mps, seq);
    std::lock_guard<std::mutex> lock(b_.mu_);
    return seq == b_.gripper_cmd_seq_ && b_.plant_.object_held();
  }
  // Ends a running move or grasp early (it returns false); the plant's fingers keep their target
  // (they have only the open and the closed one).
  bool stop() override {
    std::lock_guard<std::mutex> lock(b_.mu_);
    ++b_.gripper_cmd_seq_;
    return true;
  }
  franka::GripperState state() override {
    std::lock_guard<std::mutex> lock(b_.mu_);
    franka::GripperState g;
    g.width = b_.plant_.gripper_width_m();
    g.max_width = kMaxWidth_m;
    g.is_grasped = b_.plant_.object_held();
    g.temperature = 30;
    g.time = franka::Duration(b_.plant_.steps());
    return g;
  }

 private:
  static bool valid(double width_m, double speed_mps) {
    return std::isfinite(width_m) && std::isfinite(speed_mps) && width_m >= 0.0 &&
           width_m <= kMaxWidth_m + 1e-6 && speed_mps > 0.0;
  }
  // The fingers have two targets, the open stop and closed (force-limited): a grasp closes
  // them, a move towards a smaller width closes them too, one towards a larger width opens them.
  // Returns the command's sequence number; w0 the width it started from.
  std::uint64_t command(bool grasp, double width_m, double& w0) {
    std::lock_guard<std::mutex> lock(b_.mu_);
    w0 = b_.plant_.gripper_width_m();
    b_.gripper_close_ = grasp || width_m < w0;
    return ++b_.gripper_cmd_seq_;
  }
  // Blocks for the travel time at speed_mps and until the fingers stopped (or 3 s more, or a
  // newer command took over, or the bench stopped). Returns the width then.
  double wait(double w0, double target_m, double speed_mps, std::uint64_t seq) {
    const double travel_s = std::fabs(target_m - w0) / speed_mps;
    const auto t0 = std::chrono::steady_clock::now();
    const auto t_min = t0 + std::chrono::duration<double>(travel_s);
    const auto t_max = t_min + std::chrono::seconds(3);
    double last = w0;
    int still = 0;
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      double w = 0.0;
      {
        std::lock_guard<std::mutex> lock(b_.mu_);
        w = b_.plant_.gripper_width_m();
        if (seq != b_.gripper_cmd_seq_) return w;
      }
      still = std::fabs(w - last) < 5e-5 ? still + 1 : 0;
      last = w;
      const auto now = std::chrono::steady_clock::now();
      if ((now >= t_min && still >= 4) || now >= t_max || b_.stop_.load()) return w;
    }
  }

  SimBench& b_;
};

SimBench::SimBench(const Scenario& sc, const RobotDescription& robot, const OperatorConfig& op,
                   std::uint64_t seed)
    : sc_(sc),
      robot_(robot),
      footprint_(base_footprint(robot)),
      home_(leader_home()),
      op_(sc, op, seed),
      lra_(std::make_unique<ArmSide>(*this, sim::Arm::kLra)),
      fra_(std::make_unique<ArmSide>(*this, sim::Arm::kFra)),
      hand_(std::make_unique<HandSide>(*this)),
      base_in_(BaseIn{sim::Pose2D{sc.start_x_m, sc.start_y_m, sc.start_yaw_rad}, 0.0}) {}

SimBench::~SimBench() { stop(); }

std::string SimBench::load() {
  std::lock_guard<std::mutex> lock(mu_);
  if (std::string e = plant_.load("", scene_for(sc_, robot_)); !e.empty()) return e;
  plant_.set_base_pose(sc_.start_x_m, sc_.start_y_m, sc_.start_yaw_rad);
  plant_.set_object_position(sc_.object_x_m, sc_.object_y_m, sc_.object_z_m + 0.02);
  lra_->hold_here_locked();
  fra_->hold_here_locked();
  task_now_ = BenchTask{};
  task_now_.clearance_m =
      footprint_clearance(sc_, footprint_, sc_.start_x_m, sc_.start_y_m, sc_.start_yaw_rad);
  task_now_.min_clearance_m = task_now_.clearance_m;
  publish_locked();
  loaded_ = true;
  return {};
}

void SimBench::start() {
  if (thread_.joinable() || !loaded_) return;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void SimBench::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

franka_standin::ArmPhysics* SimBench::arm(const std::string& address) {
  if (!loaded_ || address.empty()) return nullptr;
  if (address == robot_.devices.leader_fci) return lra_.get();
  if (address == robot_.devices.follower_fci) return fra_.get();
  return nullptr;
}

franka_standin::HandPhysics* SimBench::hand(const std::string& address) {
  if (!loaded_ || address.empty() || address != robot_.devices.follower_fci) return nullptr;
  return hand_.get();
}

void SimBench::place_base(const sim::Pose2D& pose, double v_mps) {
  base_in_.write(BaseIn{pose, v_mps});
}

void SimBench::run() {
  sched_param param{};
  param.sched_priority = kPhysicsPriority;
  const bool rt = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    task_now_.physics_realtime = rt;
  }
  std::int64_t deadline = now_ns();
  while (!stop_.load(std::memory_order_relaxed)) {
    deadline += kPeriod_ns;
    const timespec ts = to_timespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t late = now_ns() - deadline;
    std::lock_guard<std::mutex> lock(mu_);
    if (late > kLate_ns) ++task_now_.late_steps;
    if (late > kResync_ns) {
      ++task_now_.resyncs;
      deadline = now_ns();
    }
    step_locked();
  }
}

void SimBench::advance_locked() {
  const std::int64_t now = now_ns();
  if (next_step_ns_ == 0) next_step_ns_ = now;
  int n = 0;
  while (now >= next_step_ns_ && n < 2) {
    step_locked();
    next_step_ns_ += kPeriod_ns;
    ++n;
  }
  if (now - next_step_ns_ > kLate_ns) ++task_now_.late_steps;
  if (now - next_step_ns_ > kResync_ns) {
    ++task_now_.resyncs;
    next_step_ns_ = now;
  }
}

void SimBench::step_locked() {
  BaseIn base{};
  base_in_.read(base);
  plant_.set_base_pose(base.pose.x_m, base.pose.y_m, base.pose.yaw_rad);
  const std::uint8_t mode = mode_.load(std::memory_order_relaxed);
  // The person holds the handle once the leader's loop runs.
  std::array<double, 6> wrench{};
  if (lra_->moving_locked()) {
    const OperatorView view =
        operator_view(plant_, plant_.lra_state(), mode, base.pose, base.v_mps, home_);
    const OperatorAction act = op_.act(view);
    if (act.keys != 0) keys_.fetch_or(act.keys, std::memory_order_acq_rel);
    wrench = act.wrench_array();
  }
  plant_.step_wrench(lra_->torque_locked(), fra_->torque_locked(), gripper_close_, wrench);

  BenchTask& t = task_now_;
  t.mode = mode;
  if (mode == kModeDrop) t.dropped = true;
  t.object_in_bin = plant_.object_in_bin();
  t.object_held = plant_.object_held();
  t.unstable = plant_.unstable();
  t.completed = t.completed || (t.dropped && t.object_in_bin && mode == kModeNav);
  t.arm_collisions = plant_.collision_count();
  t.clearance_m =
      footprint_clearance(sc_, footprint_, base.pose.x_m, base.pose.y_m, base.pose.yaw_rad);
  t.min_clearance_m = std::fmin(t.min_clearance_m, t.clearance_m);
  const bool touching = t.clearance_m <= 1e-6;
  if (touching && !base_touching_) ++t.base_collisions;
  base_touching_ = touching;
  t.steps = plant_.steps();
  publish_locked();
}

void SimBench::publish_locked() {
  task_.write(task_now_);
  const sim::FramePose cam = plant_.fra_camera_pose();
  PlainPose plain;
  Eigen::Map<Eigen::Matrix3d>(plain.R.data()) = cam.R;
  Eigen::Map<Eigen::Vector3d>(plain.p.data()) = cam.p;
  camera_.write(plain);
}

}  // namespace harmoni::hal
