#include "hal/sim/runner/sim_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/sim/map_loader.hpp"
#include "hal/sim/runner/sim_world.hpp"

namespace harmoni::hal {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

sim::SceneConfig scene_for(const Scenario& sc, const RobotDescription& robot) {
  sim::SceneConfig c;
  c.base_length_m = robot.base.footprint_length_m;
  c.base_width_m = robot.base.footprint_width_m;
  c.base_center_offset_m = robot.footprint_center_offset_m();
  c.base_deck_height_m = robot.fra.z_m;  // link0 sits on the deck
  c.fra_mount_x_m = robot.fra.x_m;
  c.fra_mount_y_m = robot.fra.y_m;
  c.bin_x_m = robot.bin.x_m;
  c.bin_y_m = robot.bin.y_m;
  c.camera_x_m = robot.camera.x_m;
  c.camera_y_m = robot.camera.y_m;
  c.camera_z_m = robot.camera.z_m;
  c.camera_fovy_deg = robot.camera_vfov_rad() * 180.0 / kPi;
  c.stand_x_m = sc.object_x_m;
  c.stand_y_m = sc.object_y_m;
  c.stand_height_m = sc.object_z_m;
  c.base_x_m = sc.start_x_m;
  c.base_y_m = sc.start_y_m;
  c.base_yaw_rad = sc.start_yaw_rad;
  return c;
}

namespace {

// The localisation figures: mean, 95th percentile and largest position error, mean heading error.
void summarise_localisation(const SimMetrics& m, SimSummary& sum) {
  sum.loc_lost = m.loc_lost;
  if (m.loc_err_m.empty()) return;
  std::vector<double> e = m.loc_err_m;
  double total = 0.0;
  for (double v : e) total += v;
  sum.loc_err_mean_m = total / static_cast<double>(e.size());
  std::sort(e.begin(), e.end());
  sum.loc_err_max_m = e.back();
  const auto k = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(e.size()))) - 1;
  sum.loc_err_p95_m = e[std::min(k, e.size() - 1)];
  double heading = 0.0;
  for (double v : m.loc_heading_err_rad) heading += v;
  sum.loc_heading_err_mean_deg =
      heading / static_cast<double>(m.loc_heading_err_rad.size()) * 180.0 / 3.14159265358979323846;
}

double segment_distance(const TrackPoint& a, const TrackPoint& b, double x, double y) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((x - a.x_m) * dx + (y - a.y_m) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(x - (a.x_m + t * dx), y - (a.y_m + t * dy));
}

