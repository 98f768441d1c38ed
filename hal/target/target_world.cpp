#include "hal/target/target_world.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace harmoni::hal {

namespace {
constexpr std::uint64_t kFirstStateTimeoutNs = 3'000'000'000ull;
}  // namespace

TargetWorld::TargetWorld(TargetParts parts) : parts_(std::move(parts)) {}

std::string TargetWorld::init(app::Controller& ctl, TraceInit& init) {
  if (parts_.leader == nullptr || parts_.follower == nullptr) return "the robot needs both arms";
  if (!parts_.map) return "the robot backend needs the room's map";
  if (const char* e = ctl.set_map(*parts_.map)) {
    return std::string("the planner refused the map: ") + e;
  }
  ctl.set_goal(parts_.goal);
  init = TraceInit{parts_.map, true, parts_.goal};
  // The core takes the follower's first state as the pose to hold: start the frames only once
  // both arms have sent a good one.
  const std::uint64_t t0 = monotonic_ns();
  for (;;) {
    ArmSample a, b;
    const bool la = parts_.leader->latest(a) && a.finite;
    const bool lb = parts_.follower->latest(b) && b.finite;
    if (la && lb) {
      lra_.last_good = a.state;
      fra_.last_good = b.state;
      break;
    }
    if (monotonic_ns() - t0 > kFirstStateTimeoutNs) {
      return std::string("no state from the ") + (la ? "follower" : "leader") +
             " within 3 s of starting its control loop";
    }
    timespec ts{0, 1'000'000};
    nanosleep(&ts, nullptr);
  }
  return {};
}

void TargetWorld::read_arm(FrankaArm& arm, ArmTrack& t, std::uint64_t frame, std::uint64_t now_ns,
                           AgeHistogram& ages, std::uint64_t& fresh, std::uint64_t& nonfinite,
                           app::ArmState& out) {
  // The core reads the state every frame, fresh or not: between fresh states it gets the last
  // good one again, marked stale.
  out = t.last_good;
  out.fresh = false;
  ArmSample s;
  if (!arm.latest(s)) return;  // no state yet
  ages.add(static_cast<std::int64_t>(now_ns - s.stamp_ns));
  if (s.seq == t.last_seq) return;  // nothing new since the last frame
  t.last_seq = s.seq;
  if (!s.finite) {
    // Never handed to the core: it keeps the last good state, and a run of these is a lost
    // arm state (the follower holds, the leader stiffens, the base stops).
    ++nonfinite;
    return;
  }
  t.last_good = s.state;
  t.last_good_frame = frame;
  out = s.state;
  out.fresh = true;
  ++fresh;
}

bool TargetWorld::read(std::uint64_t frame, app::CycleInput& in) {
  const std::uint64_t now = monotonic_ns();
  read_arm(*parts_.leader, lra_, frame, now, timing_.leader_age, timing_.leader_fresh,
           timing_.leader_nonfinite, in.lra);
  read_arm(*parts_.follower, fra_, frame, now, timing_.follower_age, timing_.follower_fresh,
           timing_.follower_nonfinite, in.fra);
  if (parts_.hand != nullptr) {
    HandSample h;
    if (parts_.hand->latest(h)) {
      in.gripper = h.state;
      in.gripper.fresh = h.seq != hand_seq_;
      hand_seq_ = h.seq;
      timing_.hand_age.add(static_cast<std::int64_t>(now - h.stamp_ns));
    }
  }
  if (parts_.bus != nullptr) {
    parts_.bus->service();
    core::CanFrame rx[app::kMaxCanRx];
    const std::size_t n = parts_.bus->receive(rx, app::kMaxCanRx);
    for (std::size_t i = 0; i < n; ++i) (void)in.can_rx.try_push_back(rx[i]);
  }
  if (parts_.sensors != nullptr) parts_.sensors->read(frame, in);
  if (parts_.station != nullptr) in.keys |= parts_.station->keys(frame);
  return true;
}

