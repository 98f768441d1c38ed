#pragma once
// The robot backend (DESIGN §4): the world behind the one frame loop when harmoni-fw drives the
// real robot. Both Pandas over FCI (hal/franka: each arm's own control loop, the newest state
// read here with its age), the Franka Hand on its worker thread, the Hunter over SocketCAN, and
// the lidar, camera and base pose from a SensorSource. The executive's 1 kHz clock is the loop's;
// the FCI loops are not synchronised with it: a state is fresh for the core only in the frame it
// first appears, so an arm whose loop stalls or dies goes stale and the core's stale-state
// handling takes over (the follower holds, the leader stiffens, the base stops).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hal/common/monotonic_clock.hpp"
#include "hal/franka/franka_arm.hpp"
#include "hal/franka/franka_hand.hpp"
#include "hal/loop/world.hpp"
#include "hal/socketcan/socketcan_bus.hpp"
#include "hal/target/age_histogram.hpp"
#include "hal/target/sensors.hpp"

namespace harmoni::hal {

struct TargetParts {
  FrankaArm* leader = nullptr;    // required
  FrankaArm* follower = nullptr;  // required
  FrankaHand* hand = nullptr;     // optional
  SocketCanBus* bus = nullptr;    // optional (no base: the core sees no feedback and stops it)
  SensorSource* sensors = nullptr;
  OperatorStation* station = nullptr;
  // The room: the map and the goal the planner gets at init.
  std::shared_ptr<const nav::OccupancyGrid> map;
  nav::Pose2 goal;
  std::function<bool()> finished;                      // optional: the task is over
  std::function<void(const std::string&)> on_message;  // the Hand's results, from write()
};

// The first loss of one arm's state in a run: the frame of its last good state, the frame the
// core declared it lost, and the first frame after that with a zero base command.
struct StateLoss {
  bool seen = false;
  bool base_zero = false;
  std::uint64_t last_good_frame = 0, lost_frame = 0, base_zero_frame = 0;
};

struct TargetTiming {
  AgeHistogram leader_age, follower_age;  // age of the newest state when the executive read it
  AgeHistogram hand_age;
  std::uint64_t leader_fresh = 0, follower_fresh = 0;  // frames with a new state
  std::uint64_t leader_nonfinite = 0, follower_nonfinite = 0;
  StateLoss leader_loss, follower_loss;
};

class TargetWorld : public World, public Devices {
 public:
  explicit TargetWorld(TargetParts parts);

  std::string init(app::Controller& ctl, TraceInit& init) override;
  bool read(std::uint64_t frame, app::CycleInput& in) override;
  void write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
             const app::Controller& ctl) override;
  bool finished() const override { return parts_.finished && parts_.finished(); }
  const CanStats* bus_stats() const override { return parts_.bus ? &parts_.bus->stats() : nullptr; }
  Devices* devices() override { return this; }

  std::vector<std::string> status_lines() const override;
  std::string recover() override;

  const TargetTiming& timing() const { return timing_; }

 private:
  struct ArmTrack {
    std::uint64_t last_seq = 0;
    std::uint64_t last_good_frame = 0;
    app::ArmState last_good;
  };
  void read_arm(FrankaArm& arm, ArmTrack& t, std::uint64_t frame, std::uint64_t now_ns,
                AgeHistogram& ages, std::uint64_t& fresh, std::uint64_t& nonfinite,
                app::ArmState& out);

  TargetParts parts_;
  ArmTrack lra_, fra_;
  std::uint64_t hand_seq_ = 0;
  TargetTiming timing_;
};

}  // namespace harmoni::hal