// Mean and largest distance from each base sample to the nearest segment of `ref`: segments join
// consecutive samples (k at most 2 apart; a gap has none) and, with window > 0, were recorded
// within `window` samples of the base sample. Base samples with no such segment are skipped.
void track_deviation(const std::vector<TrackPoint>& base, const std::vector<TrackPoint>& ref,
                     std::uint64_t window, double& mae_m, double& max_m) {
  mae_m = max_m = 0.0;
  if (base.empty() || ref.size() < 2) return;
  double sum = 0.0;
  std::size_t n = 0, lo = 0;
  for (const TrackPoint& p : base) {
    if (window > 0) {
      while (lo + 1 < ref.size() && ref[lo + 1].k + window < p.k) ++lo;
    }
    double best = 1e9;
    for (std::size_t i = lo; i + 1 < ref.size() && (window == 0 || ref[i].k <= p.k + window); ++i) {
      if (ref[i + 1].k - ref[i].k > 2) continue;
      best = std::min(best, segment_distance(ref[i], ref[i + 1], p.x_m, p.y_m));
    }
    if (best >= 1e9) continue;
    sum += best;
    max_m = std::max(max_m, best);
    ++n;
  }
  mae_m = n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

const char* marker_source_name(MarkerSource m) {
  return m == MarkerSource::kRendered ? "rendered" : "geometric";
}

// The geometric model for now, in every build: a rendered paper run costs about 60 s of CPU
// against 4 s, too much for the many runs of the default test suite (and 3x that under ASan).
// `--marker rendered` selects the camera; it becomes the default once the renderer is cheaper.
MarkerSource default_marker_source() { return MarkerSource::kGeometric; }

const char* condition_name(SimCondition c) {
  switch (c) {
    case SimCondition::kHaptic:
      return "haptic";
    case SimCondition::kNoHaptic:
      return "no-haptic";
    case SimCondition::kDistraction:
      return "distraction";
  }
  return "?";
}

SimSummary run_sim(const SimOptions& opt) {
  SimSummary sum;
  auto world = std::make_unique<SimWorld>(opt);
  sum.error = world->setup();
  if (!sum.error.empty()) return sum;
  auto ctl = std::make_unique<app::Controller>();

  LoopOptions lo;
  // Paced at real time with a real CAN bus (the base runs in wall-clock time) or when asked (the
  // host link). With a bus the loop catches up after a late frame instead of skipping it: the
  // core integrates the base's feedback at 1 ms per frame. SCHED_FIFO only with the host link: a
  // loop catching up at FIFO priority would starve an emulator process on the same machine.
  const bool paced = !opt.base_can.empty() || opt.realtime || opt.lidar_pty;
  lo.pacing = paced ? Pacing::kRealTime : Pacing::kAsFastAsPossible;
  lo.rt.catch_up = !opt.base_can.empty();
  lo.fifo = !opt.link.link.empty();
  lo.max_frames = static_cast<std::uint64_t>(opt.scenario.time_limit_s * 1000.0);
  lo.log_path = opt.log_path;
  lo.trace_path = opt.trace_path;
  lo.link = opt.link;
  lo.say = opt.say;
  lo.linger_s = opt.linger_s;
  lo.robot = &opt.robot;
  lo.stop = opt.stop;
  const LoopResult r = run_frames(*ctl, *world, lo);
  if (!r.started) {
    sum.error = r.error;
    sum.error_status = r.error_status;
    return sum;
  }
  if (!r.error.empty()) {
    sum.error = r.error;
    sum.error_status = 1;
  }
  sum.link_counters = r.link_counters;
  sum.lidar_status = world->lidar_status();
  sum.late_wakeups = r.late_wakeups;
  sum.overruns = ctl->executive().total_overruns();
  sum.frames = r.frames;
  sum.completed = world->completed();
  const SimMetrics& m = world->metrics();
  sum.mode_changes = m.mode_changes;
  sum.nav_time_s = static_cast<double>(m.nav_frames) / 1000.0;
  sum.manip_time_s = static_cast<double>(m.manip_frames) / 1000.0;
  // Path deviation: against the reference track, within 3 s (a base that follows the line late
  // scores zero; only leaving it counts). Plan deviation: against the first global plan (the
  // route before any driving; its points all carry k = 0, so every segment counts).
  track_deviation(m.base_track, m.ref_track, 300, sum.path_dev_mae_m, sum.path_dev_max_m);
  track_deviation(m.base_track, m.first_plan, 0, sum.plan_dev_mae_m, sum.plan_dev_max_m);
  sum.dev_mae_x_m = m.dev_n ? m.dev_x_sum / static_cast<double>(m.dev_n) : 0.0;
  sum.dev_mae_y_m = m.dev_n ? m.dev_y_sum / static_cast<double>(m.dev_n) : 0.0;
  sum.collisions = world->plant_collisions() + m.base_collisions;
  sum.min_obstacle_dist_m = m.min_clear_m;
  sum.realtime_factor = r.wall_s > 0 ? (static_cast<double>(r.frames) / 1000.0) / r.wall_s : 0.0;
  sum.worst_frame_us = r.worst_step_us;
  sum.distractions = world->distractions();
  summarise_localisation(m, sum);
  const std::string mode = modes::mode_name(ctl->mode());
  if (world->finished()) {
    sum.outcome = world->outcome();
  } else if (r.stopped) {
    sum.outcome = "stopped by a signal in mode " + mode;
  } else {
    sum.outcome = "time limit reached in mode " + mode;
  }
  return sum;
}

}  // namespace harmoni::hal