void TargetWorld::write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
                        const app::Controller& ctl) {
  (void)in;
  (void)ctl;
  const std::uint64_t now = monotonic_ns();
  const app::Telemetry& t = out.telemetry;
  const bool base_zero = t.v_x_cmd_mps == 0.0 && t.v_gamma_cmd_radps == 0.0;
  auto watch = [&](StateLoss& loss, const ArmTrack& arm, std::uint32_t lost_bit) {
    if (!loss.seen && (t.fault_flags & lost_bit) != 0) {
      loss.seen = true;
      loss.last_good_frame = arm.last_good_frame;
      loss.lost_frame = frame;
    }
    if (loss.seen && !loss.base_zero && base_zero) {
      loss.base_zero = true;
      loss.base_zero_frame = frame;
    }
  };
  watch(timing_.leader_loss, lra_, app::kFaultLraStateLost);
  watch(timing_.follower_loss, fra_, app::kFaultFraStateLost);
  parts_.leader->command(out.tau_lra_Nm, now);
  parts_.follower->command(out.tau_fra_Nm, now);
  if (parts_.hand != nullptr) {
    parts_.hand->command(out.gripper);
    if (const char* r = parts_.hand->take_result(); r != nullptr && parts_.on_message) {
      parts_.on_message(std::string("hand: ") + r);
    }
  }
  if (parts_.bus != nullptr) {
    for (const core::CanFrame& fr : out.can_tx) (void)parts_.bus->send(fr);
  }
  if (parts_.sensors != nullptr) parts_.sensors->observe(out);
  if (parts_.station != nullptr) parts_.station->show(out);
}

namespace {

std::string arm_line(const FrankaArm& arm, const char* name) {
  const ArmStatus s = arm.status();
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "%s: %s (cycles %" PRIu64 ", restarts %" PRIu64 ", stale commands %" PRIu64
                ", non-finite commands %" PRIu64 ")",
                name, arm_loop_state_name(s.state), s.cycles, s.restarts, s.stale_commands,
                s.nonfinite_commands);
  std::string line = buf;
  if (!s.error.empty()) line += ": " + s.error;
  if (!s.current_errors.empty()) line += "; current_errors: " + s.current_errors;
  return line;
}

}  // namespace

std::vector<std::string> TargetWorld::status_lines() const {
  std::vector<std::string> lines;
  lines.push_back(arm_line(*parts_.leader, "leader"));
  lines.push_back(arm_line(*parts_.follower, "follower"));
  if (parts_.hand != nullptr) {
    const HandStatus h = parts_.hand->status();
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "hand: %s%s (grasps %" PRIu64 ", moves %" PRIu64 ", failures %" PRIu64 ")",
                  h.connected ? "connected" : "not connected", h.busy ? ", busy" : "", h.grasps,
                  h.moves, h.failures);
    std::string line = buf;
    if (!h.last_result.empty()) line += ": " + h.last_result;
    lines.push_back(line);
  } else {
    lines.push_back("hand: none");
  }
  if (parts_.sensors != nullptr) {
    for (const std::string& l : parts_.sensors->status_lines()) lines.push_back(l);
  }
  return lines;
}

std::string TargetWorld::recover() {
  std::string said;
  int recovered = 0;
  for (auto [arm, name] : {std::pair<FrankaArm*, const char*>{parts_.leader, "leader"},
                           {parts_.follower, "follower"}}) {
    if (arm->status().state != ArmLoopState::kStopped) continue;
    if (std::string e = arm->recover(); !e.empty()) {
      if (!said.empty()) said += "; ";
      said += std::string(name) + ": " + e;
    } else {
      ++recovered;
    }
  }
  if (!said.empty()) return said;
  if (recovered == 0) return "nothing to recover: both arms' loops are running";
  return {};
}

}  // namespace harmoni::hal
