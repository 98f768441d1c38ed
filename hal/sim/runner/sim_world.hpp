#pragma once
// The simulated world behind the one frame loop (hal/loop/world.hpp): MuJoCo for both arms, the
// Hunter on the CAN frames the core sends (the in-process emulator, or a real bus), a ray-cast
// lidar, the eye-in-hand camera and the operator model. It talks to the core only through what a
// robot delivers: arm states, CAN frames, scans, marker detections and keys. It never decodes a
// CAN frame beside the core. The base pose reaches the core once, as the initial pose at the
// scenario's start (the lab's); the core localises itself from then on (firmware/loc). Ground
// truth only with SimOptions::ground_truth_pose (a fix every 100 ms) and in the marker
// detection (a frustum test, not an image).
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "firmware/modes/mode_machine.hpp"
#include "hal/franka/mailbox.hpp"
#include "hal/loop/world.hpp"
#include "hal/sim/hunter_emulator.hpp"
#include "hal/sim/operator_model.hpp"
#include "hal/sim/runner/operator_view.hpp"
#include "hal/sim/runner/sim_runner.hpp"
#include "hal/sim/world_sensors.hpp"

namespace harmoni::sim {
class ArmPlant;
}

namespace harmoni::hal {
namespace vision {
class SimCamera;
}

class SocketCanBus;
namespace ydlidar {
class Emulator;
class Driver;
}  // namespace ydlidar

// A base or reference position sampled every 10 ms (k = frame / 10), for the deviation metrics.
struct TrackPoint {
  std::uint64_t k;
  double x_m, y_m;
};

// What the simulator measures while the task runs (the summary is computed from it).
struct SimMetrics {
  std::vector<TrackPoint> ref_track, base_track;  // in navigation, at 100 Hz
  std::vector<TrackPoint> first_plan;             // the first global path
  double dev_x_sum = 0.0, dev_y_sum = 0.0;        // along- and cross-track error sums
  std::uint64_t dev_n = 0;
  std::uint64_t nav_frames = 0, manip_frames = 0;
  double min_clear_m = 1e9;
  std::uint64_t base_collisions = 0;
  std::uint32_t mode_changes = 0;
  std::vector<double> loc_err_m;  // |estimate - truth| every 10 ms
  std::vector<double> loc_heading_err_rad;
  std::uint32_t loc_lost = 0;
};

class SimWorld : public World {
 public:
  explicit SimWorld(const SimOptions& opt);
  ~SimWorld() override;

  // Loads the model and the map and opens the CAN bus, if any. Returns "" or what failed.
  std::string setup();

  std::string init(app::Controller& ctl, TraceInit& init) override;
  bool read(std::uint64_t frame, app::CycleInput& in) override;
  void write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
             const app::Controller& ctl) override;
  bool finished() const override { return finished_; }
  const CanStats* bus_stats() const override;
  Devices* devices() override;
  // With SimOptions::lidar_pty: the driver's status and device lines; else empty.
  std::string lidar_status() const;

  bool completed() const { return completed_; }
  const std::string& outcome() const { return outcome_; }  // set when finished
  const SimMetrics& metrics() const { return m_; }
  std::uint64_t plant_collisions() const;
  std::uint32_t distractions() const { return op_.blanks(); }

 private:
  std::string start_lidar();
  double emulated_range_m(double angle_cw_deg);  // the emulator's thread
  void read_camera(std::uint64_t frame, const double cam_p[3], const double cam_R[9],
                   app::CycleInput& in);
  void measure(std::uint64_t frame, const app::CycleOutput& out, const app::Controller& ctl,
               const sim::Pose2D& base, double base_speed_mps);

  const SimOptions& opt_;
  const Scenario& sc_;
  std::unique_ptr<sim::ArmPlant> plant_;
  std::shared_ptr<nav::OccupancyGrid> grid_;
  sim::HunterEmulator emu_;
  std::unique_ptr<SocketCanBus> bus_;
  // --lidar pty: the ray cast behind the X4 emulator, read back through the driver. The base
  // pose reaches the emulator's thread through a mailbox; it has its own noise generator.
  std::unique_ptr<ydlidar::Emulator> lidar_emu_;
  std::unique_ptr<ydlidar::Driver> lidar_drv_;
  std::unique_ptr<Devices> lidar_devices_;
  Mailbox<sim::Pose2D> lidar_pose_;
  std::mt19937_64 lidar_rng_;
  core::FixedVector<core::CanFrame, app::kMaxCanRx> emu_tx_;
  OperatorModel op_;
  std::mt19937_64 rng_;
  const LidarModel lidar_;
  const CameraModel camera_;
  std::unique_ptr<vision::SimCamera> camera_images_;  // MarkerSource::kRendered
  const BaseFootprint footprint_;

  // With a real bus the base's true pose lives on the other side of it: the world places the
  // base where the core's own odometry puts it (what it decoded from 0x221).
  sim::Pose2D bus_pose_{};
  double bus_speed_mps_ = 0.0;
  std::uint8_t mode_ = 0;  // the mode as the operator's notifications tell it
  OperatorAction act_;

  SimMetrics m_;
  std::deque<std::pair<bool, app::BasePose>> ref_history_;  // at 100 Hz, for the deviation
  bool base_touching_ = false;
  modes::Mode last_mode_ = modes::Mode::Nav;
  bool dropped_once_ = false;
  bool finished_ = false;
  bool completed_ = false;
  std::string outcome_;
  const LeaderHome home_;  // the leader flange at its home joints, as the operator knows it
  bool debug_ = false;
};

}  // namespace harmoni::hal
